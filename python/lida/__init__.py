"""lida: drive lida-cpp agents and experiments from Python, at the speed of the C++ core.

The compiled core (``lida._lida``) is the framework, the experiment runner and every built-in
module, world and protocol, registered as the ``lida`` command registers them (plus the plugins
of ``LIDA_PLUGIN_PATH``). This layer turns what it returns into pandas DataFrames.

- :class:`Agent` loads an agent file and steps it: ``run``, ``run_cycle``, ``tick``,
  ``run_until``; its events (the data of ``lida run --trace``), its modules and its world.
- :func:`run_experiment` and :func:`run_sweep` run experiment and sweep files as
  ``lida experiment`` and ``lida sweep`` do (the same files, byte for byte) and return the
  summary and the tables.
- :func:`read_trace` reads a ``--trace`` file; :func:`registry` lists the registered types
  (``lida list``); :func:`load_results` reads the files of an earlier run.
- Errors: :class:`ConfigError` (bad configuration, the command's exit code 2, with the same
  text) and :class:`RuntimeFailure` (exit code 1).

Long runs release the GIL and stop on Ctrl-C: the trials under way finish, the completed ones
are written to the output folder (as the command keeps them), then ``KeyboardInterrupt`` is
raised. See docs/python.md.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import weakref
from pathlib import Path
from typing import Any, Iterable, Mapping

from . import _lida
from ._errors import ConfigError, RuntimeFailure

__all__ = [
    "Agent",
    "ConfigError",
    "ExperimentResult",
    "Module",
    "RuntimeFailure",
    "SweepResult",
    "World",
    "load_results",
    "read_trace",
    "registry",
    "run_experiment",
    "run_sweep",
]

__version__: str = _lida.__version__


def _set_texts(set: Mapping[str, Any] | Iterable[str] | None) -> list[str]:
    """``set={"a.b": 1}`` as the command's ``--set a.b=1`` texts, in order.

    A value is written as YAML reads it back: booleans as true/false, None as null, lists as
    flow sequences ([a, b]); a string is passed as it is. An iterable of ``"key=value"`` strings
    is taken as typed."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [f"{key}={_yaml_value(value)}" for key, value in set.items()]
    if isinstance(set, str):
        raise TypeError("set must be a dict of key paths to values, or a list of 'key=value' strings, not a str")
    return [str(item) for item in set]


def _yaml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    return str(value)


def _seed(seed: int | None) -> int | None:
    if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool) or seed < 0):
        raise ValueError(f"seed must be an integer of 0 or more, not {seed!r}")
    return seed


class Module:
    """One module of an :class:`Agent` (``agent.module(name)``)."""

    def __init__(self, agent: Agent, name: str, type: str):
        self._agent = agent
        self.name: str = name
        """The module's name in the agent file."""
        self.type: str = type
        """Its registered type (e.g. ``lida.global_workspace``)."""

    def summary(self) -> str:
        """The module's printable state now (what ``p <module>`` prints at the step prompt)."""
        return self._agent._core.module_summary(self.name)

    def __repr__(self) -> str:
        return f"<lida.Module {self.name!r} of type {self.type!r}>"


class World:
    """The world of an :class:`Agent` (``agent.world``).

    ``sensors()`` is what the agent's body senses; ``ground_truth()`` what only the experimenter
    sees (the modules never reach it)."""

    def __init__(self, agent: Agent):
        self._agent = agent

    def sensors(self) -> dict[str, float]:
        """Every sensor channel's current value, by channel name."""
        return self._agent._core.sensors()

    def ground_truth(self) -> dict[str, float]:
        """Every ground-truth channel's current value, by channel name (e.g. the true tip height)."""
        return self._agent._core.ground_truth()

    def channels(self, which: str = "sensors") -> list[tuple[str, str, str]]:
        """The channels of ``which`` ("sensors", "actuators" or "truths") as (name, unit, doc)."""
        if which not in ("sensors", "actuators", "truths"):
            raise ValueError(f"which must be 'sensors', 'actuators' or 'truths', not {which!r}")
        return self._agent._core.channels(which)

    def summary(self) -> str:
        """A one-paragraph description of the world's state (``p world`` at the step prompt)."""
        return self._agent._core.world_summary()

    def __repr__(self) -> str:
        return f"<lida.World of agent {self._agent.name!r}>"


class Agent:
    """An agent built from an agent file, to step from Python.

    Args:
        path: the agent file (YAML), e.g. ``config/agents/lifting.yaml``.
        set: overrides, as ``lida run --set`` takes them: ``{"modules.sms.params.theta": 4}``
            (or a list of ``"key=value"`` strings).
        seed: the agent's seed (``--seed``); None keeps the file's.
        record: which events to keep in memory for :meth:`events`: None keeps every kind (as
            ``--trace`` writes them); a list keeps only those kinds (the agent then builds the
            data of no other event, which is faster); ``[]`` keeps none.

    Raises:
        ConfigError: the file or an override is invalid (the text of ``lida run``).

    The agent is validated and built at once; nothing runs until a step is asked for. Runs
    release the GIL; Ctrl-C stops :meth:`run`, :meth:`run_cycle` and :meth:`run_until` after
    the tick under way and raises ``KeyboardInterrupt`` (the agent stays usable).

    Example::

        agent = lida.Agent("config/agents/lifting.yaml", seed=3)
        agent.run_cycle()
        print(agent.tick_count, agent.cycle, agent.world.ground_truth())
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        set: Mapping[str, Any] | Iterable[str] | None = None,
        seed: int | None = None,
        record: Iterable[str] | None = None,
    ):
        self._core = _lida.Agent(os.fspath(path), _set_texts(set), _seed(seed), None if record is None else list(record))
        self.path: Path = Path(path)
        """The agent file."""

    @property
    def name(self) -> str:
        """The agent's name (its file's ``name``)."""
        return self._core.name

    @property
    def tick_count(self) -> int:
        """Ticks run since the start (or since the last :meth:`reset_trial`)."""
        return self._core.tick_count

    @property
    def cycle(self) -> int:
        """The current cognitive cycle (a cycle starts at each event of the file's ``ticks.cycle_event``)."""
        return self._core.cycle

    def run(self, ticks: int | None = None) -> int:
        """Runs ``ticks`` ticks (None: the agent file's ``ticks.count``, as ``lida run``); returns the ticks run."""
        return self._core.run(ticks)

    def run_cycle(self, max_ticks: int | None = None) -> int:
        """Runs to the start of the next cognitive cycle (at most ``max_ticks``); returns the ticks run."""
        return self._core.run_cycle() if max_ticks is None else self._core.run_cycle(max_ticks)

    def tick(self) -> None:
        """Runs one tick."""
        self._core.tick()

    def stop(self) -> None:
        """Ends the run as ``lida run`` ends it: the modules stop and a ``stop`` event is
        emitted. The next step starts them again (a ``start`` event)."""
        self._core.stop()

    def run_until(self, event_kind: str, max_ticks: int | None = None) -> bool:
        """Runs until an event of ``event_kind`` (e.g. ``"broadcast"``) is emitted, or
        ``max_ticks`` pass; returns whether the event came."""
        if max_ticks is None:
            return self._core.run_until(event_kind)
        return self._core.run_until(event_kind, max_ticks)

    @property
    def modules(self) -> list[tuple[str, str]]:
        """Every module as (name, type), in the agent's order."""
        return [tuple(m) for m in self._core.modules()]

    def module(self, name: str) -> Module:
        """The module ``name``; KeyError (with "did you mean") when the agent has none of that name."""
        for module_name, module_type in self._core.modules():
            if module_name == name:
                return Module(self, module_name, module_type)
        self._core.module_summary(name)  # raises the KeyError with its suggestion
        raise KeyError(name)

    @property
    def world(self) -> World | None:
        """The agent's world, or None when its file has none."""
        return World(self) if self._core.has_world else None

    def events(self, kinds: Iterable[str] | str | None = None, clear: bool = False) -> list[dict[str, Any]]:
        """The events kept so far, oldest first, each as a dict with the keys of a ``--trace``
        line: ``tick``, ``cycle``, ``module``, ``event`` (its kind) and ``data``.

        Args:
            kinds: only the events of these kinds (a name or a list); None: every kept event.
            clear: forget the kept events afterwards (a long run keeps them all otherwise).
        """
        if isinstance(kinds, str):
            kinds = [kinds]
        return self._core.events(None if kinds is None else list(kinds), clear)

    def reset_trial(self, settings: Mapping[str, float] | None = None, seed: int = 0) -> None:
        """Starts a new trial, as a protocol does: the world reset with ``settings`` (the
        youBot's: ``{"object.mass": 0.3, "start.grasped": 1}``; a name the world does not know
        is a ConfigError) and re-seeded with ``seed``, the modules' short-term state reset,
        tick and cycle back to 0. Long-term memory survives."""
        self._core.reset_trial({str(k): float(v) for k, v in (settings or {}).items()}, int(seed))

    def summary(self) -> str:
        """A printable summary of the whole agent."""
        return self._core.summary()

    def __repr__(self) -> str:
        return f"<lida.Agent {self.name!r} at tick {self.tick_count}, cycle {self.cycle}>"


def _read_csv(path: Path):
    import pandas as pd

    return pd.read_csv(path)


class ExperimentResult:
    """What :func:`run_experiment` returns (or :func:`load_results` reads): the files of one run.

    Attributes:
        out: the output folder.
        name: the experiment's name.
        summary: summary.json as a dict (every figure of the protocol and its checks).
        brief: the short summary ``lida experiment`` prints at the end (a dict).
        checks: the summary's ``checks``, by name (a dict; empty when the protocol has none).
        passed: the summary's ``passed`` (None when it has none).
        tables: every CSV table of the folder as a DataFrame, by file name without ``.csv``.
        files: the files written, relative to ``out``.
        temporary: whether ``out`` is a temporary folder (``out=None``), removed with this object.

    ``result.trials``, ``result.fig2`` and ``result.fig3`` are the paper protocol's tables
    (trials.csv, fig2_within_trial.csv, fig3_memory_of_errors.csv); any other table is
    ``result.tables[name]`` or ``result.<name>``.
    """

    _aliases = {"fig2": "fig2_within_trial", "fig3": "fig3_memory_of_errors"}

    def __init__(self, out: Path, info: Mapping[str, Any] | None = None, temporary: bool = False):
        self.out: Path = Path(out)
        self.temporary: bool = temporary
        info = dict(info or {})
        summary_file = self.out / "summary.json"
        self.brief: dict[str, Any] = info.get("summary", {})
        """The short summary ``lida experiment`` prints (what the protocol returned)."""
        if summary_file.exists():
            self.summary: dict[str, Any] = json.loads(summary_file.read_text())
        else:
            self.summary = dict(self.brief)
        self.name: str = info.get("name") or self.summary.get("experiment", self.out.name)
        self.files: list[str] = list(info.get("files", sorted(p.name for p in self.out.iterdir() if p.is_file())))
        self.trials_done: int | None = info.get("trials_done")
        self.trials_total: int | None = info.get("trials_total")
        self.seconds: float | None = info.get("seconds")
        self.plot_warning: str = info.get("plot_warning", "")
        self.output: str = info.get("output", "")
        """What ``lida experiment`` prints on stdout for this run."""
        self.tables: dict[str, Any] = {p.stem: _read_csv(p) for p in sorted(self.out.glob("*.csv"))}
        if temporary:
            self._cleanup = weakref.finalize(self, shutil.rmtree, str(self.out), True)

    @property
    def checks(self) -> dict[str, Any]:
        checks = self.summary.get("checks", {}) if isinstance(self.summary, dict) else {}
        return checks if isinstance(checks, dict) else {}

    @property
    def passed(self) -> bool | None:
        return self.summary.get("passed") if isinstance(self.summary, dict) else None

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        tables = self.__dict__.get("tables", {})
        key = self._aliases.get(name, name)
        if key in tables:
            return tables[key]
        raise AttributeError(f"no table {name!r} in {self.__dict__.get('out')} (tables: {', '.join(tables) or 'none'})")

    def keep(self, folder: str | os.PathLike[str]) -> Path:
        """Copies the output folder to ``folder`` (e.g. to keep a temporary run); returns it."""
        return Path(shutil.copytree(self.out, folder))

    def __repr__(self) -> str:
        return f"<lida.ExperimentResult {self.name!r} in {str(self.out)!r}: tables {', '.join(self.tables)}>"


class SweepResult:
    """What :func:`run_sweep` returns: ``sweep`` (sweep.csv as a DataFrame: a row per completed
    point), ``checks`` (checks.csv, None without checks), ``points`` (each point's
    :class:`ExperimentResult`, read from its folder), ``out`` and ``temporary`` as for
    :class:`ExperimentResult`."""

    def __init__(self, out: Path, info: Mapping[str, Any], temporary: bool = False):
        self.out: Path = Path(out)
        self.temporary: bool = temporary
        self.name: str = info.get("name", self.out.name)
        self.points_total: int = info.get("points_total", 0)
        self.points_done: int = info.get("points_done", 0)
        self.files: list[str] = list(info.get("files", []))
        self.output: str = info.get("output", "")
        self.sweep = _read_csv(self.out / "sweep.csv")
        self.checks = _read_csv(self.out / "checks.csv") if (self.out / "checks.csv").exists() else None
        self.points: list[ExperimentResult] = [
            ExperimentResult(p) for p in sorted(self.out.glob("point-*")) if (p / "summary.json").exists()
        ]
        if temporary:
            self._cleanup = weakref.finalize(self, shutil.rmtree, str(self.out), True)

    def __repr__(self) -> str:
        return f"<lida.SweepResult {self.name!r} in {str(self.out)!r}: {self.points_done}/{self.points_total} points>"


def _out_folder(out: str | os.PathLike[str] | None, kind: str) -> tuple[Path, bool]:
    if out is not None:
        return Path(out), False
    return Path(tempfile.mkdtemp(prefix=f"lida-{kind}-")), True


def run_experiment(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    seed: int | None = None,
    threads: int | None = None,
    progress: bool = False,
    plots: bool = True,
    overwrite: bool = False,
    resume: bool = False,
) -> ExperimentResult:
    """Runs an experiment file as ``lida experiment PATH --out OUT`` does, writing the same files.

    Args:
        path: the experiment file, e.g. ``config/experiments/paper.yaml``.
        out: the output folder; None: a new temporary folder (``tempfile.mkdtemp`` under
            ``tempfile.gettempdir()``, named ``lida-experiment-*``), removed when the result is
            garbage-collected or the interpreter exits (``result.keep(folder)`` copies it first).
        set: overrides as ``--set`` takes them: ``{"protocol.params.blocks": 2,
            "agent.modules.sms.params.theta": 4, "plots": False}``.
        seed: the experiment's seed (``--seed``).
        threads: units run on this many threads (``--threads``; None: 1). The files do not
            depend on it.
        progress: a progress bar (lines when stderr is not a terminal) on stderr.
        plots: False: ``--no-plots``.
        overwrite, resume: ``--overwrite`` and ``--resume``.

    Raises:
        ConfigError: an invalid file or override (the command's text).
        RuntimeFailure: a failure while running.
        KeyboardInterrupt: Ctrl-C; the completed trials are in ``out`` as the command keeps them.
    """
    folder, temporary = _out_folder(out, "experiment")
    try:
        info = _lida.run_experiment(
            os.fspath(path), str(folder), _set_texts(set), _seed(seed), 1 if threads is None else int(threads),
            bool(progress), bool(plots), bool(overwrite), bool(resume),
        )
    except BaseException:
        if temporary:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    return ExperimentResult(folder, info, temporary)


def run_sweep(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    seed: int | None = None,
    threads: int | None = None,
    progress: bool = False,
    plots: bool = True,
    overwrite: bool = False,
    resume: bool = False,
) -> SweepResult:
    """Runs a sweep file as ``lida sweep PATH --out OUT`` does; the arguments are those of
    :func:`run_experiment` (``seed`` is every point's seed, ``set`` applies to every point).
    Returns a :class:`SweepResult` whose ``sweep`` is sweep.csv as a DataFrame."""
    folder, temporary = _out_folder(out, "sweep")
    try:
        info = _lida.run_sweep(
            os.fspath(path), str(folder), _set_texts(set), _seed(seed), 1 if threads is None else int(threads),
            bool(progress), bool(plots), bool(overwrite), bool(resume),
        )
    except BaseException:
        if temporary:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    return SweepResult(folder, info, temporary)


def load_results(out: str | os.PathLike[str]) -> ExperimentResult:
    """Reads the files of an earlier run (``lida experiment --out OUT`` or a sweep's point folder)."""
    folder = Path(out)
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such folder")
    return ExperimentResult(folder)


def read_trace(path: str | os.PathLike[str]):
    """Reads a ``lida run --trace`` file (one JSON object per line) into a DataFrame with the
    columns ``tick``, ``cycle``, ``module``, ``event`` and one ``data.<key>`` column per key of the
    events' data (nested keys joined by dots; NaN where an event has no such key)."""
    import pandas as pd

    records = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as e:
                raise ValueError(f"{path}:{number}: not a JSON object: {e.msg}") from None
    if not records:
        return pd.DataFrame(columns=["tick", "cycle", "module", "event"])
    return pd.json_normalize(records, sep=".")


def registry(plugins: Iterable[str | os.PathLike[str]] = ()) -> list[dict[str, Any]]:
    """Every registered type with its manifest (the data of ``lida list``): the built-in types,
    the plugins of ``LIDA_PLUGIN_PATH`` and ``plugins`` (``--plugin``). Each is a dict with
    ``type``, ``kind`` (module, task, world, protocol, or an extension's interface such as
    ``lida.eta_policy``), ``doc``, ``origin``, ``provides``, ``runs_on``, ``params`` (name, type,
    default, required, range, unit, doc) and ``connections`` (name, interface, required,
    multiple, doc)."""
    return _lida.registry([os.fspath(p) for p in plugins])
