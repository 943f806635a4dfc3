"""Fidelity of the MuJoCo world to the exact kinematic model (issue 2, DESIGN.md section 4).

Random motor parameters almost never grasp a stick (0.9 %) or move the ball (0.03 %), so
the episodes that exercise the welds are found by searching with the kinematic model:
random scanning for stick episodes, then Gaussian perturbations of those (and of the
ball-moving ones found) until there are enough that move the ball. On each set, the MuJoCo
world must give the same behaviour category on >= 98 % of episodes and hand samples within
0.01 (median) of the kinematic ones.
"""
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.analysis.behaviour import HAND, OBJECT, STICK, behaviour
from hacob_mj.bench.world import search_episodes

HAND_XY = slice(0, 6)          # hx(3), hy(3)
GRIPPER = slice(6, 9)
MIN_AGREEMENT = 0.98
MAX_MEDIAN_HAND_ERROR = 0.01
N_RANDOM, N_STICK, N_OBJECT = 300, 120, 120


@pytest.fixture(scope="module")
def worlds():
    return envs.load("planar_tools"), envs.load("planar_tools_kinematic")


@pytest.fixture(scope="module")
def searched(worlds):
    """Motor parameters whose kinematic episode grasps a stick / moves the ball."""
    return search_episodes(worlds[1], N_STICK, N_OBJECT, seed=2016)


def compare(worlds, M):
    mj, kin = worlds
    S, R = mj.execute_batch(M), kin.execute_batch(M)
    rule = kin.spec.behaviour
    agreement = float(np.mean(behaviour(S, rule) == behaviour(R, rule)))
    hand_error = float(np.median(np.abs(S[:, HAND_XY] - R[:, HAND_XY])))
    return S, R, agreement, hand_error


def test_random_motor_parameters(worlds):
    M = np.random.default_rng(1).uniform(-1, 1, (N_RANDOM, 12))
    S, R, agreement, hand_error = compare(worlds, M)
    assert agreement >= MIN_AGREEMENT
    assert hand_error <= MAX_MEDIAN_HAND_ERROR
    np.testing.assert_array_equal(S[:, GRIPPER], R[:, GRIPPER])


def test_episodes_that_grasp_sticks(worlds, searched):
    stick, _ = searched
    assert len(stick) >= 100
    S, R, agreement, hand_error = compare(worlds, stick)
    rule = worlds[1].spec.behaviour
    assert (behaviour(R, rule) == STICK).all()
    # both tools are exercised
    assert (np.abs(R[:, 11] + 1.17) > 0.01).sum() >= 20 and (np.abs(R[:, 17] - 0.96) > 0.01).sum() >= 20
    assert agreement >= MIN_AGREEMENT
    assert hand_error <= MAX_MEDIAN_HAND_ERROR
    # the held sticks' magnets follow too
    assert np.median(np.abs(S[:, 9:21] - R[:, 9:21])) <= MAX_MEDIAN_HAND_ERROR


def test_episodes_that_move_the_ball(worlds, searched):
    _, obj = searched
    assert len(obj) >= 100
    S, R, agreement, hand_error = compare(worlds, obj)
    rule = worlds[1].spec.behaviour
    assert (behaviour(R, rule) == OBJECT).all()
    # the ball is moved with each of the two sticks
    assert (np.abs(R[:, 11] + 1.17) > 0.01).sum() >= 10 and (np.abs(R[:, 17] - 0.96) > 0.01).sum() >= 10
    assert agreement >= MIN_AGREEMENT
    assert hand_error <= MAX_MEDIAN_HAND_ERROR
    # the ball ends where the kinematic model puts it, and in the same box
    assert np.median(np.linalg.norm(S[:, 21:23] - R[:, 21:23], axis=1)) <= MAX_MEDIAN_HAND_ERROR
    assert np.mean(S[:, 23] == R[:, 23]) >= MIN_AGREEMENT
    assert (behaviour(S, rule) != HAND).all()
