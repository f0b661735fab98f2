"""Fixtures of the lida package's tests: where the sources and the `lida` command are.

ctest runs these with LIDA_SOURCE_DIR (the source tree), LIDA_BIN (the built command) and
PYTHONPATH=<build>/python set (python/tests/CMakeLists.txt)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("LIDA_SOURCE_DIR", Path(__file__).resolve().parents[2]))
LIDA_BIN = os.environ.get("LIDA_BIN", str(ROOT / "build" / "bin" / "lida"))
PAPER = ROOT / "config" / "experiments" / "paper.yaml"
LIFTING = ROOT / "config" / "agents" / "lifting.yaml"
DEMO = ROOT / "config" / "agents" / "demo.yaml"
# Experiment 1 of the paper with one block of 60 lifts: under a second.
EXP1_SMALL = {"protocol.params.experiments": "[exp1]", "protocol.params.blocks": 1, "plots": False}
# Both experiments and the control, one block and one sequence each.
PAPER_SMALL = {"protocol.params.blocks": 1, "protocol.params.sequences": 1}


def set_args(sets):
    """A `set` dict as the command's --set options."""
    out = []
    for key, value in sets.items():
        value = {True: "true", False: "false"}.get(value, value) if isinstance(value, bool) else value
        out += ["--set", f"{key}={value}"]
    return out


def lida_cli(*args, check=True):
    """Runs the `lida` command; returns the CompletedProcess (text)."""
    result = subprocess.run([LIDA_BIN, *map(str, args)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"lida {' '.join(map(str, args))} exited {result.returncode}: {result.stderr}")
    return result


@pytest.fixture(autouse=True)
def _in_source_tree(monkeypatch):
    monkeypatch.chdir(ROOT)
