"""The examples of docs/python.md, on reduced runs: examples/python/fit_peak.py (one block of
60 lifts per evaluation) and examples/python/step_lifting.py (40 ticks)."""

import re
import subprocess
import sys

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run_example(name, *args):
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                            cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_fit_peak_puts_the_peak_at_23_ticks():
    out = run_example("fit_peak.py", "--blocks", 1, "--xtol", 2e-4)
    fitted = re.search(r"^fitted R = ([0-9.]+) mm \(sensor_noise = [0-9.]+ m; the agent file has 3 mm\), peak ([0-9.]+) ticks$",
                       out, re.M)
    assert fitted, out
    assert 2.0 < float(fitted.group(1)) < 5.0
    assert abs(float(fitted.group(2)) - 23) < 0.5
    evaluations = re.search(r"^evaluations: (\d+) reduced runs of experiment 1 \(1 blocks × 60 lifts\)$", out, re.M)
    assert evaluations and int(evaluations.group(1)) == len(re.findall(r"^  R = ", out, re.M)) >= 3
    assert re.search(r"^wall time: [0-9.]+ s \([0-9.]+ s per evaluation\)$", out, re.M), out


def test_step_lifting_steps_cycles_and_plots(tmp_path):
    png = tmp_path / "step.png"
    out = run_example("step_lifting.py", "--ticks", 40, "--out", png)
    cycles = re.findall(r"^cycle +(\d+): ticks +(\d+)- *(\d+),", out, re.M)
    assert len(cycles) >= 2
    assert [int(c) for c, _, _ in cycles] == list(range(len(cycles)))
    assert all(int(a) < int(b) for _, a, b in cycles) and int(cycles[-1][2]) == 40
    assert f"cognitive cycles, 40 ticks; largest error +" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
