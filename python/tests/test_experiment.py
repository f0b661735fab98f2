"""lida.run_experiment, run_sweep, load_results and registry against the `lida` command."""

import gc
import os
from pathlib import Path

import pandas as pd

import lida
from conftest import EXP1_SMALL, PAPER, lida_cli


def test_result_has_summary_tables_and_checks():
    result = lida.run_experiment(PAPER, set=EXP1_SMALL, seed=3)
    assert result.name == "paper" and result.temporary
    assert result.trials_done == result.trials_total == 60
    assert result.summary["trials"] == 60 and result.summary["interrupted"] is False
    assert isinstance(result.trials, pd.DataFrame) and len(result.trials) == 60
    assert list(result.fig2["duration_ticks"]) == list(range(6, 66))
    assert result.fig2 is result.tables["fig2_within_trial"]
    assert result.fig3 is result.tables["fig3_memory_of_errors"]
    assert result.probe is result.tables["probe"]
    assert set(result.tables) == {p[:-4] for p in result.files if p.endswith(".csv")}
    assert result.checks["fig2_peak_window"]["status"] in ("pass", "fail")
    assert result.summary["fig2"]["peak_duration_ticks"] == result.brief["fig2_peak_duration_ticks"]
    assert result.brief["checks"]["fig2_peak_window"] == result.checks["fig2_peak_window"]["status"]
    assert result.passed == result.summary["passed"]
    assert "experiment paper: 60/60 trials" in result.output
    try:
        result.nothing
    except AttributeError as e:
        assert "no table 'nothing'" in str(e) and "fig2_within_trial" in str(e)
    else:
        raise AssertionError("no AttributeError")


def test_a_temporary_folder_goes_with_its_result(tmp_path):
    result = lida.run_experiment(PAPER, set=EXP1_SMALL)
    folder = result.out
    assert folder.parent == Path(os.environ.get("TMPDIR", "/tmp")) and folder.name.startswith("lida-experiment-")
    kept = result.keep(tmp_path / "kept")
    assert (kept / "summary.json").exists()
    del result
    gc.collect()
    assert not folder.exists()
    assert lida.load_results(kept).summary["trials"] == 60


def test_two_runs_give_equal_tables(tmp_path):
    a = lida.run_experiment(PAPER, tmp_path / "a", set=EXP1_SMALL, seed=11, threads=2)
    b = lida.run_experiment(PAPER, tmp_path / "b", set=EXP1_SMALL, seed=11)
    assert a.tables.keys() == b.tables.keys()
    for name in a.tables:
        pd.testing.assert_frame_equal(a.tables[name], b.tables[name])
    assert a.summary == b.summary
    c = lida.run_experiment(PAPER, tmp_path / "c", set=EXP1_SMALL, seed=12)
    assert not a.trials.equals(c.trials)


def test_registry_is_what_lida_list_lists():
    types = lida.registry()
    listed = lida_cli("list").stdout
    names = [line.split()[0] for line in listed.splitlines() if line.startswith("  ") and not line.startswith("   ")]
    assert [t["type"] for t in types] == names
    by_name = {t["type"]: t for t in types}
    sms = by_name["lida.lift_sms"]
    assert sms["kind"] == "module" and sms["origin"] == "built-in"
    theta = next(p for p in sms["params"] if p["name"] == "theta")
    assert theta["type"] == "number" and theta["default"] in listed
    assert {t["kind"] for t in types} >= {"module", "task", "world", "protocol", "lida.eta_policy"}
