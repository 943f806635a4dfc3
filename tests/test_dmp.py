import math

import numpy as np
import pytest

from hacob_mj import dmp

# each set's formulas written out again, with their own literals (docs/model.md)
SETS = {
    "forestier2017": dict(phases=(0.5, 0.8), widths=lambda c: 8 * 2**2 / c**1.5, scaled=False),
    "pydmps2014": dict(phases=(math.exp(-1), 1.05 - math.exp(-1)), widths=lambda c: 2**1.5 / c, scaled=True),
    "explauto2016": dict(phases=(0.4, 0.8), widths=lambda c: 2**1.5 / c, scaled=False),
}


def reference_rollout(m, name):
    """One DMP at a time, step by step, in plain floats (no vectorisation)."""
    phases, widths, scaled = SETS[name]["phases"], SETS[name]["widths"], SETS[name]["scaled"]
    c = [-math.log(p) for p in phases]
    h = [widths(ci) for ci in c]
    out = np.zeros((50, 4))
    for d in range(4):
        w = (500 * m[2 * d], 500 * m[2 * d + 1])
        goal = m[8 + d]
        x, y, dy = 1.0, 0.0, 0.0
        for t in range(50):
            x += -x * 0.04
            psi = [math.exp(-h[b] * (x - c[b]) ** 2) for b in range(2)]
            f = x * (psi[0] * w[0] + psi[1] * w[1]) / (psi[0] + psi[1])
            if scaled:
                f *= goal - 0.0
            ddy = 25 * (25 / 4 * (goal - y) - dy) + f
            dy += ddy * 0.04
            y += dy * 0.04
            out[t, d] = y
    return out


FIXED = np.array([[0.3, -0.7, 0.0, 0.0, 1.0, 1.0, -0.2, 0.9, 0.5, 0.0, -0.4, 1.0],
                  [-1.0, 1.0, 0.5, 0.5, 0.0, -0.3, 0.8, -0.8, 0.1, -1.0, 0.7, -0.6]])


@pytest.mark.parametrize("name", sorted(SETS))
def test_each_set_rolls_out_its_formulas(name):
    for m in list(FIXED) + list(np.random.default_rng(1).uniform(-1, 1, (3, 12))):
        np.testing.assert_allclose(dmp.rollout(m, dmp=name), reference_rollout(m, name), rtol=0, atol=1e-9)


def test_compiled_rollout_is_the_einsum_bit_for_bit():
    # the rollout (compiled) must give the bytes of the matrix product it replaces, signed
    # zeros included, for every set, 4 and 5 DMPs, parameters at -1, 0, -0.0, 1 and between
    rng = np.random.default_rng(2)
    for name in SETS:
        s = dmp.dmp_set(name)
        for n_dmps in (4, 5):
            P = rng.uniform(-1, 1, (4000, 3 * n_dmps))
            P[:300] = np.round(P[:300])
            P[300:400] = -0.0
            n = len(P)
            w = 500.0 * P[:, : 2 * n_dmps].reshape(n, n_dmps, 2)
            goal = P[:, 2 * n_dmps:]
            u = goal[:, :, None] * w if s.scaled else w
            inputs = np.concatenate([goal[:, :, None], u], axis=2)
            expected = np.einsum("tk,ndk->ntd", s.response, inputs)
            assert dmp.rollout(P, n_dmps, dmp=name).tobytes() == expected.tobytes()
            assert dmp.commands(P, n_dmps, dmp=name).tobytes() == np.clip(expected, -1.0, 1.0).tobytes()


def test_first_step_by_hand():
    """y_1 = dt^2 (alpha_y beta_y goal + f_1) from rest, with x_1 = 0.96: here for weights
    (500, 0) and goal 0.5 on the first DMP, where f_1 = 0.96 * 500 psi_0 / (psi_0 + psi_1)."""
    m = np.zeros(12)
    m[0], m[8] = 1.0, 0.5
    for name, (c0, c1, h0, h1, scale) in {
        "forestier2017": (math.log(2), math.log(1.25), 32 / math.log(2) ** 1.5, 32 / math.log(1.25) ** 1.5, 1.0),
        "explauto2016": (math.log(2.5), math.log(1.25), 2**1.5 / math.log(2.5), 2**1.5 / math.log(1.25), 1.0),
    }.items():
        p0, p1 = math.exp(-h0 * (0.96 - c0) ** 2), math.exp(-h1 * (0.96 - c1) ** 2)
        f1 = 0.96 * 500 * p0 / (p0 + p1) * scale
        assert dmp.rollout(m, dmp=name)[0, 0] == pytest.approx(0.04**2 * (25 * 6.25 * 0.5 + f1), rel=1e-12)


def test_the_default_set_is_forestier2017_for_every_world():
    from hacob_mj import envs
    assert dmp.DEFAULT_DMP == "forestier2017"
    m = FIXED[0]
    np.testing.assert_array_equal(dmp.rollout(m), dmp.rollout(m, dmp="forestier2017"))
    for name in ("planar_tools", "planar_tools_kinematic", "planar_tools_kinematic_unclipped", "arm3d_tools"):
        assert envs.spec(name).dmp == "forestier2017"
        assert envs.spec(f"{name}_pydmps2014").dmp == "pydmps2014"
        assert envs.spec(f"{name}_explauto2016").dmp == "explauto2016"
    # the sets really move the arm differently
    traj = {name: dmp.rollout(FIXED, dmp=name) for name in SETS}
    assert np.abs(traj["forestier2017"] - traj["pydmps2014"]).max() > 0.1
    assert np.abs(traj["forestier2017"] - traj["explauto2016"]).max() > 0.1


def test_worlds_execute_their_set():
    from hacob_mj import envs
    M = np.random.default_rng(9).uniform(-1, 1, (200, 12))
    for name in SETS:
        world = envs.load(envs.dmp_world_name("planar_tools_kinematic", name))
        direct = world.simulate_trajectory(dmp.commands(M, dmp=name))
        assert world.execute_batch(M)[:, 0].tobytes() == direct["hand"][:, 15, 0].tobytes()


def test_unknown_sets_and_bad_sets_are_refused():
    with pytest.raises(KeyError, match="unknown DMP set 'nope'; known: forestier2017, pydmps2014, explauto2016"):
        dmp.rollout(np.zeros(12), dmp="nope")
    with pytest.raises(ValueError, match="phase values"):
        dmp.DmpSet("bad", (0.5, 1.5), "B^1.5/c", False, "")
    with pytest.raises(ValueError, match="width rule"):
        dmp.DmpSet("bad", (0.5, 0.8), "2/c", False, "")


def test_rollout_batch_equals_single():
    rng = np.random.default_rng(2)
    M = rng.uniform(-1, 1, (7, 12))
    batch = dmp.rollout(M)
    assert batch.shape == (7, 50, 4)
    for i in range(7):
        np.testing.assert_allclose(batch[i], dmp.rollout(M[i]))


def test_zero_parameters_stay_at_rest_and_goal_is_approached():
    np.testing.assert_array_equal(dmp.rollout(np.zeros(12)), np.zeros((50, 4)))
    m = np.zeros(12)
    m[8:] = [0.5, -0.5, 0.2, -1.0]
    traj = dmp.rollout(m)
    np.testing.assert_allclose(traj[-1], m[8:], atol=1e-2)


def test_parameters_are_clipped_and_trajectory_is_not():
    m = np.full(12, 3.0)
    np.testing.assert_array_equal(dmp.rollout(m), dmp.rollout(np.ones(12)))
    assert np.abs(dmp.rollout(np.ones(12))).max() > 1.0  # weights 500 overshoot: no clipping here


@pytest.mark.parametrize("bad", [np.zeros(11), np.zeros((2, 13)), np.zeros((2, 2, 12))])
def test_bad_shapes_raise(bad):
    with pytest.raises(ValueError, match="shape"):
        dmp.rollout(bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_raise(value):
    m = np.zeros(12)
    m[3] = value
    with pytest.raises(ValueError, match="finite"):
        dmp.rollout(m)


def test_checked_commands_are_the_commands_of_parameters_within_bounds():
    rng = np.random.default_rng(12)
    M = rng.uniform(-1.5, 1.5, (500, dmp.N_PARAMS))
    inside = np.clip(M, -1.0, 1.0)
    assert dmp.checked_commands(inside).tobytes() == dmp.commands(M).tobytes()
    # out of range they are not clipped again: the world's bounds must be within [-1, 1]
    assert dmp.checked_commands(M).tobytes() != dmp.commands(M).tobytes()
    dmp.check_bounds(-np.ones(3), np.ones(3), "w")
    with pytest.raises(ValueError, match=r"'wide'.*within \[-1, 1\]"):
        dmp.check_bounds(-np.ones(3), np.full(3, 1.5), "wide")


def test_the_set_travels_with_a_trial_into_its_summary(tmp_path):
    from hacob_mj import envs
    from hacob_mj import summary_file as sfile
    from hacob_mj import trial_log
    from hacob_mj.trial_summary import summary_of
    from hacob_mj.experiment.trial import run_trial
    metas = {}
    for world in ("planar_tools_kinematic", "planar_tools_kinematic_pydmps2014"):
        path = run_trial(world, "H-P-AMB", 150, 0).save(tmp_path / world / "trial-0.npz")
        log = trial_log.load(path)
        summary = summary_of(log, path)
        metas[world] = summary.meta["trial"]
        assert log.meta["dmp"] == summary.meta["trial"]["dmp"] == envs.spec(world).dmp
    assert metas["planar_tools_kinematic"]["dmp"] == "forestier2017"
    assert metas["planar_tools_kinematic_pydmps2014"]["dmp"] == "pydmps2014"
    # two trials that differ only in their DMP set are never taken for one another
    same_name = dict(metas["planar_tools_kinematic_pydmps2014"], env="planar_tools_kinematic")
    assert sfile.identity(same_name) != sfile.identity(metas["planar_tools_kinematic"])
