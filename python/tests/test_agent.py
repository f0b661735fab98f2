"""lida.Agent: stepping, modules, events (the data of --trace), the world, trials."""

import json
import math

import pytest

import lida
from conftest import DEMO, LIFTING, lida_cli


def same_as_trace(value):
    """An event's data as the trace file has it: NaN is written as null."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: same_as_trace(v) for k, v in value.items()}
    if isinstance(value, list):
        return [same_as_trace(v) for v in value]
    return value


def test_steps_count_ticks_and_cycles():
    agent = lida.Agent(LIFTING)
    assert (agent.tick_count, agent.cycle) == (0, 0)
    agent.tick()
    assert agent.tick_count == 1
    ran = agent.run_cycle()
    assert ran >= 1 and agent.cycle == 1 and agent.tick_count == 1 + ran
    assert agent.run(10) == 10 and agent.tick_count == 11 + ran
    assert agent.run_until("broadcast") is True
    assert agent.events(kinds="broadcast", clear=False)[-1]["tick"] == agent.tick_count
    assert agent.run_until("no_such_event", max_ticks=5) is False


def test_run_without_ticks_runs_the_files_count():
    agent = lida.Agent(DEMO, set={"ticks.count": 37})
    assert agent.run() == 37
    assert agent.tick_count == 37


def test_events_are_the_trace_of_lida_run(tmp_path):
    trace = tmp_path / "trace.jsonl"
    lida_cli("run", DEMO, "--ticks", 60, "--seed", 4, "--trace", trace)
    agent = lida.Agent(DEMO, seed=4)
    agent.run(60)
    agent.stop()
    expected = [json.loads(line) for line in trace.read_text().splitlines()]
    got = [same_as_trace(e) for e in agent.events()]
    assert len(got) == len(expected) > 0
    assert got == expected
    # kinds filters; record restricts what is kept
    kinds = {e["event"] for e in expected}
    one = sorted(kinds)[0]
    assert [e for e in got if e["event"] == one] == [same_as_trace(e) for e in agent.events(kinds=[one])]
    only = lida.Agent(DEMO, seed=4, record=[one])
    only.run(60)
    assert [same_as_trace(e) for e in only.events()] == [e for e in expected if e["event"] == one]
    assert agent.events(clear=True) and agent.events() == []


def test_read_trace_gives_one_row_per_event(tmp_path):
    trace = tmp_path / "trace.jsonl"
    lida_cli("run", DEMO, "--ticks", 30, "--trace", trace)
    frame = lida.read_trace(trace)
    lines = trace.read_text().splitlines()
    assert len(frame) == len(lines)
    assert list(frame.columns[:4]) == ["tick", "cycle", "module", "event"]
    first = json.loads(lines[0])
    for key, value in first["data"].items():
        if not isinstance(value, (dict, list)):
            assert frame.loc[0, f"data.{key}"] == value


def test_read_trace_names_a_bad_line(tmp_path):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"tick": 0}\nnot json\n')
    with pytest.raises(ValueError, match=r"bad.jsonl:2: not a JSON object"):
        lida.read_trace(bad)


def test_modules_and_their_summaries():
    agent = lida.Agent(LIFTING)
    names = [name for name, _ in agent.modules]
    assert names[0] == "sensory_memory" and "sms" in names
    assert dict(agent.modules)["sms"] == "lida.lift_sms"
    sms = agent.module("sms")
    assert (sms.name, sms.type) == ("sms", "lida.lift_sms")
    agent.run(5)
    assert sms.summary() != ""
    with pytest.raises(KeyError, match=r"no module 'smz' in agent 'lifting' \(did you mean 'sms'\?\)"):
        agent.module("smz")


def test_world_sensors_ground_truth_and_trials():
    agent = lida.Agent(LIFTING)
    world = agent.world
    sensors = world.sensors()
    assert [c[0] for c in world.channels("sensors")] == list(sensors)
    assert "tip.z" not in sensors  # the body senses joints, not the tip
    truth = world.ground_truth()
    assert "tip.z" in truth and "object.lift" in truth
    agent.run(50)
    assert agent.world.ground_truth()["time"] > truth["time"]
    agent.reset_trial({"object.mass": 0.3}, seed=9)
    assert (agent.tick_count, agent.cycle) == (0, 0)
    assert world.summary() != ""
    with pytest.raises(ValueError, match="which must be"):
        world.channels("nothing")


def test_same_seed_same_run_another_seed_another():
    def tips(seed):
        agent = lida.Agent(LIFTING, seed=seed, record=[])
        values = []
        for _ in range(40):
            agent.tick()
            values.append(agent.world.ground_truth()["tip.z"])
        return values

    assert tips(5) == tips(5)
    assert tips(5) != tips(6)


def test_an_agent_without_recording_refuses_events():
    agent = lida.Agent(DEMO, record=[])
    with pytest.raises(ValueError, match=r"records no events"):
        agent.events()


def test_help_documents_the_agent():
    doc = lida.Agent.__doc__
    for word in ("set", "seed", "record", "ConfigError", "KeyboardInterrupt"):
        assert word in doc
    for method in (lida.Agent.run, lida.Agent.run_cycle, lida.Agent.run_until, lida.Agent.events, lida.Agent.reset_trial):
        assert method.__doc__


def test_the_stubs_name_every_public_name():
    import inspect
    from pathlib import Path

    stubs = (Path(lida.__file__).parent / "__init__.pyi").read_text()
    for name in lida.__all__:
        assert f"class {name}" in stubs or f"def {name}(" in stubs, name
    for cls in (lida.Agent, lida.World, lida.Module, lida.ExperimentResult, lida.SweepResult):
        for name, _ in inspect.getmembers(cls):
            if not name.startswith("_"):
                assert f"def {name}(" in stubs or f"    {name}:" in stubs, f"{cls.__name__}.{name}"
