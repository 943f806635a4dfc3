"""Running suites: planning, resume, failures, the manifest, and (with the real learner)
a smoke suite end to end and a run killed with SIGKILL then resumed."""
import json
import os
import zlib
from pathlib import Path

import numpy as np
import pytest

from hacob_mj import THREAD_VARS
from hacob_mj import trial_log
from hacob_mj.trial_summary import write_summary
from hacob_mj.experiment import plan as P
from hacob_mj.experiment import suite as S
from hacob_mj.experiment.lock import exclusive_lock
from hacob_mj.experiment.plan import inspect_trial, plan
from hacob_mj.experiment.pool import single_thread_blas
from hacob_mj.experiment.suite_file import Suite, SuiteCondition


# --- a fake trial function: the orchestration is tested without the learner's cost ------

def fake_config(name, overrides):
    return {"name": name, "bootstrap": 5, **overrides}


def fake_trial(task, on_progress):
    if task.overrides.get("fail"):
        raise RuntimeError(f"boom in {task.relpath}")
    if task.overrides.get("die"):
        os._exit(7)
    rng = np.random.default_rng([task.seed, zlib.crc32(task.label.encode())])
    n = task.episodes
    for _ in range(n):
        on_progress(1)
    return trial_log.TrialLog(
        m=rng.uniform(-1, 1, (n, 12)), s=rng.uniform(-1, 1, (n, 25)),
        babbling_module=np.full(n, 1), interests=rng.uniform(0, 1, (n, 6)),
        tool_iteration=np.arange(2), tool_goal=np.zeros((2, 2)), tool_choice=np.array([3, 6]),
        meta={"env": task.world, "condition": task.condition, "seed": task.seed,
              "iterations": task.iterations, "bootstrap": task.config["bootstrap"],
              "config": task.config, **({"label": task.label} if task.label != task.condition else {}),
              **({"world_revision": task.revision} if task.revision != 1 else {})})


FAKE = f"{fake_trial.__module__}:fake_trial"


def make_suite(conditions=(("A", "H-RMB", {}), ("B", "F-RmB", {})), seeds=(0, 1, 2), iterations=20):
    return Suite(name="t", path=Path("t.toml"), world="planar_tools_kinematic", iterations=iterations,
                 seeds=tuple(seeds), conditions=tuple(SuiteCondition(l, n, o) for l, n, o in conditions))


def run(suite, out, **kw):
    kw.setdefault("workers", 2)
    return S.run_suite(suite, out, trial_ref=FAKE, config_of=fake_config, progress=False,
                       echo=lambda text: None, **kw)


def files(out):
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(Path(out).glob("*/trial-*.npz"))
            if not p.name.endswith(".summary.npz")}


def test_plan_is_seed_major_with_folders_per_label():
    tasks = plan(make_suite(), fake_config)
    assert [t.relpath for t in tasks[:4]] == ["A/trial-0.npz", "B/trial-0.npz", "A/trial-1.npz", "B/trial-1.npz"]
    assert all(t.episodes == 25 for t in tasks) and tasks[1].config == {"name": "F-RmB", "bootstrap": 5}


def test_inspect_missing_done_broken_conflict(tmp_path):
    task = plan(make_suite(), fake_config)[0]
    assert inspect_trial(task, tmp_path)[0] == "missing"
    path = fake_trial(task, lambda n: None).save(tmp_path / task.relpath)
    state, why = inspect_trial(task, tmp_path)      # complete, but a trial is done with its summary
    assert state == "unsummarised" and "trial-0.summary.npz: missing" in why
    write_summary(path)
    assert inspect_trial(task, tmp_path) == ("done", "")
    # the summary of another trial at its place is not its summary
    other_task = plan(make_suite(), fake_config)[2]
    other = fake_trial(other_task, lambda n: None).save(tmp_path / "other" / "trial-1.npz")
    (tmp_path / "A" / "trial-0.summary.npz").write_bytes(write_summary(other).read_bytes())
    assert inspect_trial(task, tmp_path)[0] == "unsummarised"
    write_summary(path)
    other = plan(make_suite(iterations=21), fake_config)[0]
    state, why = inspect_trial(other, tmp_path)
    assert state == "conflict" and "iterations" in why
    other = plan(make_suite(conditions=(("A", "H-RMB", {"k": 3}),)), fake_config)[0]
    state, why = inspect_trial(other, tmp_path)
    assert state == "conflict" and "config" in why
    path.write_bytes(path.read_bytes()[:-100])
    assert inspect_trial(task, tmp_path)[0] == "broken"


def test_run_then_rerun_skips_everything(tmp_path):
    out = tmp_path / "run"
    first = run(make_suite(), out)
    assert first.ok and (first.planned, first.done, first.reused) == (6, 6, 0)
    got = files(out)
    assert sorted(got) == [f"{l}/trial-{s}.npz" for l in "AB" for s in range(3)]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["finished"] and manifest["counts"] == {"done": 6}
    assert all(not t["reused"] and t["wall_time_s"] >= 0 and t["cpu_time_s"] >= 0 for t in manifest["trials"])
    timing = json.loads((out / "A" / "trial-0.timing.json").read_text())
    assert timing["episodes"] == 25 and timing["cpu_time_s"] >= 0 and timing["host"]
    again = run(make_suite(), out)
    assert (again.done, again.reused) == (0, 6) and files(out) == got
    assert all(t["reused"] for t in json.loads((out / "manifest.json").read_text())["trials"])


def test_same_bytes_with_any_number_of_workers_and_in_pieces(tmp_path):
    run(make_suite(), tmp_path / "one", workers=1)
    run(make_suite(seeds=(0,)), tmp_path / "pieces", workers=3)
    run(make_suite(), tmp_path / "pieces", workers=3)
    assert files(tmp_path / "one") == files(tmp_path / "pieces")


def test_corrupted_and_truncated_files_are_rerun(tmp_path):
    out = tmp_path / "run"
    run(make_suite(), out)
    good = files(out)
    (out / "A/trial-1.npz").write_bytes(good["A/trial-1.npz"][: len(good["A/trial-1.npz"]) // 2])
    data = bytearray(good["B/trial-2.npz"])
    data[len(data) // 2] ^= 0xFF  # one flipped byte: the zip CRC catches it
    (out / "B/trial-2.npz").write_bytes(bytes(data))
    (out / "A/.trial-0.npz.x1y2.tmp").write_bytes(b"half a file")  # left by a killed run
    again = run(make_suite(), out)
    assert (again.done, again.reused) == (2, 4)
    assert files(out) == good and not list(out.glob("*/.*.tmp"))


def test_each_trial_gets_its_summary_and_resume_writes_a_missing_one(tmp_path):
    from hacob_mj import summary_file as sfile
    from hacob_mj.run_folder import summary_path, timing_path
    out = tmp_path / "run"
    run(make_suite(), out)
    for rel in files(out):
        trial, beside = out / rel, summary_path(out / rel)
        summary = sfile.load(beside)
        assert sfile.identity(summary.meta["trial"]) == sfile.identity(trial_log.load(trial).meta)
        timing = json.loads(timing_path(trial).read_text())
        assert summary.meta["timing"] == {k: timing[k] for k in ("wall_time_s", "cpu_time_s", "host")}
        # the worker's summary is the one `summarize` makes of the file
        assert write_summary(trial, dest=tmp_path / "again.npz").read_bytes() == beside.read_bytes()
    trials = files(out)
    (out / "A" / "trial-1.summary.npz").unlink()                 # killed between the two files
    (out / "B" / "trial-2.summary.npz").write_bytes(b"broken")
    again = run(make_suite(), out)
    assert (again.done, again.reused) == (0, 6) and files(out) == trials     # no trial ran again
    for rel in ("A/trial-1.npz", "B/trial-2.npz"):
        assert sfile.load(summary_path(out / rel)).meta["trial"]["seed"] == int(rel[-5])


def test_cli_runs_slices_of_seeds(tmp_path, monkeypatch, capsys):
    from hacob_mj.cli import main
    monkeypatch.setattr(S, "DEFAULT_TRIAL", FAKE)
    suite = tmp_path / "four.toml"
    suite.write_text('world = "planar_tools_kinematic"\niterations = 10\ntrials = 4\nconditions = ["H-RMB"]\n')
    out = tmp_path / "out"
    common = ["--out", str(out), "--workers", "2", "--no-progress", "--no-report"]
    assert main(["run", str(suite), "--seeds", "1-2", *common]) == 0
    assert "1 conditions x 2 trials (seeds 1-2) x 10 iterations" in capsys.readouterr().err
    assert sorted(files(out)) == ["H-RMB/trial-1.npz", "H-RMB/trial-2.npz"]
    assert main(["run", str(suite), "--seeds", "0,2-3", *common]) == 0
    assert "1 of 3 trials already complete" in capsys.readouterr().err
    assert sorted(files(out)) == [f"H-RMB/trial-{s}.npz" for s in range(4)]
    assert json.loads((out / "manifest.json").read_text())["seeds"] == [0, 2, 3]
    before = files(out)
    for seeds, message in (("3-1", "the range '3-1' runs backwards (write 1-3)"),
                           ("2,x", "'x' is not a seed or a range A-B"),
                           ("1,1", "seed(s) 1 given twice"),
                           ("3-5", "suite 'four' has no seed 4-5 (its seeds: 0-3; --trials N plans seeds 0..N-1)")):
        assert main(["run", str(suite), "--seeds", seeds, *common]) == 2
        assert f"--seeds: {message}" in capsys.readouterr().err
    assert files(out) == before
    assert main(["run", str(suite), "--trials", "6", "--seeds", "4-5", *common]) == 0
    assert sorted(files(out))[-2:] == ["H-RMB/trial-4.npz", "H-RMB/trial-5.npz"]


def test_complete_files_of_another_plan_are_not_overwritten_silently(tmp_path):
    out = tmp_path / "run"
    run(make_suite(), out)
    before = files(out)
    with pytest.raises(ValueError, match="6 complete trial file.*another plan.*--overwrite"):
        run(make_suite(iterations=30), out)
    assert files(out) == before
    redo = run(make_suite(iterations=30), out, overwrite=True)
    assert redo.done == 6 and files(out) != before


def test_a_failing_trial_and_a_dying_worker_do_not_stop_the_others(tmp_path):
    suite = make_suite(conditions=(("A", "H-RMB", {}), ("bad", "H-RMB", {"fail": True}),
                                   ("dead", "H-RMB", {"die": True})), seeds=(0, 1))
    out = tmp_path / "run"
    outcome = run(suite, out)
    assert not outcome.ok and outcome.done == 2
    errors = {task.relpath: result["error"] for task, result in outcome.failed}
    assert set(errors) == {"bad/trial-0.npz", "bad/trial-1.npz", "dead/trial-0.npz", "dead/trial-1.npz"}
    assert "RuntimeError: boom in bad/trial-0.npz" in errors["bad/trial-0.npz"]
    assert "worker process died (exit code 7)" in errors["dead/trial-1.npz"]
    assert sorted(files(out)) == ["A/trial-0.npz", "A/trial-1.npz"]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"] == {"done": 2, "failed": 4}
    failed = [t for t in manifest["trials"] if t["status"] == "failed"]
    assert any("RuntimeError: boom" in t["traceback"] for t in failed)


def test_one_run_at_a_time_per_folder(tmp_path):
    with exclusive_lock(tmp_path):
        with pytest.raises(ValueError, match="another hacob-mj run"):
            run(make_suite(), tmp_path)


def test_workers_get_one_blas_thread(tmp_path, monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "8")
    with single_thread_blas():
        assert all(os.environ[v] == "1" for v in THREAD_VARS)
    assert os.environ["OMP_NUM_THREADS"] == "8"


def fail_on_seed_1(task, on_progress):
    if task.seed == 1:
        raise ValueError("seed 1 is cursed")
    return fake_trial(task, on_progress)


def test_cli_reports_failures_with_exit_code_1(tmp_path, monkeypatch, capsys):
    from hacob_mj.cli import main
    monkeypatch.setattr(S, "DEFAULT_TRIAL", f"{fail_on_seed_1.__module__}:fail_on_seed_1")
    suite = tmp_path / "two.toml"
    suite.write_text('world = "planar_tools_kinematic"\niterations = 10\ntrials = 2\nconditions = ["H-RMB"]\n')
    rc = main(["run", str(suite), "--out", str(tmp_path / "out"), "--workers", "2", "--no-progress", "--no-report"])
    err = capsys.readouterr().err
    assert rc == 1 and "failed: H-RMB/trial-1.npz: ValueError: seed 1 is cursed" in err
    assert (tmp_path / "out/H-RMB/trial-0.npz").is_file()


def test_cli_refuses_a_bad_suite_before_running(tmp_path, capsys):
    from hacob_mj.cli import main
    bad = tmp_path / "bad.toml"
    bad.write_text('world = "planar_tools_kinematic"\niterations = 10\ntrials = 1\n'
                   'conditions = [{ name = "H-P-AMB", overrides = { model_babbling = { epsilon = 2 } } }]\n')
    rc = main(["run", str(bad), "--out", str(tmp_path / "out")])
    assert rc == 2 and f"{bad}: conditions[0].overrides.model_babbling.epsilon" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


# --- with the real learner (kinematic world, short trials) --------------------------------

REAL = '''world = "planar_tools_kinematic"
iterations = {iterations}
trials = {trials}
conditions = ["F-RGB", "H-RMB", "H-P-AMB", "H-P-AMB-CTC",
              {{ name = "H-P-AMB", label = "H-P-AMB-k5", overrides = {{ interest_measure = {{ k = 5 }} }} }}]
'''


def real_suite(tmp_path, iterations=150, trials=2):
    from hacob_mj.experiment.suite_file import load_suite
    path = tmp_path / "real.toml"
    path.write_text(REAL.format(iterations=iterations, trials=trials))
    return path, load_suite(path)


def test_smoke_suite_end_to_end_with_report(tmp_path, capsys):
    from hacob_mj.cli import main
    out = tmp_path / "smoke"
    assert main(["run", "smoke", "--out", str(out), "--workers", "2", "--no-progress"]) == 0
    names = ["F-RGB", "F-RmB", "H-GR-AMB", "H-P-AMB", "H-P-AMB-CTC", "H-RMB"]
    assert set(files(out)) == {f"{n}/trial-0.npz" for n in names}
    for path in out.glob("*/trial-0.npz"):
        log = trial_log.load(path)
        assert log.meta["env"] == "planar_tools_kinematic" and log.n == 100 + log.meta["iterations"]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["suite"] == "smoke" and manifest["counts"] == {"done": 6} and manifest["finished"]
    report = json.loads((out / "report.json").read_text())
    assert sorted(report["conditions"]) == names and (out / "report.md").is_file()
    capsys.readouterr()
    assert main(["run", "smoke", "--out", str(out), "--no-progress", "--no-report"]) == 0
    assert "6 of 6 trials already complete" in capsys.readouterr().err
    # a foreign trial in the folder (another suite's, another length) stays out of the report
    stray = trial_log.load(out / "H-RMB/trial-0.npz")
    stray.meta["iterations"] -= 100
    for name in ("m", "s", "babbling_module", "interests"):
        setattr(stray, name, getattr(stray, name)[:-100])
    stray.save(out / "other" / "trial-9.npz")
    figures = {p.name: p.stat().st_mtime_ns for p in out.glob("*.png")}
    assert len(figures) >= 6
    assert main(["run", "smoke", "--out", str(out), "--no-progress", "--no-figures"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert sorted(report["conditions"]) == names and report["conditions"]["H-RMB"]["trials"] == 1
    assert report["figures"] == {} and {p.name: p.stat().st_mtime_ns for p in out.glob("*.png")} == figures
    assert main(["run", "smoke", "--out", str(out), "--no-report", "--no-figures"]) == 2
    assert "--no-figures is for the report" in capsys.readouterr().err


def test_relabelled_condition_is_its_own_trial(tmp_path):
    _, suite = real_suite(tmp_path, iterations=60, trials=1)
    out = tmp_path / "out"
    assert S.run_suite(suite, out, workers=2, progress=False, echo=lambda t: None).ok
    a, b = trial_log.load(out / "H-P-AMB/trial-0.npz"), trial_log.load(out / "H-P-AMB-k5/trial-0.npz")
    assert "label" not in a.meta and b.meta["label"] == "H-P-AMB-k5"
    assert a.meta["config"]["k"] == 20 and b.meta["config"]["k"] == 5


def _alive(pgid):
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_sigkill_mid_run_then_resume_gives_the_same_bytes(tmp_path):
    import signal
    import subprocess
    import sys
    import time
    path, suite = real_suite(tmp_path)
    reference = tmp_path / "reference"
    assert S.run_suite(suite, reference, workers=1, progress=False, echo=lambda t: None).ok
    want = files(reference)
    assert len(want) == 10

    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "hacob_mj.cli", "run", str(path), "--out", str(out),
                             "--workers", "2", "--no-progress", "--no-report"],
                            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        done = [p for p in out.glob("*/trial-*.npz") if trial_log.is_complete(p)]
        if len(done) >= 3:
            break
        time.sleep(0.02)
    assert proc.poll() is None, proc.stderr.read().decode()
    os.kill(proc.pid, signal.SIGKILL)   # the driver only: its orphaned workers must go too
    proc.wait()
    deadline = time.monotonic() + 15
    while _alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(proc.pid), "worker processes outlived the killed run"

    present = sorted(p for p in out.glob("*/trial-*.npz") if not p.name.endswith(".summary.npz"))
    assert 3 <= len(present) < 10
    for p in present:  # nothing that looks like a trial file is anything but a whole one
        assert trial_log.is_complete(p), p
    manifest = json.loads((out / "manifest.json").read_text())
    assert not manifest["finished"]

    resumed = S.run_suite(suite, out, workers=2, progress=False, echo=lambda t: None)
    assert resumed.ok and resumed.reused == len(present) and resumed.done == 10 - len(present)
    assert files(out) == want
    assert not list(out.glob("*/.*.tmp"))


def test_every_broken_file_to_rerun_is_named(tmp_path):
    import pickle
    out = tmp_path / "run"
    run(make_suite(), out)
    (out / "A/trial-1.npz").write_bytes(pickle.dumps("not a trial"))
    (out / "B/trial-2.npz").write_bytes(b"")
    said = []
    again = S.run_suite(make_suite(), out, trial_ref=FAKE, config_of=fake_config, progress=False,
                        echo=said.append, workers=2)
    assert (again.done, again.reused) == (2, 4)
    broken = next(text for text in said if "broken" in text).splitlines()
    assert broken[0] == "2 broken trial file(s) will be rerun:"
    assert broken[1] == (f"  {out / 'A/trial-1.npz'}: not a trial file: not an .npz archive (numpy could only "
                         "try to read it as a pickle, which hacob-mj never does)")
    assert broken[2].startswith(f"  {out / 'B/trial-2.npz'}: ")


def test_a_script_that_runs_a_suite_unguarded_is_told_what_is_missing(tmp_path):
    """Worker processes import the main script again ('spawn'): one that starts a suite at
    its top level starts it again in each worker, which dies. The error says so."""
    import subprocess
    import sys
    script = tmp_path / "unguarded.py"
    script.write_text(
        "from pathlib import Path\n"
        "from hacob_mj.cli import main\n"
        "Path('one.toml').write_text('world = \"planar_tools_kinematic\"\\niterations = 20\\ntrials = 1\\n'\n"
        "                            'conditions = [\"F-RmB\"]\\n')\n"
        "raise SystemExit(main(['run', 'one.toml', '--out', 'runs/one', '--workers', '1', '--no-progress',\n"
        "                       '--no-report']))\n")
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert (f"failed: F-RmB/trial-0.npz: worker process died while starting, before running any trial (exit code "
            f"2): worker processes start by importing the main module {script} again ('spawn'); if it runs a suite, "
            "or anything else, at its top level, put that under `if __name__ == \"__main__\":` "
            "(docs/extending.md)") in proc.stderr
    manifest = json.loads((tmp_path / "runs" / "one" / "manifest.json").read_text())
    assert "died while starting" in manifest["trials"][0]["error"]


def test_a_fresh_run_folder_skips_the_trials_a_study_has_summarised(tmp_path):
    """A study commits summaries, not trial files: resumed in a fresh checkout (no run
    folder), a run skips the trials whose summaries the study holds, and runs the rest
    to the bytes they would have had."""
    from hacob_mj.summarize_folder import summarize
    first = tmp_path / "first"
    run(make_suite(), first)
    study = tmp_path / "study"
    summarize(first, study, progress=False)
    for label in "AB":
        (study / label / "trial-2.summary.npz").unlink()          # seed 2 not yet in the study
    fresh = tmp_path / "fresh"
    outcome = run(make_suite(), fresh, summarised_in=[study])
    assert outcome.ok and (outcome.done, outcome.reused) == (2, 4)
    assert files(fresh) == {rel: data for rel, data in files(first).items() if rel.endswith("trial-2.npz")}
    entries = {t["file"]: t for t in json.loads((fresh / "manifest.json").read_text())["trials"]}
    assert entries["A/trial-0.npz"]["status"] == "done" and entries["A/trial-0.npz"]["reused"]
    assert entries["A/trial-0.npz"]["summarised_in"] == str(study / "A" / "trial-0.summary.npz")
    assert not entries["A/trial-2.npz"]["reused"] and "summarised_in" not in entries["A/trial-2.npz"]
    # a summary of another plan at a planned place is refused before anything runs
    other = tmp_path / "other"
    with pytest.raises(ValueError, match=r"4 summary file\(s\) in --skip-summarized folders are not of this "
                                         r"plan's trials, e.g. .*trial-0.summary.npz: its iterations is 20, planned 30"):
        run(make_suite(iterations=30), other, summarised_in=[study])
    assert not files(other)
    (study / "A" / "trial-1.summary.npz").write_bytes(b"not a summary")
    with pytest.raises(ValueError, match=r"1 summary file.*trial-1.summary.npz: not a trial summary: not an .npz archive"):
        run(make_suite(), tmp_path / "third", summarised_in=[study])
    with pytest.raises(ValueError, match=r"--skip-summarized .*nowhere: no such folder"):
        run(make_suite(), tmp_path / "fourth", summarised_in=[tmp_path / "nowhere"])


def test_cli_skip_summarized_needs_no_report(tmp_path, capsys):
    from hacob_mj.cli import main
    assert main(["run", "smoke", "--out", str(tmp_path / "out"), "--skip-summarized", str(tmp_path)]) == 2
    assert "--skip-summarized needs --no-report" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_trial_of_another_revision_of_its_world_is_another_trial(tmp_path, monkeypatch):
    # a world whose bytes changed on purpose raises its revision: what was made on the old
    # one is refused by a rerun and by a resumed study, not taken as up to date
    one = make_suite(conditions=(("A", "H-RMB", {}),), seeds=(0,))
    out = tmp_path / "run"
    run(one, out, workers=1)
    monkeypatch.setattr(P, "planned_revision", lambda world: 2)
    with pytest.raises(ValueError, match="its world_revision is 1, planned 2"):
        run(one, out, workers=1)
    with pytest.raises(ValueError, match="its world_revision is 1, planned 2"):
        run(one, tmp_path / "fresh", workers=1, summarised_in=[out])
    assert run(one, tmp_path / "new", workers=1).ok
    assert trial_log.read_meta(tmp_path / "new" / "A" / "trial-0.npz")["world_revision"] == 2
