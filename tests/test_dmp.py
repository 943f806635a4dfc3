import numpy as np
import pytest

from hacob_mj import dmp


def reference_rollout(m):
    """DESIGN.md section 3, step by step, one DMP at a time (no vectorisation)."""
    c = -np.log(np.linspace(np.exp(-1), 1.05 - np.exp(-1), 2))
    h = 2**1.5 / c
    out = np.zeros((50, 4))
    for d in range(4):
        w = 500 * np.array([m[2 * d], m[2 * d + 1]])
        goal = m[8 + d]
        x, y, dy = 1.0, 0.0, 0.0
        for t in range(50):
            x += -x * 0.04
            psi = np.exp(-h * (x - c) ** 2)
            f = x * (goal - 0.0) * psi.dot(w) / psi.sum()
            ddy = 25 * (25 / 4 * (goal - y) - dy) + f
            dy += ddy * 0.04
            y += dy * 0.04
            out[t, d] = y
    return out


def test_rollout_matches_step_by_step_reference():
    rng = np.random.default_rng(1)
    for _ in range(5):
        m = rng.uniform(-1, 1, 12)
        np.testing.assert_allclose(dmp.rollout(m), reference_rollout(m), rtol=0, atol=1e-9)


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
