"""lida.ConfigError and lida.RuntimeFailure: the command's texts, and the individual errors."""

import pytest

import lida
from conftest import EXP1_SMALL, LIFTING, PAPER, lida_cli, set_args


def cli_text(result, prefix="lida: "):
    assert result.stderr.startswith(prefix)
    return result.stderr[len(prefix):].rstrip("\n")


def test_a_bad_override_of_the_agent_has_the_text_of_lida_run():
    sets = {"modules.sms.params.theta": "x", "seed": -3}
    with pytest.raises(lida.ConfigError) as caught:
        lida.Agent(LIFTING, set=sets)
    cli = lida_cli("run", LIFTING, *set_args(sets), check=False)
    assert cli.returncode == 2
    assert str(caught.value) == cli_text(cli)
    assert str(caught.value).startswith("configuration errors:\n  ")
    assert caught.value.errors == [
        "--set[1] seed=-3: seed: expected an integer in [0, 9223372036854775807], got -3",
        '--set[0] modules.sms.params.theta=x: modules[8].params.theta: expected a number in [0, 100], got "x"',
    ]
    assert caught.value.diagnostics[1]["path"] == "modules[8].params.theta"
    assert isinstance(caught.value, ValueError)


def test_an_error_in_a_file_names_file_line_column_and_key(tmp_path):
    agent = tmp_path / "agent.yaml"
    text = LIFTING.read_text().replace("theta: 6.0", "theta: 6.0\n      thetta: 1.0", 1)
    assert text != LIFTING.read_text()
    agent.write_text(text)
    (tmp_path / "worlds").symlink_to(LIFTING.parent.parent / "worlds")
    with pytest.raises(lida.ConfigError) as caught:
        lida.Agent(agent)
    cli = lida_cli("run", agent, check=False)
    assert str(caught.value) == cli_text(cli)
    (error,) = caught.value.errors
    d = caught.value.diagnostics[0]
    assert d["file"] == str(agent) and d["line"] > 0 and d["column"] > 0
    assert error.startswith(f"{agent}:{d['line']}:{d['column']}: modules[8].params.thetta: unknown key 'thetta'")
    assert "did you mean 'theta'?" in error


def test_an_experiment_error_has_the_text_of_lida_experiment(tmp_path):
    sets = {**EXP1_SMALL, "protocol.params.blocks": 0}
    with pytest.raises(lida.ConfigError) as caught:
        lida.run_experiment(PAPER, tmp_path / "py", set=sets)
    cli = lida_cli("experiment", PAPER, "--out", tmp_path / "cli", *set_args(sets), check=False)
    assert cli.returncode == 2
    assert str(caught.value) == cli_text(cli)
    assert "protocol.params.blocks" in str(caught.value)


def test_a_folder_of_another_run_is_refused(tmp_path):
    lida.run_experiment(PAPER, tmp_path, set=EXP1_SMALL)
    with pytest.raises(lida.ConfigError, match=r"this output directory already holds files of another run"):
        lida.run_experiment(PAPER, tmp_path, set=EXP1_SMALL, seed=1)
    assert lida.run_experiment(PAPER, tmp_path, set=EXP1_SMALL, seed=1, overwrite=True).trials_done == 60


def test_a_failure_while_running_is_a_runtime_failure(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(lida.RuntimeFailure) as caught:
        lida.run_experiment(PAPER, blocker / "out", set=EXP1_SMALL)
    cli = lida_cli("experiment", PAPER, "--out", blocker / "out", *set_args(EXP1_SMALL), check=False)
    assert cli.returncode == 1
    assert str(caught.value) == cli_text(cli, "lida: error: ")
    assert str(caught.value).startswith(f"cannot create the output directory {blocker / 'out'}")


def test_bad_arguments_of_python_are_python_errors():
    with pytest.raises(ValueError, match=r"seed must be an integer of 0 or more, not -1"):
        lida.run_experiment(PAPER, set=EXP1_SMALL, seed=-1)
    with pytest.raises(ValueError, match=r"threads must be 1 … 1024, not 0"):
        lida.run_experiment(PAPER, set=EXP1_SMALL, threads=0)
    with pytest.raises(TypeError, match=r"set must be a dict"):
        lida.Agent(LIFTING, set="seed=1")
    with pytest.raises(ValueError, match=r"ticks must be 0 or more, not -2"):
        lida.Agent(LIFTING).run(-2)
