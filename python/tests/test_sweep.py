"""lida.run_sweep: sweep.csv as `lida sweep` writes it, byte for byte, and each point's results."""

import lida
from conftest import PAPER, lida_cli


def test_a_sweep_gives_its_table_and_points(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"name: small\nexperiment: {PAPER}\n"
        "set: [plots=false, \"protocol.params.experiments=[exp1]\", protocol.params.blocks=1]\n"
        "points:\n  - {agent.modules.sms.params.sensor_noise: 0.002}\n  - {agent.modules.sms.params.sensor_noise: 0.004}\n"
        "summary: [fig2.peak_duration_ticks, passed]\n"
    )
    result = lida.run_sweep(sweep, tmp_path / "out", plots=False)
    cli = lida_cli("sweep", sweep, "--out", tmp_path / "cli", "--progress", "none", "--no-plots")
    assert cli.returncode == 0
    assert (tmp_path / "out" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    assert (result.points_done, result.points_total) == (2, 2)
    assert len(result.sweep) == 2 and "fig2.peak_duration_ticks" in result.sweep.columns
    assert [p.summary["fig2"]["peak_duration_ticks"] for p in result.points] == list(result.sweep["fig2.peak_duration_ticks"])
