"""Long runs release the GIL, and Ctrl-C (SIGINT) stops them with KeyboardInterrupt, the
completed trials kept on disk as `lida experiment` keeps them."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd

import lida
from conftest import DEMO, EXP1_SMALL, PAPER, ROOT


class Counter(threading.Thread):
    def __init__(self):
        super().__init__(daemon=True)
        self.count = 0
        self.running = True

    def run(self):
        while self.running:
            self.count += 1


def test_another_python_thread_runs_during_run_experiment():
    counter = Counter()
    counter.start()
    try:
        before = counter.count
        result = lida.run_experiment(PAPER, set={**EXP1_SMALL, "protocol.params.blocks": 2})
        during = counter.count - before
    finally:
        counter.running = False
        counter.join()
    assert result.trials_done == 120
    # Holding the GIL for the whole call would leave the counter where it was.
    assert during > 100_000, during


def test_another_python_thread_runs_during_agent_run():
    agent = lida.Agent(DEMO, record=[])
    counter = Counter()
    counter.start()
    try:
        before = counter.count
        agent.run(200_000)
        during = counter.count - before
    finally:
        counter.running = False
        counter.join()
    assert agent.tick_count == 200_000
    assert during > 10_000, during


def run_python(code, out):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, "-c", code, str(out)], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_ctrl_c_stops_run_experiment_and_keeps_the_finished_trials(tmp_path):
    out = tmp_path / "out"
    code = (
        "import sys, lida\n"
        f"lida.run_experiment({str(PAPER)!r}, sys.argv[1], set={{**{EXP1_SMALL!r}, 'protocol.params.blocks': 200}}, threads=2)\n"
        "print('not interrupted')\n"
    )
    child = run_python(code, out)
    units = out / ".units"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (units.is_dir() and len(list(units.iterdir())) >= 2):
        time.sleep(0.05)
    assert units.is_dir(), child.communicate()
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    # An uncaught KeyboardInterrupt ends Python as the signal would (exit status -SIGINT).
    assert child.returncode == -signal.SIGINT, (stdout, stderr)
    assert "not interrupted" not in stdout
    assert stderr.rstrip().splitlines()[-1] == "KeyboardInterrupt"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True
    trials = pd.read_csv(out / "trials.csv")
    # Units stop after their trial under way: partial blocks count too, as in lida experiment.
    assert 60 <= len(trials) < 200 * 60
    assert summary["trials"] == len(trials)


def test_ctrl_c_stops_run_sweep_within_its_point(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"name: long\nexperiment: {PAPER}\n"
        "set: [plots=false, \"protocol.params.experiments=[exp1]\", protocol.params.blocks=200]\n"
        "points:\n  - {seed: 1}\n  - {seed: 2}\n"
    )
    out = tmp_path / "out"
    code = f"import sys, lida\nlida.run_sweep({str(sweep)!r}, sys.argv[1], threads=2)\nprint('not interrupted')\n"
    child = run_python(code, out)
    units = out / "point-000" / ".units"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (units.is_dir() and len(list(units.iterdir())) >= 2):
        time.sleep(0.05)
    assert units.is_dir(), child.communicate()
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    assert child.returncode == -signal.SIGINT, (stdout, stderr)
    assert stderr.rstrip().splitlines()[-1] == "KeyboardInterrupt"
    assert json.loads((out / "point-000" / "summary.json").read_text())["interrupted"] is True
    assert not (out / "point-001").exists()


def test_ctrl_c_stops_an_agent_run_and_leaves_it_usable(tmp_path):
    code = (
        "import sys, lida\n"
        f"agent = lida.Agent({str(DEMO)!r}, record=[])\n"
        "print('running', flush=True)\n"
        "try:\n"
        "    agent.run(10**12)\n"
        "except KeyboardInterrupt:\n"
        "    ticks = agent.tick_count\n"
        "    agent.run(5)\n"
        "    print('interrupted', ticks > 0, agent.tick_count == ticks + 5)\n"
    )
    child = run_python(code, tmp_path)
    assert child.stdout.readline() == "running\n"
    time.sleep(0.5)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=30)
    assert child.returncode == 0, stderr
    assert stdout == "interrupted True True\n"
