"""``analyze`` and ``hacob-mj analyze`` end to end on hand-built trial files."""
import json
import shutil

import numpy as np
import pytest

from hacob_mj import cli, trial_log
from hacob_mj.analysis.report import analyze
from hacob_mj.analysis.synthetic import synthetic_log, waves_codes

CONDITIONS = ("F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC")
FIGURES = ("fig3_interests", "fig4_behaviours", "fig5_exploration", "fig6_tool_choice", "exploration_curves")
N = 12_100


def write_suite(root, conditions=CONDITIONS, seeds=(0, 1, 2), n=N):
    rng = np.random.default_rng(7)
    for ci, cond in enumerate(conditions):
        for seed in seeds:
            hier = cond.startswith("H-")
            codes = waves_codes(n, 1500, 5000 + 100 * seed, seed=seed) if hier else np.zeros(n, int)
            scale = 0.1 * (ci + 1)      # wider spread of hand positions in later conditions
            pos = {"hand": rng.uniform(-2, 2, (n, 2)) * scale}
            k = 200 if hier else 0
            tools = (np.sort(rng.integers(100, n, k)), rng.uniform(-2, 2, (k, 2)), rng.choice([3, 6], k))
            synthetic_log(codes, condition=cond, seed=seed, positions=pos, tool_choices=tools,
                          boxes=np.where(rng.uniform(size=n) < 0.002, rng.integers(1, 11, n), 0)
                          ).save(root / cond / f"trial-{seed:04d}.npz")
    return root


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    root = write_suite(tmp_path_factory.mktemp("suite"))
    (root / "manifest.json").write_text("{}")
    (root / "H-RMB" / "trial-0000.timing.json").write_text('{"wall_time_s": 1}')
    return root


@pytest.fixture(scope="module")
def full(suite, tmp_path_factory):
    """The suite's report with its figures, drawn once for the tests that read it (a report's
    figures are most of its cost): (folder, the report analyze returned)."""
    out = tmp_path_factory.mktemp("full") / "out"
    return out, analyze(suite, out)


def test_analyze_writes_every_file_with_the_documented_shape(suite, full):
    out, report = full
    for name in FIGURES:
        assert (out / f"{name}.png").stat().st_size > 10_000 and (out / f"{name}.pdf").exists()
    on_disk = json.loads((out / "report.json").read_text())
    assert set(on_disk["conditions"]) == set(CONDITIONS)
    assert list(report["conditions"]) == list(CONDITIONS)        # the paper's order
    for cond, c in on_disk["conditions"].items():
        assert c["trials"] == 3 and c["iterations"] == N - 100
        assert set(c["exploration"]) == {"hand", "stick_1", "stick_2", "object", "box", "box_authors"}
        for t in c["per_trial"]:     # the authors' count: "no box" is one of the boxes reached
            assert t["exploration"]["box_authors"] == t["exploration"]["box"] + 1
        for q in c["exploration"].values():
            assert set(q) >= {"median", "q1", "q3"} and q["q1"] <= q["median"] <= q["q3"]
        assert isinstance(c["waves_valid"], int) and isinstance(c["abrupt_changes_median"], float)
        assert set(c["behaviour_late_pct"]) == {"hand", "stick", "object"}
        assert abs(sum(c["behaviour_late_pct"].values()) - 100) < 1e-6
    # known answers of the hand-built trials
    assert on_disk["conditions"]["F-RmB"]["waves_valid"] == 0
    assert on_disk["conditions"]["H-P-AMB"]["waves_valid"] == 3
    assert on_disk["conditions"]["F-RGB"]["behaviour_late_pct"]["hand"] == 100.0
    hand = [on_disk["conditions"][c]["exploration"]["hand"]["median"] for c in CONDITIONS]
    assert hand == sorted(hand)
    tests = on_disk["tests"]
    assert len(tests) == 15 * 7 and set(tests[0]) >= {"measure", "a", "b", "u", "p", "stars"}
    t = next(t for t in tests if t["measure"] == "hand" and {t["a"], t["b"]} == {"F-RmB", "H-P-AMB-CTC"})
    assert t["u"] in (0.0, 9.0) and t["stars"] == ("*" if t["p"] < 0.05 else "")
    md = (out / "report.md").read_text()
    # 3 of 3: Wilson's 95 % interval is [43.9, 100]
    assert "| H-P-AMB-CTC | 3 | 3 | 100 [44, 100] | +0.0 ± 0.4 | 79 |" in md and "Fig. 5" in md
    # the rule's measured bias (waves_bias.json) for 3 trials: per 100 x 3 / 100
    bias = on_disk["conditions"]["H-GR-AMB"]["waves_rule_bias"]
    assert bias["bias"] == pytest.approx(0.12) and bias["sd"] == pytest.approx(3.3 * 0.03 ** 0.5, abs=0.01)
    assert not (suite / "report.json").exists()        # --out respected


def test_cli_writes_into_the_run_directory(suite, capsys):
    """Without --out the report goes into the run folder (its figures with it: the same
    folder; test_analyze_writes_every_file draws them)."""
    assert cli.main(["analyze", str(suite), "--no-figures"]) == 0
    assert (suite / "report.md").exists() and (suite / "report.json").exists()
    assert "H-GR-AMB" in capsys.readouterr().out
    for name in ("report.md", "report.json"):
        (suite / name).unlink()          # the module's suite stays a folder of trials only


def test_different_lengths_are_refused_naming_the_files(tmp_path):
    write_suite(tmp_path, ("H-RMB",), seeds=(0,), n=3100)
    write_suite(tmp_path, ("F-RGB",), seeds=(0,), n=4100)
    with pytest.raises(ValueError, match=r"different lengths.*\n.*H-RMB/trial-0000.npz"):
        analyze(tmp_path)
    assert cli.main(["analyze", str(tmp_path)]) == 2


def test_trials_of_two_revisions_of_their_world_are_refused_naming_the_files(tmp_path):
    # one world whose bytes changed on purpose (a raised revision): its old trials and its
    # new ones are not one study
    write_suite(tmp_path, ("H-RMB", "F-RGB"), seeds=(0,), n=2100)
    path = tmp_path / "F-RGB" / "trial-0000.npz"
    log = trial_log.load(path)
    log.meta["world_revision"] = 2
    log.save(path)
    with pytest.raises(ValueError, match=r"different revisions of their world.*\n  1: .*H-RMB/trial-0000.npz\n  2: .*F-RGB"):
        analyze(tmp_path)


def test_bad_files_are_reported_by_name(tmp_path, capsys):
    write_suite(tmp_path, ("H-RMB", "F-RGB"), seeds=(0, 1), n=2100)
    data = (tmp_path / "H-RMB" / "trial-0001.npz").read_bytes()
    (tmp_path / "H-RMB" / "trial-0001.npz").write_bytes(data[:200])
    log = synthetic_log(np.zeros(2100, int), condition="F-RGB", seed=5)
    log.meta["complete"] = False
    log.save(tmp_path / "F-RGB" / "trial-0005.npz")
    with pytest.raises(ValueError, match=r"2 trial file\(s\).*\n.*trial-0005.npz.*incomplete\n.*trial-0001.npz.*unreadable"):
        analyze(tmp_path)
    report = analyze(tmp_path, skip_bad=True, figures=False)
    assert report["conditions"]["H-RMB"]["trials"] == 1 and len(report["skipped"]) == 2
    assert "trial-0005.npz" in (tmp_path / "report.md").read_text()
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="no trial files"):
        analyze(tmp_path / "empty")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        analyze(tmp_path / "missing")


def test_analyze_real_trials_of_all_six_conditions(tmp_path):
    """Short real trials from the learner (kinematic world): every file, sane values."""
    import hacob_mj

    for cond in CONDITIONS:
        for seed in (0, 1):
            hacob_mj.run_trial("planar_tools_kinematic", cond, 400, seed).save(tmp_path / cond / f"trial-{seed}.npz")
    report = analyze(tmp_path)
    for name in FIGURES:
        assert (tmp_path / f"{name}.png").exists() and (tmp_path / f"{name}.pdf").exists()
    assert (tmp_path / "report.md").exists() and report["world"] == "planar_tools_kinematic"
    for cond, c in report["conditions"].items():
        assert c["trials"] == 2 and c["iterations"] == 400 and c["condition"] == cond
        assert c["waves_valid"] == 0               # 500 episodes: too short to judge, rejected
        assert 1 <= c["exploration"]["hand"]["median"] <= 500
        late = c["behaviour_late_pct"]
        assert late["hand"] > 50                    # random-ish movements rarely grasp a stick
    flat = report["conditions"]["F-RmB"]["exploration"]
    # random motor babbling: many hand cells, few stick cells (~1 % of episodes), the rest
    # cell of each stick and of the ball always counts
    assert flat["hand"]["median"] > 10 * flat["stick_1"]["median"] >= 10
    assert flat["object"]["median"] >= 1
    assert len(report["notes"]) == 1 and "not comparable" in report["notes"][0]   # only: short trials
    assert "not comparable" in (tmp_path / "report.md").read_text()


def test_a_valid_short_trial_is_called_too_short(tmp_path, capsys):
    """Not 'unreadable or incomplete': the file is fine, the measures need 200 episodes."""
    import hacob_mj

    hacob_mj.run_trial("planar_tools_kinematic", "H-RMB", 30, 0).save(tmp_path / "short" / "trial-0.npz")
    assert cli.main(["analyze", str(tmp_path / "short")]) == 2
    err = capsys.readouterr().err
    assert "trial-0.npz: too short to analyse: 130 episodes, the measures need at least 200" in err
    # the shortest trial the measures take
    hacob_mj.run_trial("planar_tools_kinematic", "H-RMB", 100, 0).save(tmp_path / "ok" / "trial-0.npz")
    assert analyze(tmp_path / "ok", figures=False)["conditions"]["H-RMB"]["trials"] == 1


def test_a_measure_that_breaks_on_a_good_trial_is_not_reported_as_a_bad_file(tmp_path, monkeypatch):
    from hacob_mj.analysis import trial_measures

    write_suite(tmp_path, ("H-RMB",), seeds=(0,), n=2100)

    def broken(*args):
        raise ValueError("a bug in a measure")

    monkeypatch.setattr(trial_measures, "criteria", broken)
    with pytest.raises(ValueError, match="^a bug in a measure$"):
        analyze(tmp_path, skip_bad=True)


def _report(conds, tests=(), iterations=100_000):
    """A report with only what the findings read."""
    return {"iterations": iterations, "tests": list(tests), "conditions": conds}


def _cond(trials=50, valid=0, object_median=0.0, abrupt=0.0):
    from hacob_mj.analysis.stats import binomial_ci
    return {"trials": trials, "waves_valid": valid, "waves_valid_pct": 100.0 * valid / trials,
            "waves_valid_ci": list(binomial_ci(valid, trials)), "waves_rule_bias": None,
            "exploration": {"object": {"median": object_median}}, "abrupt_changes_median": abrupt}


def test_findings_say_which_hold_and_by_how_much():
    from hacob_mj.analysis.findings import findings
    conds = {"H-RMB": _cond(valid=30, object_median=1000, abrupt=2),      # paper 60 of 100: 60 % = 60 %
             "H-P-AMB": _cond(valid=20, object_median=1200, abrupt=2),    # paper 70 %: 40 % is far off
             "H-GR-AMB": _cond(valid=3, object_median=300, abrupt=5),
             "H-P-AMB-CTC": _cond(valid=40, object_median=1100, abrupt=1)}
    tests = [{"measure": "abrupt_changes", "a": "H-GR-AMB", "b": c, "p": 1e-5} for c in ("H-RMB", "H-P-AMB")]
    tests += [{"measure": "abrupt_changes", "a": "H-P-AMB-CTC", "b": "H-GR-AMB", "p": 0.01}]
    order, waves, gr = findings(_report(conds, tests))
    assert order["verdict"] == "holds"          # 1200 > 1100 > 1000 > 300, as 2440 > 2340 > 2235 > 1238
    assert "Ours / paper: H-P-AMB 1200 / 2440 = 0.49" in order["text"]
    rows = {r["condition"]: r for r in waves["rows"]}
    assert rows["H-RMB"]["fisher_p"] == 1.0 and rows["H-P-AMB"]["fisher_p"] < 0.001
    assert waves["verdict"] == "partly" and "H-P-AMB 40 % [28, 54] against 70 % (-30 points" in waves["text"]
    assert "beyond what the trial counts explain" in waves["text"]
    assert gr["verdict"] == "partly"            # the largest median, but p = 0.01 against CTC, not < 1e-4
    conds["H-RMB"]["exploration"]["object"]["median"] = 1150    # above H-P-AMB-CTC's 1100: out of order
    order, _, gr = findings(_report(conds, tests + [{"measure": "object", "a": "H-P-AMB-CTC", "b": "H-RMB",
                                                     "p": 0.3}]))
    assert order["verdict"] == "does not hold" and "H-RMB above H-P-AMB-CTC (p = 0.3)" in order["text"]
    conds["H-GR-AMB"]["abrupt_changes_median"] = 2
    assert findings(_report(conds, tests))[2]["verdict"] == "does not hold"
    short = findings(_report(conds, tests, iterations=30_000))
    assert [f["verdict"] for f in short] == ["not comparable"] * 3
    assert findings(_report({"F-RmB": _cond()}))[0]["verdict"] == "no data"


def test_the_median_interval_is_the_order_statistics_one():
    from hacob_mj.analysis.stats import median_ci
    lo, hi, cover = median_ci(np.arange(1, 51))         # n = 50: the 18th and 33rd values
    assert (lo, hi) == (18.0, 33.0) and 0.95 <= cover < 0.97
    assert median_ci([3, 1, 2])[:2] == (1.0, 3.0) and median_ci([3, 1, 2])[2] == pytest.approx(0.75)
    lo, hi, cover = median_ci(np.arange(1, 7))          # n = 6: min and max, 31/32
    assert (lo, hi, cover) == (1.0, 6.0, pytest.approx(31 / 32))
    with pytest.raises(ValueError, match="must be finite, got nan among 2"):
        median_ci([1.0, float("nan")])
    with pytest.raises(ValueError, match="at least one value"):
        median_ci([])


def test_the_object_finding_says_when_the_paper_is_beyond_our_trial_count():
    from hacob_mj.analysis.findings import findings
    conds = {c: _cond(object_median=m) for c, m in
             (("H-RMB", 2200), ("H-P-AMB", 1500), ("H-GR-AMB", 1200), ("H-P-AMB-CTC", 2300))}
    for c, centre in (("H-RMB", 2200), ("H-P-AMB", 1500), ("H-GR-AMB", 1200), ("H-P-AMB-CTC", 2300)):
        conds[c]["per_trial"] = [{"exploration": {"object": centre + d}} for d in range(-100, 101, 10)]
    order, _, gr = findings(_report(conds))
    assert "H-RMB 0 (not tested)" in gr["text"]                 # no test in this report: said, not a crash
    # 21 trials spread +-100 around each median: only H-P-AMB (1500 against 2440) is out
    assert order["outside_ci"] == ["H-P-AMB"]
    assert "outside the 95 % interval of our median (order statistics) for H-P-AMB (2440 against [1450, 1550])" \
        in order["text"]
    for c in conds:
        conds[c]["per_trial"] = conds[c]["per_trial"][:5]       # too few for a 95 % interval
    assert findings(_report(conds))[0]["outside_ci"] == []


def test_a_figure_saved_twice_has_the_same_bytes(tmp_path, monkeypatch):
    """Regenerating a committed report from the same trials, on another day, must not
    churn its PDFs (matplotlib dates a PDF by SOURCE_DATE_EPOCH, else by the clock)."""
    import matplotlib.pyplot as plt
    from hacob_mj.analysis.figures import save_figure
    out = []
    for k in range(2):
        monkeypatch.setenv("SOURCE_DATE_EPOCH", str(86_400 * (1 + k)))
        fig, ax = plt.subplots()
        ax.plot([0, 1], [1, 0])
        (tmp_path / str(k)).mkdir()
        save_figure(fig, tmp_path / str(k), "f")
        out.append({ext: (tmp_path / str(k) / f"f.{ext}").read_bytes() for ext in ("png", "pdf")})
    assert out[0] == out[1]


# --- one row per configuration; what a report holds and lacks, said at its top ---------

SMALL = 2_100


def small_trial(root, seed, label="H-P-AMB", condition="H-P-AMB", **config):
    """A synthetic trial of ``condition`` (2 000 iterations) whose recorded configuration
    has ``config`` changed, filed under ``label`` as a suite would file it."""
    log = synthetic_log(waves_codes(SMALL, 500, 1000 + 100 * seed, seed=seed), condition=condition, seed=seed)
    log.meta["config"].update(config)
    if label != condition:
        log.meta["label"] = label
    return log.save(root / label / f"trial-{seed}.npz")


def test_a_row_is_one_configuration_named_after_what_it_changes(tmp_path):
    from hacob_mj.analysis.report import build_report
    from hacob_mj.analysis.report_md import render_markdown
    from hacob_mj.analysis.trial_measures import load_summaries
    from hacob_mj.run_folder import find_inputs
    small_trial(tmp_path, 0)
    small_trial(tmp_path, 1, k=5)                        # hacob-mj trial --set k=5: the same label
    small_trial(tmp_path, 2, architecture="flat")
    small_trial(tmp_path, 3, label="H-P-AMB-again")     # the defaults under another label: pooled
    report = build_report(load_summaries(find_inputs(tmp_path))[0], tmp_path)
    rows = report["conditions"]
    assert list(rows) == ["H-P-AMB", "H-P-AMB+architecture=flat", "H-P-AMB+k=5"]
    assert [(r["trials"], r["seeds"], r["labels"], r["changes"]) for r in rows.values()] == [
        (2, [0, 3], ["H-P-AMB", "H-P-AMB-again"], {}),
        (1, [2], ["H-P-AMB"], {"architecture": "flat"}),
        (1, [1], ["H-P-AMB"], {"k": 5})]
    assert all(r["condition"] == "H-P-AMB" for r in rows.values())
    md = render_markdown({**report, "skipped": []})
    assert "| H-P-AMB | H-P-AMB | none | H-P-AMB, H-P-AMB-again | 2 | 0, 3 |" in md
    assert "| H-P-AMB+k=5 | H-P-AMB | k=5 | H-P-AMB | 1 | 1 |" in md
    assert "trials of different configurations are never pooled, whatever their labels" in md
    # one trial under two labels is one trial, not two of the same row
    small_trial(tmp_path, 0, label="H-P-AMB-copy")
    with pytest.raises(ValueError, match=r"H-P-AMB-copy/trial-0.npz: the same trial as .*/H-P-AMB/trial-0.npz "
                                         r"\(world, seed, iterations, configuration; a label does not make another"):
        load_summaries(find_inputs(tmp_path))


def test_the_report_says_which_inputs_it_read_and_why(tmp_path):
    from hacob_mj.trial_summary import write_summary
    from hacob_mj.analysis.report import build_report
    from hacob_mj.analysis.report_md import render_markdown
    from hacob_mj.analysis.trial_measures import load_summaries
    from hacob_mj.run_folder import find_inputs
    for seed in (0, 1):
        write_summary(small_trial(tmp_path, seed))     # trial files, their summaries beside them
    report = build_report(load_summaries(find_inputs(tmp_path))[0], tmp_path)
    assert report["inputs"] == {"trial_files": 0, "summaries": 2, "summaries_beside_trial_files": 2}
    assert ("Read 2 trial(s): 0 from their trial files, 2 from the summaries beside their trial files (a summary "
            "of the same trial stands for its file: the same numbers, without reading the file's arrays), 0 from "
            "summaries alone (no trial file).") in render_markdown({**report, "skipped": []})


def _manifest(run, done, pending, finished):
    entries = [{"file": f"H-P-AMB/trial-{s}.npz", "label": "H-P-AMB", "condition": "H-P-AMB", "seed": s,
                "status": "done"} for s in done]
    entries += [{"file": f"H-P-AMB/trial-{s}.npz", "label": "H-P-AMB", "condition": "H-P-AMB", "seed": s,
                 "status": "pending"} for s in pending]
    (run / "manifest.json").write_text(json.dumps({"suite": "t", "finished": finished, "trials": entries}))


def test_an_interrupted_run_is_reported_as_incomplete_at_the_top(tmp_path, capsys):
    run = tmp_path / "run"
    for seed in (0, 1):
        small_trial(run, seed)
    _manifest(run, done=(0, 1), pending=(2, 3), finished=False)     # as a run killed half way leaves it
    assert cli.main(["analyze", str(run), "--no-figures"]) == 1
    captured = capsys.readouterr()
    assert "incomplete: 2 planned trial(s) are not in the report" in captured.err
    assert "missing: H-P-AMB/trial-3.npz (not run)" in captured.err
    md = (run / "report.md").read_text()
    top = md.split("## ")[0]
    assert ("**Incomplete: 2 trial(s) that the run planned (manifest.json) are not in this report** (the run did "
            "not finish: rerun it to resume):") in top
    assert "- `H-P-AMB/trial-2.npz` (H-P-AMB, seed 2): not run" in top
    assert [m["file"] for m in json.loads((run / "report.json").read_text())["missing"]] == \
        ["H-P-AMB/trial-2.npz", "H-P-AMB/trial-3.npz"]
    # resumed to the end: the same command regenerates its own report, complete now
    for seed in (2, 3):
        small_trial(run, seed)
    _manifest(run, done=(0, 1, 2, 3), pending=(), finished=True)
    assert cli.main(["analyze", str(run), "--no-figures"]) == 0
    assert "Incomplete" not in (run / "report.md").read_text()


def test_a_report_replaces_only_its_own_files(tmp_path, capsys):
    from hacob_mj.analysis.report import REPORT_FILES, owned
    run, out = tmp_path / "run", tmp_path / "out"
    small_trial(run, 0)
    out.mkdir()
    (out / "report.md").write_text("my notes")
    assert cli.main(["analyze", str(run), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"the report's folder {out}: report.md already exists and hacob-mj did not write it there" in err
    assert "--overwrite" in err and (out / "report.md").read_text() == "my notes"
    assert sorted(p.name for p in out.iterdir()) == ["report.md"]        # refused before any work
    assert cli.main(["analyze", str(run), "--out", str(out), "--overwrite"]) == 0
    written = {p.name for p in out.iterdir()}
    assert written == owned(out) and written <= set(REPORT_FILES)
    # a file the report did not write, under a name a report may write: refused
    (out / "sensitivity.png").write_bytes(b"someone's picture")
    assert cli.main(["analyze", str(run), "--out", str(out)]) == 2
    assert "sensitivity.png already exists" in capsys.readouterr().err


def test_fig5_beside_the_authors_exact_quartiles_says_where_ours_differ():
    from hacob_mj.analysis import published
    from hacob_mj.analysis.report import against_paper
    paper = published.FIG5["object"]["H-P-AMB"]
    assert paper == {"median": 2440.0, "q1": 1995.8, "q3": 2949.3}        # the packaged exact values
    inside = against_paper(list(range(2300, 2600, 10)), paper)              # 30 trials around 2445
    assert not inside["median_outside_paper_quartiles"] and not inside["paper_median_outside_ci"]
    low = against_paper(list(range(1500, 1800, 10)), paper)                 # median 1645
    assert low["median_outside_paper_quartiles"] and low["paper_median_outside_ci"]
    # inside the authors' quartiles, yet their median is not in our median's interval
    tight = against_paper([2100 + i for i in range(30)], paper)
    assert not tight["median_outside_paper_quartiles"] and tight["paper_median_outside_ci"]
    few = against_paper([1500, 1510, 1520], paper)                           # no 95 % interval from 3
    assert few["median_outside_paper_quartiles"] and not few["paper_median_outside_ci"]
    assert against_paper([1, 2, 3], None) is None


def test_the_report_puts_fig5_and_the_dmp_set_beside_the_authors(suite, tmp_path):
    report = analyze(suite, out=tmp_path, figures=False)
    text = (tmp_path / "report.md").read_text()
    assert "TODO" not in text
    assert "(DMP set `forestier2017`)" in text and report["dmp"] == "forestier2017"
    assert "Where our distribution differs from the authors':" in text
    fig5 = report["published"]["fig5"]
    for name, c in report["conditions"].items():
        for m, vs in c["exploration_vs_paper"].items():
            assert vs["paper"] == fig5[m][c["condition"]]
    # the comparisons table says, per pair, whether our medians are in the authors' order
    section = text.split("## Fig. 5's comparisons")[1].split("\n## ")[0]
    rows = [line for line in section.splitlines() if line.startswith("| object |")]
    assert rows and all(line.rstrip(" |").endswith(("yes", "**no**", "-")) for line in rows)


def test_no_figures_writes_the_tables_and_keeps_the_earlier_figures_its_own(suite, full, tmp_path, capsys):
    """--no-figures: report.md and report.json as with figures, but for the figures'
    section and a note; the figure files an earlier report drew stay untouched and still
    its own, so the next report with figures replaces them without --overwrite."""
    from hacob_mj.analysis.report import REPORT_FILES, owned
    from hacob_mj.fileio import check_replaceable
    out = tmp_path / "out"
    shutil.copytree(full[0], out)
    full = full[1]
    pngs = {p.name: p.stat().st_mtime_ns for p in out.glob("*.png")}
    assert len(pngs) >= 6
    assert cli.main(["analyze", str(suite), "--out", str(out), "--no-figures"]) == 0
    bare = json.loads((out / "report.json").read_text())
    assert bare["figures"] == {} and set(bare["figures_not_redrawn"]) >= set(pngs)
    assert {k: v for k, v in bare.items() if k not in ("figures", "figures_not_redrawn", "notes")} == \
        {k: v for k, v in json.loads(json.dumps(full)).items() if k not in ("figures", "notes")}
    md = (out / "report.md").read_text()
    assert "## Figures" not in md and "Figures not drawn (--no-figures)" in md
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("*.png")} == pngs
    # every file there is the report's own: the next report with figures needs no --overwrite
    assert {p.name for p in out.iterdir()} <= owned(out)
    check_replaceable(out, REPORT_FILES, owned(out), "--out", False)
