"""lida.run_experiment writes the files of `lida experiment`,
byte for byte: every file, the plots included (nothing differs legitimately: the output folder's
path is in none of them, and the --set texts recorded in effective_config.yaml are the same)."""

import filecmp
import subprocess

import lida
from conftest import LIDA_BIN, PAPER, PAPER_SMALL, set_args

# Both experiments and the control, shortened: one block, one sequence of 10 lifts at 3 rates.
SMALL = {**PAPER_SMALL, "protocol.params.training_trials": 10, "protocol.params.switch_rates": "[0.9, 0.5, 0.1]"}


def test_the_files_are_those_of_lida_experiment_byte_for_byte(tmp_path):
    cli, py = tmp_path / "cli", tmp_path / "py"
    # The command runs beside the Python run (on another core when there is one).
    command = subprocess.Popen([LIDA_BIN, "experiment", PAPER, "--out", cli, "--seed", "5", *set_args(SMALL),
                                "--progress", "none"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    result = lida.run_experiment(PAPER, py, set=SMALL, seed=5)
    assert command.wait() == 0, command.stderr.read()
    names = sorted(p.name for p in cli.iterdir())
    assert names == sorted(p.name for p in py.iterdir())
    assert {"fig2.png", "fig3.png", "summary.json", "trials.csv", "effective_config.yaml", "report.md"} <= set(names)
    match, mismatch, errors = filecmp.cmpfiles(cli, py, names, shallow=False)
    assert (mismatch, errors) == ([], [])
    assert result.files == sorted(result.files) and set(result.files) == set(names)
