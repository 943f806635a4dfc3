"""scripts/dmp_variants.py: its variants are the library's DMP sets (their registered
worlds), plus one diagnostic built from forestier2017 (the comparison in
docs/authors-data.md rests on both)."""
import numpy as np
import pytest

from hacob_mj import dmp, envs
from scripts_path import load_script

dv = load_script("dmp_variants")


def test_the_variants_are_the_librarys_sets():
    for name, s in dmp.DMP_SETS.items():
        assert dv.VARIANTS[name] is s
        world = dv.variant_world(name)
        assert world.spec.name == envs.dmp_world_name("planar_tools_kinematic", name)
        assert world.spec.dmp == name
    scaled = dv.VARIANTS["forestier2017-scaled"]
    base = dmp.DMP_SETS["forestier2017"]
    assert scaled.scaled and not base.scaled and scaled.phases == base.phases and scaled.width_rule == base.width_rule


def test_the_scaled_diagnostic_scales_the_forcing_by_the_goal():
    """With zero goals only the unscaled forcing moves the arm; with goal 1 the two agree."""
    m = np.zeros((1, dmp.N_PARAMS))
    m[0, :8] = 0.3
    assert np.all(dmp.commands(m, dmp=dv.VARIANTS["forestier2017-scaled"]) == 0)
    assert np.abs(dmp.commands(m, dmp="forestier2017")).max() > 0.1
    m[0, 8:] = 1.0
    np.testing.assert_allclose(dmp.commands(m, dmp=dv.VARIANTS["forestier2017-scaled"]),
                               dmp.commands(m, dmp="forestier2017"), rtol=0, atol=1e-12)


def test_bad_arguments_are_refused_before_any_work(capsys):
    with pytest.raises(SystemExit):
        dv.main(["--variants", "nope"])
    assert "unknown variant" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        dv.main(["--episodes", "150000"])
    assert "multiple of 100000" in capsys.readouterr().err


def test_the_diagnostic_world_runs_its_own_dmp_one_episode_at_a_time():
    m = np.random.default_rng(5).uniform(-1.2, 1.2, (300, dmp.N_PARAMS))
    ours = envs.load("planar_tools_kinematic").execute_batch(m)
    other = dv.variant_world("forestier2017-scaled")
    batch = other.execute_batch(m)
    assert not np.allclose(batch, ours)
    # one episode at a time (the learner's call: the world's own one-episode path) too
    assert np.array([other.execute(x) for x in m[:40]]).tobytes() == batch[:40].tobytes()


def test_early_windows_of_a_short_run(monkeypatch, tmp_path):
    monkeypatch.setattr(dv, "EARLY_ITERATIONS", 3000)
    monkeypatch.setattr(dv, "WINDOWS", ((1000, 3000),))
    text, results = dv.early(["forestier2017"], ["F-RmB", "H-RMB"], 2, tmp_path)
    row = {tuple(r["window"]): r for r in results["forestier2017"]["F-RmB"]["behaviour"]}[(1000, 3000)]
    assert results["forestier2017"]["F-RmB"]["trials"] == 2 and row["sem"]["stick"] >= 0
    assert 0 <= row["ours"]["stick"] < 5           # random babbling: about 1 % 'stick'
    assert row["authors"]["stick"] == pytest.approx(0.86, abs=0.05)
    assert "| F-RmB | authors (exact curves) | 0.9 /" in text
    assert "H-RMB | authors" not in text            # no exact curves of H-RMB in the package
    assert (tmp_path / "forestier2017" / "fidelity.md").exists()
    with pytest.raises(SystemExit):
        dv.main(["--early", "nope"])
