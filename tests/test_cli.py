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
    from hacob_mj import trial_log

    def disk_full(self, path):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(trial_log.TrialLog, "save", disk_full)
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


# --- no silent overwrites: a file that exists is someone's until --overwrite says not ---

QUICK = ["trial", "--env", KIN, "--condition", "F-RmB", "--iterations", "200", "--no-progress"]


def test_trial_refuses_to_replace_a_file_before_running(tmp_path, monkeypatch, capsys):
    from hacob_mj.experiment import trial
    real = trial.run_trial
    monkeypatch.setattr(trial, "run_trial", lambda *a, **k: pytest.fail("the trial ran before the refusal"))
    mine = tmp_path / "mydata.npz"
    mine.write_bytes(b"a user's own data")
    assert main([*QUICK, "--out", str(mine)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"--out: {mine} already exists" in err and "--overwrite" in err
    assert mine.read_bytes() == b"a user's own data"
    # a sidecar of another trial counts too: it would be replaced as well
    (tmp_path / "t.timing.json").write_text("{}")
    assert main([*QUICK, "--out", str(tmp_path / "t.npz")]) == EXIT_BAD_INPUT
    assert f"{tmp_path / 't.timing.json'} already exists" in capsys.readouterr().err
    assert not (tmp_path / "t.npz").exists()
    monkeypatch.setattr(trial, "run_trial", real)
    assert main([*QUICK, "--out", str(mine), "--overwrite"]) == 0
    from hacob_mj import trial_log
    assert trial_log.load(mine).meta["iterations"] == 200


def test_render_refuses_to_replace_a_file(tmp_path, capsys):
    picture = tmp_path / "ball.png"
    picture.write_bytes(b"not ours")
    assert main(["render", "--motor", *["0"] * 12, "--out", str(picture)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"--out: {picture} already exists" in err and "--overwrite" in err
    assert picture.read_bytes() == b"not ours"


def test_bench_json_refuses_to_replace_a_file(tmp_path, capsys):
    figures = tmp_path / "bench.json"
    figures.write_text("mine")
    assert main(["bench", "world", "--json", str(figures)]) == EXIT_BAD_INPUT
    assert f"--json: {figures} already exists" in capsys.readouterr().err and figures.read_text() == "mine"


# --- sizes and counts: refused with the number, before anything allocates or runs --------

def test_bench_counts_must_be_positive(capsys):
    for option in ("--world-episodes", "--world-repeats"):
        assert main(["bench", "world", option, "0"]) == EXIT_BAD_INPUT
        assert f"error: {option} must be a positive integer; got 0" in capsys.readouterr().err
    assert main(["bench", "learner", "--learner-sizes", "10,x"]) == EXIT_BAD_INPUT
    assert "--learner-sizes must be positive integers" in capsys.readouterr().err


def test_a_trial_too_big_for_memory_is_refused_with_the_numbers(tmp_path, monkeypatch, capsys):
    from hacob_mj.experiment import memory
    monkeypatch.setattr(memory, "available_bytes", lambda: 16 * 2**30)
    out = tmp_path / "t.npz"
    assert main([*QUICK[:-3], "--iterations", "99999999999", "--no-progress", "--out", str(out)]) == EXIT_BAD_INPUT
    # F-RmB on the planar world: 100 + 99 999 999 999 episodes of (12 + 25 + 1) float64 + an int16
    assert ("--iterations 99999999999: a trial of 100000000099 episodes needs at least 27.8 TiB of memory for its "
            "log alone, and this machine has 16 GiB available") in capsys.readouterr().err
    assert not out.exists()


def test_a_suite_too_big_for_memory_is_refused_before_any_trial(tmp_path, monkeypatch, capsys):
    from hacob_mj.experiment import memory
    monkeypatch.setattr(memory, "available_bytes", lambda: 16 * 2**30)
    out = tmp_path / "run"
    rc = main(["run", "smoke", "--iterations", "99999999999", "--workers", "2", "--out", str(out), "--no-progress"])
    assert rc == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    # the largest trial (H-*: 6 interests) twice, one per worker
    assert ("iterations 99999999999: a trial of 100000000099 episodes needs at least 31.5 TiB of memory for its log "
            "alone; 2 trials at once need 62.9 TiB, and this machine has 16 GiB available") in err
    assert "failed" not in err and not (out / "manifest.json").exists()


def test_trial_and_run_both_refuse_zero_iterations(tmp_path, capsys):
    assert main([*QUICK[:-3], "--iterations", "0", "--out", str(tmp_path / "t.npz")]) == EXIT_BAD_INPUT
    assert "--iterations must be a positive integer, got 0" in capsys.readouterr().err
    assert main(["run", "smoke", "--iterations", "0", "--out", str(tmp_path / "run")]) == EXIT_BAD_INPUT
    assert "--iterations must be a positive integer, got 0" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


# --- messages that name the thing ------------------------------------------------------

def test_a_suite_file_that_is_not_utf8_is_named(tmp_path, capsys):
    bad = tmp_path / "latin1.toml"
    bad.write_bytes('description = "caf\xe9"\n'.encode("latin-1"))
    assert main(["run", str(bad), "--out", str(tmp_path / "run")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"{bad}: not UTF-8 text, as TOML must be (byte 18: invalid continuation byte)" in err


def test_render_names_a_file_that_is_not_a_trial(tmp_path, capsys):
    import pickle
    other = tmp_path / "other.npz"
    other.write_bytes(pickle.dumps({"m": [0.0] * 12}))
    assert main(["render", "--trial", str(other), "--iteration", "0", "--out", str(tmp_path / "x.png")]) == 2
    assert (f"{other}: not a trial file: not an .npz archive (numpy could only try to read it as a pickle, which "
            "hacob-mj never does)") in capsys.readouterr().err
    import numpy as np
    np.save(tmp_path / "array.npy", np.zeros(3))
    assert main(["render", "--trial", str(tmp_path / "array.npy"), "--iteration", "0",
                 "--out", str(tmp_path / "x.png")]) == 2
    assert "array.npy: not a trial file: a single .npy array, not an .npz archive" in capsys.readouterr().err


def test_render_reads_negative_infinity_and_exponents_as_numbers(tmp_path, capsys):
    out = str(tmp_path / "x.png")
    for bad in ("-inf", "-Infinity", "-nan"):
        assert main(["render", "--motor", *["0"] * 11, bad, "--out", out]) == EXIT_BAD_INPUT, bad
        assert "--motor values must be finite" in capsys.readouterr().err
    # a negative exponent is a number too: then the count is what is wrong
    assert main(["render", "--motor", "-1e-3", "-2.5E+0", "--out", out]) == EXIT_BAD_INPUT
    assert "takes 12 motor numbers; got 2" in capsys.readouterr().err


def test_run_out_at_a_file_is_bad_input(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    assert main(["run", "smoke", "--out", str(tmp_path / "file"), "--no-progress"]) == EXIT_BAD_INPUT
    assert f"--out {tmp_path / 'file'} is a file, not a folder" in capsys.readouterr().err
    assert main(["run", "smoke", "--out", str(tmp_path / "file" / "sub"), "--no-progress", "--no-report"]) == 2
    assert f"{tmp_path / 'file'} is a file, not a folder" in capsys.readouterr().err


# --- the commands describe themselves, and list keeps its columns -----------------------

def test_every_command_has_a_description():
    from hacob_mj.cli import COMMANDS, build_parser
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name in COMMANDS:
        assert sub.choices[name].description, name


def test_list_rows_never_run_into_their_text(capsys):
    import re
    assert main(["list"]) == 0
    sections, heading = {}, None
    for line in capsys.readouterr().out.splitlines():
        if not line.startswith(" "):
            heading = line
            sections[heading] = []
        elif re.match(r"^  \S", line) and not line.endswith(":"):
            sections[heading].append(line)
    for heading, rows in sections.items():
        # a name, two spaces at least, its text; and one column for the texts of a section
        starts = {m.end() if (m := re.match(r"^  \S+ {2,}(?=\S)", row)) else row for row in rows}
        assert len(starts) == 1 and isinstance(starts.pop(), int), (heading, rows)
