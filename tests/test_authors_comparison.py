"""``hacob-mj fidelity``: our curves and interests beside the authors' packaged data."""
import json
from pathlib import Path

import numpy as np
import pytest

import hacob_mj
from hacob_mj.analysis import fidelity as F
from hacob_mj.cli import main as cli
from hacob_mj import trial_log

SHARED = Path(__file__).resolve().parents[2] / "shared" / "reference"


def test_packaged_reference_is_the_authors_data():
    ref = F.load_reference()
    assert F.reference_conditions(ref, "curves") == {"F-RmB", "F-RGB", "H-P-AMB"}
    assert F.reference_conditions(ref, "interests") == {"H-P-AMB", "H-RMB"}
    assert ref["interests/H-RMB/mean"].shape == (6, 1000)
    if not SHARED.is_dir():
        pytest.skip("shared/reference not beside the checkout")
    with np.load(SHARED / "authors_mean_curves.npz") as d:
        for key in d.files:
            assert np.array_equal(ref[key], d[key])
    with np.load(SHARED / "authors_interests.npz") as d:
        x = d["H-P-AMB"].astype(float)
        with np.errstate(all="ignore"), pytest.warns(RuntimeWarning, match="empty"):
            mean = np.nanmean(x, axis=0)          # a few points no trial drew
        assert np.allclose(ref["interests/H-P-AMB/mean"], mean, rtol=1e-6, equal_nan=True)


def synthetic(condition, pct, interests=None, n=10100):
    g = F.LabelTrials(condition, condition, "planar_tools_kinematic", n, modules=[1, 2, 3, 4, 5, 6])
    for p in pct:
        g.pct.append(np.broadcast_to(np.asarray(p, float)[:, None], (3, n // 100)).copy())
        g.seeds.append(len(g.seeds))
    for x in interests or ():
        g.interests.append(np.broadcast_to(np.asarray(x, float)[:, None], (6, n // 100)).copy())
    return g


def test_windowed_means_and_targets():
    ref = F.load_reference()
    it = ref["iterations"]
    w = (it >= 1000) & (it < 3000)
    theirs = {k: float(ref[f"H-P-AMB/{k}"][w].mean()) for k in ("hand", "stick", "object")}
    near = [100 - theirs["stick"] - 2.5 - theirs["object"] - 1.0, theirs["stick"] + 2.5, theirs["object"] + 1.0]
    far = [100 - theirs["stick"] - 3.5 - theirs["object"] * 1.6, theirs["stick"] + 3.5, theirs["object"] * 1.6]
    for pct, met in ((near, {"stick": True, "object": True}), (far, {"stick": False, "object": False})):
        rows = F.behaviour_rows(synthetic("H-P-AMB", [pct, pct]), ref)
        first = rows[0]
        assert first["window"] == [1000, 3000]
        assert first["ours"]["stick"] == pytest.approx(pct[1]) and first["sem"]["stick"] == 0
        assert first["authors"] == pytest.approx(theirs)
        assert first["target_met"] == met
    # windows the trials do not cover are left out
    assert [r["window"] for r in rows] == [[1000, 3000], [3000, 5000], [5000, 10000]]


def test_object_factor_applies_above_four_percent():
    ref = F.load_reference()
    it = ref["iterations"]
    w = (it >= 5000) & (it < 10000)
    theirs = float(ref["H-P-AMB/object"][w].mean())
    assert theirs > 4
    ours = theirs * 1.45                      # 6 points off, within a factor 1.5
    stick = float(ref["H-P-AMB/stick"][w].mean())
    rows = F.behaviour_rows(synthetic("H-P-AMB", [[100 - stick - ours, stick, ours]] * 2), ref)
    assert rows[2]["target_met"] == {"stick": True, "object": True}


def test_interest_ratio_and_target():
    ref = F.load_reference()
    it = ref["interests/iterations"]
    w = (it >= 5000) & (it < 10000)
    theirs = np.nanmean(ref["interests/H-RMB/mean"][:, w], axis=1)
    ours = theirs * np.array([1.0, 1.2, 1.3, 0.8, 0.7, 1.0])
    rows = F.interest_rows(synthetic("H-RMB", [[90, 9, 1]], [ours, ours]), ref)
    row = rows[0]
    assert row["window"] == [5000, 10000]
    assert row["ratio"] == pytest.approx([1.0, 1.2, 1.3, 0.8, 0.7, 1.0])
    assert row["target_met"] == [True, True, False, True, False, True]


def test_end_to_end_and_interest_alignment(tmp_path):
    run = tmp_path / "run"
    for seed in (0, 1):
        hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 1300, seed).save(run / "H-P-AMB" / f"trial-{seed}.npz")
    groups = F.collect(run)
    g = groups["H-P-AMB"]
    log = trial_log.load(run / "H-P-AMB" / "trial-0.npz")
    # the authors' point 100 k is our interest after learning iteration 100 (k + 1)
    assert np.array_equal(g.interests[0][:, 0], log.interests[199])
    assert np.array_equal(g.interests[0][:, 3], log.interests[499])
    assert cli(["fidelity", str(run), "--out", str(tmp_path / "out")]) == 0
    result = json.loads((tmp_path / "out" / "fidelity.json").read_text())
    assert result["labels"]["H-P-AMB"]["trials"] == 2
    assert result["labels"]["H-P-AMB"]["behaviour"][0]["window"] == [1000, 3000]
    assert set(result["figures"]) == {"fidelity_curves.png", "fidelity_interests.png"}
    assert "| H-P-AMB | 2 | 1k-3k |" in (tmp_path / "out" / "fidelity.md").read_text()


def test_mixed_lengths_of_one_label_are_refused(tmp_path):
    hacob_mj.run_trial("planar_tools_kinematic", "F-RmB", 200, 0).save(tmp_path / "a" / "trial-0.npz")
    hacob_mj.run_trial("planar_tools_kinematic", "F-RmB", 300, 1).save(tmp_path / "a" / "trial-1.npz")
    with pytest.raises(ValueError, match="trial-1.npz.*400 episodes"):
        F.collect(tmp_path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="no trial"):
        F.collect(tmp_path / "empty")


def test_trials_too_short_for_every_window_are_refused_with_the_reason(tmp_path, capsys):
    run = tmp_path / "run"
    hacob_mj.run_trial("planar_tools_kinematic", "F-RmB", 200, 0).save(run / "F-RmB" / "trial-0.npz")
    assert cli(["fidelity", str(run)]) == 2
    err = capsys.readouterr().err
    assert ("nothing to compare with the authors' trials:\n  F-RmB: 300 episodes, shorter than the first window "
            "(1k-3k for behaviour)\n(their mean curves: F-RGB, F-RmB, H-P-AMB; their module interests: H-P-AMB, "
            "H-RMB; a window counts once the trials cover all of it)") in err
    assert not list(run.glob("fidelity*"))


def test_rows_are_configurations_and_only_their_own_files_are_replaced(tmp_path, capsys):
    from hacob_mj.analysis.synthetic import synthetic_log
    run = tmp_path / "run"
    for seed, ties in ((0, "buffered"), (1, "random")):      # one label, two configurations
        log = synthetic_log(np.zeros(3100, int), condition="H-P-AMB", seed=seed)
        log.meta["config"]["nn_tie_rule"] = ties
        log.save(run / "H-P-AMB" / f"trial-{seed}.npz")
    assert sorted(F.collect(run)) == ["H-P-AMB", "H-P-AMB+nn_tie_rule=random"]
    out = tmp_path / "out"
    out.mkdir()
    (out / "fidelity.md").write_text("my notes")
    assert cli(["fidelity", str(run), "--out", str(out)]) == 2
    assert "fidelity.md already exists and hacob-mj did not write it there" in capsys.readouterr().err
    assert (out / "fidelity.md").read_text() == "my notes"
    assert cli(["fidelity", str(run), "--out", str(out), "--overwrite"]) == 0
    assert cli(["fidelity", str(run), "--out", str(out)]) == 0              # its own files now
    assert set(json.loads((out / "fidelity.json").read_text())["labels"]) == {"H-P-AMB", "H-P-AMB+nn_tie_rule=random"}
