"""The command's answers to bad input and failures: a message naming the problem, an exit
code per kind, and nothing run or lost before the input is known to be good."""
import pytest

from hacob_mj.cli import EXIT_BAD_INPUT, EXIT_OS_ERROR, EXIT_SIMULATION, main

KIN = "planar_tools_kinematic"
# a trial this long would take hours: a refusal that comes quickly came before running it
FOREVER = ["trial", "--env", KIN, "--condition", "H-P-AMB", "--iterations", "100000000", "--no-progress"]


def test_trial_out_is_checked_before_the_trial_runs(tmp_path, capsys):
    assert main([*FOREVER, "--out", str(tmp_path)]) == EXIT_BAD_INPUT
    assert f"--out {tmp_path} is a folder" in capsys.readouterr().err
    (tmp_path / "file").write_text("a regular file")
    assert main([*FOREVER, "--out", str(tmp_path / "file" / "sub" / "trial-0.npz")]) == EXIT_BAD_INPUT
    assert f"{tmp_path / 'file'} is a file, not a folder" in capsys.readouterr().err
    (tmp_path / "trial-0.timing.json").mkdir()
    assert main([*FOREVER, "--out", str(tmp_path / "trial-0.npz")]) == EXIT_BAD_INPUT
    assert "timing file" in capsys.readouterr().err
    assert not (tmp_path / "trial-0.npz").exists()


def test_file_system_errors_are_named_with_their_own_exit_code(tmp_path, monkeypatch, capsys):
    from hacob_mj.experiment import log

    def disk_full(self, path):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(log.TrialLog, "save", disk_full)
    out = tmp_path / "t.npz"
    rc = main(["trial", "--env", KIN, "--condition", "H-P-AMB", "--iterations", "3", "--no-progress", "--out", str(out)])
    assert rc == EXIT_OS_ERROR
    assert f"error: No space left on device: {out}" in capsys.readouterr().err


def test_an_unstable_simulation_is_named_with_its_own_exit_code(tmp_path, monkeypatch, capsys):
    from hacob_mj.envs.base import SimulationError
    from hacob_mj.experiment import trial

    def unstable(*args, **kwargs):
        raise SimulationError("episode 0: MuJoCo warning mjWARN_BADQACC (1 times, last info 3)")

    monkeypatch.setattr(trial, "run_trial", unstable)
    rc = main(["trial", "--condition", "H-P-AMB", "--iterations", "3", "--no-progress", "--out", str(tmp_path / "t.npz")])
    assert rc == EXIT_SIMULATION
    assert "error: the simulation is unstable: episode 0: MuJoCo warning mjWARN_BADQACC" in capsys.readouterr().err


def test_other_runtime_errors_are_not_hidden(tmp_path, monkeypatch):
    from hacob_mj.experiment import trial

    def bug(*args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(trial, "run_trial", bug)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["trial", "--condition", "H-P-AMB", "--iterations", "3", "--no-progress", "--out", str(tmp_path / "t.npz")])


def test_analyze_out_must_be_a_folder(tmp_path, capsys):
    (tmp_path / "report").write_text("a file")
    assert main(["analyze", str(tmp_path), "--out", str(tmp_path / "report")]) == EXIT_BAD_INPUT
    assert "is a file; the report goes into a folder" in capsys.readouterr().err
