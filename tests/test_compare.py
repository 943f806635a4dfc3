"""`hacob-mj compare`: two studies' reports side by side, tested against each other."""
import json

import numpy as np
import pytest

from hacob_mj import cli
from hacob_mj.analysis import compare
from hacob_mj.analysis.report import build_report
from hacob_mj.analysis.synthetic import synthetic_log, waves_codes
from hacob_mj.analysis.trial_measures import load_summaries
from hacob_mj.run_folder import find_inputs

N = 12_100


def study(root, env, waves, seeds=(0, 1, 2), conditions=("H-RMB", "H-P-AMB")):
    """report.json of synthetic trials in ``env`` (as `hacob-mj analyze` writes it)."""
    for cond in conditions:
        for seed in seeds:
            codes = waves_codes(N, 1500, 5000, seed=seed) if waves else np.zeros(N, int)
            synthetic_log(codes, env=env, condition=cond, seed=seed).save(root / "trials" / cond / f"trial-{seed}.npz")
    report = build_report(load_summaries(find_inputs(root / "trials"))[0], root / "trials")
    (root / "report.json").write_text(json.dumps(report))
    return root


def test_compare_two_worlds(tmp_path, capsys):
    a = study(tmp_path / "kin", "planar_tools_kinematic", waves=True)
    b = study(tmp_path / "mj", "planar_tools", waves=False, conditions=("H-P-AMB", "H-GR-AMB"))
    assert cli.main(["compare", str(a), str(b / "report.json"), "--out", str(tmp_path / "cmp")]) == 0
    result = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert (result["a"]["world"], result["b"]["world"]) == ("planar_tools_kinematic", "planar_tools")
    assert list(result["conditions"]) == ["H-P-AMB"]                 # the conditions of both
    r = result["conditions"]["H-P-AMB"]
    assert r["waves_valid"] == [3, 0] and r["waves"]["p"] == pytest.approx(0.1)
    assert r["late_pct"]["object"]["a_median"] > 10 and r["late_pct"]["object"]["b_median"] == 0
    assert r["late_pct"]["object"]["u"] == 9.0                       # 3 against 3, fully separated
    md = (tmp_path / "cmp" / "compare.md").read_text()
    assert "| H-P-AMB | 3 / 3 | 100 [44, 100] | 0 [0, 56] | 0.1 | 70 |" in md
    assert "# `planar_tools_kinematic` against `planar_tools`" in capsys.readouterr().out
    # 3 against 3 trials: no Mann-Whitney p goes below 0.1, so nothing survives the correction
    assert result["significant_after_holm"] == [] and "the differences with p < 0.05 once Holm's" in md
    assert all(t["p_holm"] >= t["p"] for t in r["exploration"].values())


def test_differences_are_listed_only_when_they_survive_holms_correction(tmp_path):
    """Eight trials a side, waves in one study and none in the other: the measures the waves
    change (waves, abrupt changes, sticks, object, late shares) survive the correction over
    the comparison's 11 tests; hand and boxes, drawn alike, do not; the same raw p in a
    family of 200 tests would not either."""
    from hacob_mj.analysis.stats import holm
    seeds = tuple(range(8))
    a = study(tmp_path / "a", "planar_tools_kinematic", waves=True, seeds=seeds, conditions=("H-P-AMB",))
    b = study(tmp_path / "b", "planar_tools", waves=False, seeds=seeds, conditions=("H-P-AMB",))
    result = json.loads(json.dumps(compare.compare(compare.read_report(a), compare.read_report(b))))
    assert result["tests"] == 11                 # waves, abrupt, 6 exploration measures, 3 late shares
    found = {f["measure"]: f for f in result["significant_after_holm"]}
    assert set(found) == {"waves criteria met", "abrupt changes", "exploration stick_1", "exploration stick_2",
                          "exploration object", "late hand %", "late stick %", "late object %"}
    r = result["conditions"]["H-P-AMB"]
    family = [r["waves"], r["abrupt_changes"], *r["exploration"].values(), *r["late_pct"].values()]
    assert [t["p_holm"] for t in family] == holm([t["p"] for t in family])
    assert found["late object %"]["b_median"] == 0 and found["waves criteria met"]["a_pct"] == 100
    assert r["exploration"]["hand"]["p_holm"] >= 0.05
    assert holm([found["late object %"]["p"]] + [1.0] * 199)[0] > 0.05
    md = compare.markdown(result)
    assert "the differences with p < 0.05 once Holm's correction is applied: 8." in md
    assert "| H-P-AMB | waves criteria met | 100 % / 0 % |" in md


def test_compare_names_bad_input(tmp_path, capsys):
    a = study(tmp_path / "a", "planar_tools_kinematic", waves=True, seeds=(0,), conditions=("H-RMB",))
    b = study(tmp_path / "b", "planar_tools", waves=True, seeds=(0,), conditions=("F-RGB",))
    assert cli.main(["compare", str(a), str(tmp_path / "none"), "--out", str(tmp_path / "c")]) == 2
    assert f"no report at {tmp_path / 'none'} (hacob-mj analyze writes report.json)" in capsys.readouterr().err
    assert cli.main(["compare", str(a), str(b), "--out", str(tmp_path / "c")]) == 2
    assert "no condition in common (H-RMB against F-RGB)" in capsys.readouterr().err
    (tmp_path / "bad.json").write_text("{")
    assert cli.main(["compare", str(a), str(tmp_path / "bad.json"), "--out", str(tmp_path / "c")]) == 2
    assert "not a JSON report" in capsys.readouterr().err
    assert not (tmp_path / "c").exists()


def test_compare_replaces_its_own_files_only(tmp_path, capsys):
    a = study(tmp_path / "a", "planar_tools_kinematic", waves=True, seeds=(0,), conditions=("H-RMB",))
    out = tmp_path / "c"
    out.mkdir()
    (out / "compare.md").write_text("my notes")
    assert cli.main(["compare", str(a), str(a), "--out", str(out)]) == 2
    assert f"--out {out}: compare.md already exists and hacob-mj did not write it there" in capsys.readouterr().err
    assert (out / "compare.md").read_text() == "my notes" and not (out / "compare.json").exists()
    assert cli.main(["compare", str(a), str(a), "--out", str(out), "--overwrite"]) == 0
    assert cli.main(["compare", str(a), str(a), "--out", str(out)]) == 0     # an earlier comparison's
