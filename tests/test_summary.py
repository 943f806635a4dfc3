"""The trial summary: what it holds (known answers on hand-built trials), its file (round
trip, refusals), `hacob-mj summarize`, and the report from summaries alone being the
report from the trial files."""
import json
import shutil

import numpy as np
import pytest

from hacob_mj import cli, trial_log
from hacob_mj import summary_file as sfile
from hacob_mj.analysis.synthetic import synthetic_log, waves_codes
from hacob_mj.analysis.trial_measures import from_summary, load_summaries
from hacob_mj.run_folder import find_inputs, summary_path
from hacob_mj.summarize_folder import summarize
from hacob_mj.trial_summary import summary_of, write_summary

N = 3_100        # 31 bins of 100


def known_log(seed=0):
    """Codes, boxes, ball positions and tool choices whose summary is known exactly."""
    codes = np.zeros(N, int)
    codes[1000:1050] = 1                                   # bin 10: 50 stick episodes
    codes[2000:2030] = 2                                   # bin 20: 30 object episodes
    codes[3050:] = 1                                       # bin 30, the last: 50 stick episodes
    boxes = np.zeros(N, int)
    boxes[[2001, 2002, 2500]] = [3, 3, 7]
    ball = np.tile([0.0, 1.2], (N, 1))
    ball[2000:2030] = [[-1.5, -1.5]] * 10 + [[0.5, 0.5]] * 20
    goals = np.array([[0.50, 0.50], [0.51, 0.51], [-1.0, 1.0]])
    log = synthetic_log(codes, seed=seed, positions={"object": ball}, boxes=boxes,
                        tool_choices=(np.array([150, 160, 2900]), goals, np.array([3, 6, 3])))
    log.babbling_module[100:200] = 4                       # bin 1: module 4 babbles throughout
    return log


def test_summary_holds_the_known_counts(tmp_path):
    s = sfile.load(sfile.save(summary_of(known_log(), tmp_path / "trial-0.npz"), tmp_path / "trial-0.summary.npz"))
    b = s["behaviour"]
    assert b.shape == (31, 3) and b.dtype == np.uint8
    assert b[10].tolist() == [50, 50, 0] and b[20].tolist() == [70, 0, 30] and b[30].tolist() == [50, 50, 0]
    assert b.sum() == N
    cols = s.meta["spec"]["module_columns"]
    assert cols == [-1, 1, 2, 3, 4, 5, 6]
    assert s["modules"][0].tolist() == [100, 0, 0, 0, 0, 0, 0]           # the bootstrap
    assert s["modules"][1, cols.index(4)] == 100 and s["modules"][2, cols.index(1)] == 100
    assert s["interests"].shape == (31, 6) and s["interests"].dtype == np.float32
    assert s["checkpoints"].tolist() == [0, 1000, 2000, 3000, 3100]
    box = s.meta["spec"]["measures"].index("box")
    assert s["exploration"][:, box].tolist() == [0, 0, 0, 2, 2]          # boxes 3 and 7, after episode 2000
    assert s.meta["no_box_first"] == 0
    # ball: 3 cells (rest, and the two places it was moved to), counts add up to the episodes
    assert sorted(s["ball_counts"].tolist()) == [10, 20, N - 30]
    assert s["ball_cells"][np.argmin(s["ball_counts"])] == 12 * 100 + 12    # (-1.5, -1.5): cell (12, 12)
    # tools: (0.50, 0.50) and (0.51, 0.51) share cell (62, 62), one choice of each tool there
    assert s.meta["spec"]["tool_options"] == [3, 6]
    assert s["tool_cells"].tolist() == [25 * 100 + 75, 62 * 100 + 62] and s["tool_counts"].tolist() == [[1, 0], [1, 1]]
    late = s.meta["late"]
    assert late["episodes"] == 600 and late["counts"] == [550, 50, 0]     # the last 20 % of 3000 iterations
    assert s.meta["trial"]["seed"] == 0 and s.meta["trial"]["file"] == "trial-0.npz"
    assert s.meta["waves"]["rule"]["window"] == 2000.0 and s.meta["waves"]["valid"] is False


def test_summary_measures_are_the_trials(tmp_path):
    """The report's measures of a summary: those of the trial, recomputed from its counts."""
    codes = waves_codes(12_100, 1500, 5000, seed=3)
    log = synthetic_log(codes, seed=3)
    t = from_summary(summary_of(log, tmp_path / "trial-3.npz"), tmp_path / "trial-3.npz", tmp_path / "trial-3.npz")
    from hacob_mj.analysis import behaviour_curves, late_percentages, overlapping_waves
    centres, pct = behaviour_curves(codes)
    assert np.array_equal(t.centres, centres) and np.allclose(t.pct, pct, atol=1e-12)
    assert t.waves["valid"] is overlapping_waves(centres, *pct) is True
    assert t.late_pct == pytest.approx(late_percentages(codes, 12_000))
    assert t.exploration["box_authors"] == t.exploration["box"] + 1


def test_summary_files_are_checked_and_named(tmp_path):
    path = sfile.save(summary_of(known_log(), tmp_path / "trial-0.npz"), tmp_path / "trial-0.summary.npz")
    good = path.read_bytes()
    path.write_bytes(good[: len(good) // 2])
    with pytest.raises(ValueError, match=f"{path}: unreadable summary"):
        sfile.load(path)
    summary = sfile.load(sfile.save(summary_of(known_log(), tmp_path / "trial-0.npz"), path))
    summary.meta["format_version"] = 99
    np.savez(path, **summary.arrays, meta=np.array(json.dumps(summary.meta)))
    with pytest.raises(ValueError, match="format version 99; this package reads version 1"):
        sfile.load(path)
    summary.meta["format_version"] = 1
    arrays = dict(summary.arrays, behaviour=summary["behaviour"][:-1])
    with pytest.raises(ValueError, match=r"behaviour has shape \(30, 3\), its meta says \(31, 3\)"):
        sfile.save(sfile.Summary(summary.meta, arrays), path)
    trial = known_log().save(tmp_path / "trial-1.npz")
    with pytest.raises(ValueError, match="not a trial summary"):
        sfile.load(trial)
    with pytest.raises(ValueError, match="ends in .npz"):
        summary_path(tmp_path / "trial-1.summary.npz")


def test_a_summary_does_not_count_as_a_trial_file(tmp_path):
    trial = known_log().save(tmp_path / "A" / "trial-0.npz")
    write_summary(trial)
    alone = tmp_path / "B" / "trial-4.summary.npz"
    alone.parent.mkdir()
    shutil.copy(summary_path(trial), alone)
    assert find_inputs(tmp_path) == [trial, alone]
    # two summaries of one trial are one trial given twice
    with pytest.raises(ValueError, match="trial-4.summary.npz: the same trial as .*trial-0.npz"):
        load_summaries(find_inputs(tmp_path))


def write_trials(root, conditions=("F-RGB", "H-RMB", "H-P-AMB", "H-P-AMB-CTC"), seeds=(0, 1, 2), n=12_100):
    rng = np.random.default_rng(1)
    for ci, cond in enumerate(conditions):
        for seed in seeds:
            hier = cond.startswith("H-")
            codes = waves_codes(n, 1500, 5000 + 100 * seed, seed=seed) if hier else np.zeros(n, int)
            k = 50 if hier else 0
            tools = (np.sort(rng.integers(100, n, k)), rng.uniform(-2, 2, (k, 2)), rng.choice([3, 6], k))
            synthetic_log(codes, condition=cond, seed=seed, tool_choices=tools,
                          positions={"hand": rng.uniform(-2, 2, (n, 2)) * 0.2 * (ci + 1)},
                          boxes=np.where(rng.uniform(size=n) < 0.01, rng.integers(1, 11, n), 0)
                          ).save(root / cond / f"trial-{seed}.npz")
            (root / cond / f"trial-{seed}.timing.json").write_text(
                json.dumps({"wall_time_s": 10.0 + seed, "cpu_time_s": 9.0 + seed, "host": "h"}))
    return root


def _without_inputs(report):
    return {k: v for k, v in report.items() if k not in ("run_dir", "inputs")}


def test_the_report_from_summaries_alone_is_the_report_from_trial_files(tmp_path, capsys):
    from hacob_mj.analysis.report import analyze
    trials = write_trials(tmp_path / "trials")
    assert cli.main(["summarize", str(trials), "--out", str(tmp_path / "sums"), "--no-progress"]) == 0
    assert "12 summaries written from trial files, 0 copied, 0 already up to date" in capsys.readouterr().out
    assert not list(trials.rglob("*.summary.npz"))         # --out: nothing beside the trial files
    # a mixed folder: some trials as files, the others as summaries only
    mixed = tmp_path / "mixed"
    shutil.copytree(trials, mixed)
    for cond in ("H-RMB", "H-P-AMB"):
        for p in (mixed / cond).glob("trial-*.npz"):
            p.unlink()
            shutil.copy(tmp_path / "sums" / cond / (p.stem + ".summary.npz"), p.parent)
    # the figures from summaries (how a committed study's report is made); the trial files'
    # report draws none: its figures come from the same per-trial measures
    from_trials = analyze(trials, tmp_path / "r_trials", figures=False)
    from_sums = analyze(tmp_path / "sums", tmp_path / "r_sums")
    assert from_trials["inputs"] == {"trial_files": 12, "summaries": 0, "summaries_beside_trial_files": 0}
    assert from_sums["inputs"] == {"trial_files": 0, "summaries": 12, "summaries_beside_trial_files": 0}
    on_disk = [json.loads((tmp_path / r / "report.json").read_text()) for r in ("r_trials", "r_sums")]
    figure_keys = ("figures", "figures_not_redrawn", "notes")
    assert {k: v for k, v in _without_inputs(on_disk[0]).items() if k not in figure_keys} == \
        {k: v for k, v in _without_inputs(on_disk[1]).items() if k not in figure_keys}
    assert on_disk[0]["notes"] == on_disk[1]["notes"] + ["Figures not drawn (--no-figures); any figure files in "
                                                         "this folder are an earlier report's."]
    # the mixed folder's report, without drawing its figures again
    from hacob_mj.analysis.report import build_report
    mixed_report = build_report(load_summaries(find_inputs(mixed))[0], mixed)
    assert mixed_report["inputs"] == {"trial_files": 6, "summaries": 6, "summaries_beside_trial_files": 0}
    assert json.loads(json.dumps(_without_inputs(mixed_report))) == \
        {k: v for k, v in _without_inputs(on_disk[1]).items() if k not in ("figures", "notes", "skipped")}
    assert on_disk[0]["conditions"]["H-P-AMB"]["waves_valid"] == 3          # not an empty report
    assert on_disk[0]["timing"] == {"trials_timed": 12, "wall_time_s": 12 * 11.0, "cpu_time_s": 12 * 10.0}
    made = sorted(p.name for p in (tmp_path / "r_sums").glob("*.png"))
    assert made == ["exploration_curves.png", "fig3_interests.png", "fig4_behaviours.png",
                    "fig5_exploration.png", "fig6_tool_choice.png", "fig_headline.png"]
    md = [(tmp_path / r / "report.md").read_text().split("\n", 4)[4] for r in ("r_trials", "r_sums")]
    assert md[0].split("## The paper")[1].split("## Figures")[0].split("## Notes")[0] == \
        md[1].split("## The paper")[1].split("## Figures")[0]


def test_summarize_is_idempotent_copies_and_refuses_other_trials(tmp_path, capsys):
    trials = write_trials(tmp_path / "trials", conditions=("H-RMB",), seeds=(0, 1), n=N)
    first = summarize(trials, progress=False)                          # beside the trial files
    assert len(first.written) == 2 and not first.copied
    before = {p: p.read_bytes() for p in trials.rglob("*.summary.npz")}
    again = summarize(trials, progress=False)
    assert len(again.kept) == 2 and not again.written and not again.copied
    assert {p: p.read_bytes() for p in trials.rglob("*.summary.npz")} == before
    out = tmp_path / "results"
    copied = summarize(trials, out, progress=False)                    # the summaries beside are copied
    assert len(copied.copied) == 2 and (out / "H-RMB" / "trial-0.summary.npz").read_bytes() == \
        before[trials / "H-RMB" / "trial-0.summary.npz"]
    # a summary of another trial at the same place in --out: refused, nothing written
    other = write_trials(tmp_path / "other", conditions=("H-RMB",), seeds=(0, 1, 2), n=N)
    (other / "H-RMB" / "trial-0.npz").write_bytes(
        synthetic_log(np.zeros(N + 100, int), condition="H-RMB").save(tmp_path / "x.npz").read_bytes())
    assert cli.main(["summarize", str(other), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "1 summary file(s)" in err and "H-RMB/trial-0.summary.npz summarises another trial" in err
    assert "--overwrite" in err and not (out / "H-RMB" / "trial-2.summary.npz").exists()
    assert cli.main(["summarize", str(other), "--out", str(out), "--overwrite", "--no-progress"]) == 0
    assert "2 summaries written from trial files, 0 copied, 1 already up to date" in capsys.readouterr().out
    # a file at a summary's place that is not a summary is someone's: refused too
    (out / "H-RMB" / "trial-2.summary.npz").write_bytes(b"my own file")
    assert cli.main(["summarize", str(other), "--out", str(out), "--no-progress"]) == 2
    assert "H-RMB/trial-2.summary.npz is not a trial summary" in capsys.readouterr().err
    assert (out / "H-RMB" / "trial-2.summary.npz").read_bytes() == b"my own file"
    # a broken trial file is named, the others are summarised, the exit code says so
    (other / "H-RMB" / "trial-1.npz").write_bytes(b"not a zip")
    assert cli.main(["summarize", str(other), "--no-progress"]) == 1
    assert "skipped: " in capsys.readouterr().out and (other / "H-RMB" / "trial-2.summary.npz").exists()
    assert cli.main(["summarize", str(tmp_path / "missing")]) == 2


def test_slices_in_two_folders_make_one_study_of_whole_seeds(tmp_path, capsys):
    """Two cores, two run folders: their summaries go into one study folder, only seeds
    that every condition has finished; the others wait in --pending and move in, bytes
    unchanged, once the missing trial is there."""
    conds = ("H-RMB", "H-P-AMB")
    a = write_trials(tmp_path / "a", conditions=conds, seeds=(0, 1))
    b = write_trials(tmp_path / "b", conditions=("H-RMB",), seeds=(5,))
    study, pending = tmp_path / "study", tmp_path / "pending"
    pending.mkdir()
    (pending / "README.md").write_text("what waits here")    # a study's, which keeps pending/ in git
    args = ["summarize", str(a), str(b), "--out", str(study), "--whole-seeds", "--pending", str(pending),
            "--no-progress"]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert "4 summaries written from trial files, 0 copied, 0 already up to date" in out
    assert "seeds not yet whole, their summaries in " in out and "(1 new): 5 (finished: H-RMB)" in out
    assert sorted(p.relative_to(study).as_posix() for p in study.rglob("*.npz")) == [
        f"{c}/trial-{s}.summary.npz" for c in sorted(conds) for s in (0, 1)]
    assert [p.relative_to(pending).as_posix() for p in pending.rglob("*.npz")] == ["H-RMB/trial-5.summary.npz"]
    waiting = (pending / "H-RMB" / "trial-5.summary.npz").read_bytes()
    # the seed's other condition finishes in the first folder: seed 5 is whole and moves in
    write_trials(tmp_path / "late", conditions=("H-P-AMB",), seeds=(5,))
    (a / "H-P-AMB" / "trial-5.npz").write_bytes((tmp_path / "late" / "H-P-AMB" / "trial-5.npz").read_bytes())
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert "2 summaries written from trial files, 0 copied, 4 already up to date" in out
    assert "1 of them moved from" in out and "not yet whole" not in out
    assert (study / "H-RMB" / "trial-5.summary.npz").read_bytes() == waiting
    assert not list(pending.rglob("*.npz")) and not (pending / "H-RMB").exists()
    assert [p.name for p in pending.iterdir()] == ["README.md"]
    # without --pending the unfinished seeds are only named
    c = write_trials(tmp_path / "c", conditions=("H-RMB",), seeds=(7,))
    assert cli.main(["summarize", str(a), str(c), "--out", str(study), "--whole-seeds", "--no-progress"]) == 0
    assert "seeds not yet whole, not written (no --pending): 7 (finished: H-RMB)" in capsys.readouterr().out
    assert not (study / "H-RMB" / "trial-7.summary.npz").exists()
    # a slice's folder with nothing finished yet (its trials all skipped for their committed
    # summaries, or none ended) is named and passed over; with nothing anywhere, refused
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["summarize", str(a), str(empty), "--out", str(study), "--whole-seeds", "--pending",
                     str(pending), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert f"no trial files or summaries under {empty}: nothing from it" in out and "5 already up to date" in out
    assert cli.main(["summarize", str(empty), str(empty), "--out", str(study), "--no-progress"]) == 2
    assert f"no trial files (trial-*.npz) or summaries under {empty}, {empty}" in capsys.readouterr().err


def test_the_same_trial_in_two_folders_is_taken_once_two_different_ones_are_refused(tmp_path, capsys):
    a = write_trials(tmp_path / "a", conditions=("H-RMB",), seeds=(0,))
    b = tmp_path / "b"
    shutil.copytree(a, b)
    result = summarize([a, b], tmp_path / "s", progress=False)
    assert [p.name for p in result.written] == ["trial-0.summary.npz"] and not result.copied
    other = write_trials(tmp_path / "other", conditions=("H-RMB",), seeds=(1,))
    (b / "H-RMB" / "trial-0.npz").write_bytes((other / "H-RMB" / "trial-1.npz").read_bytes())
    assert cli.main(["summarize", str(a), str(b), "--out", str(tmp_path / "t"), "--no-progress"]) == 2
    assert "would summarise two different trials" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()


@pytest.mark.parametrize("extra,match", [
    ([], "--out is needed with several run folders"),
    (["--out", "S", "--pending", "P"], "--pending goes with --whole-seeds"),
])
def test_summarize_refuses_what_it_cannot_do_before_writing(tmp_path, capsys, extra, match):
    a = write_trials(tmp_path / "a", conditions=("H-RMB",), seeds=(0,))
    extra = [str(tmp_path / e) if e in ("S", "P") else e for e in extra]
    assert cli.main(["summarize", str(a), str(a), *extra, "--no-progress"]) == 2
    assert match in capsys.readouterr().err and not list(tmp_path.glob("[SP]"))


def test_whole_seeds_need_a_suites_layout(tmp_path):
    root = tmp_path / "deep"
    write_trials(root / "x", conditions=("H-RMB",), seeds=(0,))
    with pytest.raises(ValueError, match=r"whole seeds need a suite.s layout: x/H-RMB/trial-0.npz: not a suite.s layout"):
        summarize(root, tmp_path / "s", whole_seeds=True, progress=False)


def test_an_unreadable_trial_finishes_no_seed(tmp_path, capsys):
    a = write_trials(tmp_path / "a", conditions=("H-RMB", "H-P-AMB"), seeds=(0, 1))
    (a / "H-P-AMB" / "trial-1.npz").write_bytes(b"cut short")
    study, pending = tmp_path / "study", tmp_path / "pending"
    assert cli.main(["summarize", str(a), "--out", str(study), "--whole-seeds", "--pending", str(pending),
                     "--no-progress"]) == 1
    out = capsys.readouterr().out
    assert "seeds not yet whole, their summaries in" in out and ": 1 (finished: H-RMB)" in out and "skipped: " in out
    assert sorted(p.relative_to(study).as_posix() for p in study.rglob("*.npz")) == [
        "H-P-AMB/trial-0.summary.npz", "H-RMB/trial-0.summary.npz"]
    assert (pending / "H-RMB" / "trial-1.summary.npz").exists()


def test_label_seed_is_the_layouts_inverse():
    from hacob_mj.run_folder import label_seed, trial_relpath
    assert label_seed(trial_relpath("H-P-AMB-eps", 17)) == ("H-P-AMB-eps", 17)
    assert label_seed("F-RGB/trial-3.summary.npz") == ("F-RGB", 3)
    for bad in ("trial-3.npz", "a/b/trial-3.npz", "F-RGB/trial-x.npz", "F-RGB/run-3.npz"):
        with pytest.raises(ValueError, match="not a suite's layout"):
            label_seed(bad)


def test_a_trial_identity_includes_its_world_revision():
    # absent (every trial made before revisions were recorded, and revision 1 since): 1
    meta = {"version": "0.1.0", "env": "planar_tools", "condition": "F-RGB", "seed": 0, "iterations": 10,
            "bootstrap": 100, "config": {}}
    assert sfile.identity(meta) == sfile.identity({**meta, "world_revision": 1})
    assert sfile.identity(meta) != sfile.identity({**meta, "world_revision": 2})


def test_summarize_refuses_to_take_an_old_revisions_summary_for_the_new_trial(tmp_path, capsys):
    # the same trial on revision 2 of its world: not "already up to date", and not put in
    # place of the old one without --overwrite
    trials = write_trials(tmp_path / "trials", conditions=("H-RMB",), seeds=(0,), n=N)
    out = tmp_path / "results"
    summarize(trials, out, progress=False)
    path = trials / "H-RMB" / "trial-0.npz"
    log = trial_log.load(path)
    log.meta["world_revision"] = 2
    log.save(path)
    assert cli.main(["summarize", str(trials), "--out", str(out), "--no-progress"]) == 2
    assert "H-RMB/trial-0.summary.npz summarises another trial" in capsys.readouterr().err
