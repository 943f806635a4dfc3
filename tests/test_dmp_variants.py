"""scripts/dmp_variants.py: its 'design' variant is the world's own DMP, and the other
variants really differ from it (the comparison in docs/authors-data.md rests on both)."""
import numpy as np
import pytest

from hacob_mj import dmp
from scripts_path import load_script

dv = load_script("dmp_variants")


def test_the_design_variant_is_the_worlds_dmp():
    m = np.random.default_rng(3).uniform(-1, 1, (500, dmp.N_PARAMS))
    np.testing.assert_allclose(dv.commands(m, dv.VARIANTS["design"]), dmp.commands(m), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["vendored-75b80b7", "vendored-2d2ec8a", "2d2ec8a-scaled"])
def test_every_other_variant_moves_the_arm_differently(name):
    m = np.random.default_rng(4).uniform(-1, 1, (500, dmp.N_PARAMS))
    diff = np.abs(dv.commands(m, dv.VARIANTS[name]) - dmp.commands(m))
    assert np.median(diff.max(axis=(1, 2))) > 0.05


def test_the_unscaled_forcing_ignores_the_goal_in_the_forcing_term():
    """With zero weights every variant is the same spring to the goal; with zero goals only
    the unscaled forcing moves the arm."""
    m = np.zeros((1, dmp.N_PARAMS))
    m[0, 8:] = 0.5
    for v in dv.VARIANTS.values():
        np.testing.assert_allclose(dv.commands(m, v), dmp.commands(m), atol=1e-12)
    m = np.zeros((1, dmp.N_PARAMS))
    m[0, :8] = 0.3
    assert np.all(dv.commands(m, dv.VARIANTS["design"]) == 0)
    assert np.abs(dv.commands(m, dv.VARIANTS["vendored-2d2ec8a"])).max() > 0.1


def test_bad_arguments_are_refused_before_any_work(capsys):
    with pytest.raises(SystemExit):
        dv.main(["--variants", "nope"])
    assert "unknown variant" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        dv.main(["--episodes", "150000"])
    assert "multiple of 100000" in capsys.readouterr().err


def test_the_variant_world_is_the_kinematic_world_under_the_design_dmp():
    from hacob_mj import envs
    m = np.random.default_rng(5).uniform(-1.2, 1.2, (300, dmp.N_PARAMS))
    ours = envs.load("planar_tools_kinematic").execute_batch(m)
    np.testing.assert_allclose(dv.VariantWorld(dv.VARIANTS["design"]).execute_batch(m), ours, rtol=0, atol=1e-9)
    other = dv.VariantWorld(dv.VARIANTS["vendored-2d2ec8a"])
    batch = other.execute_batch(m)
    assert not np.allclose(batch, ours)
    # one episode at a time (the learner's call: the world's own one-episode path) too
    assert np.array([other.execute(x) for x in m[:40]]).tobytes() == batch[:40].tobytes()


def test_early_windows_of_a_short_run(monkeypatch, tmp_path):
    monkeypatch.setattr(dv, "EARLY_ITERATIONS", 3000)
    monkeypatch.setattr(dv, "WINDOWS", ((1000, 3000),))
    text, results = dv.early(["design"], ["F-RmB", "H-RMB"], 2, tmp_path)
    row = {tuple(r["window"]): r for r in results["design"]["F-RmB"]["behaviour"]}[(1000, 3000)]
    assert results["design"]["F-RmB"]["trials"] == 2 and row["sem"]["stick"] >= 0
    assert 0 <= row["ours"]["stick"] < 5           # random babbling: about 1 % 'stick'
    assert row["authors"]["stick"] == pytest.approx(0.86, abs=0.05)
    assert "| F-RmB | authors (exact curves) | 0.9 /" in text
    assert "H-RMB | authors" not in text            # no exact curves of H-RMB in the package
    assert (tmp_path / "design" / "fidelity.md").exists()
    with pytest.raises(SystemExit):
        dv.main(["--early", "nope"])
