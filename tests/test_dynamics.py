"""Sanity of the learning dynamics on the kinematic world (DESIGN.md section 6 behaviours).

Random motor babbling grasps a stick in about 1 % of episodes; the hierarchical learner,
which can aim at stick positions, must do so far more often after a few thousand
iterations. A failure here means a semantic difference with DESIGN.md section 5, not a
constant to tune.
"""
import numpy as np
import pytest

import hacob_mj
from hacob_mj import envs
from hacob_mj.analysis.behaviour import OBJECT, behaviour

KIN = "planar_tools_kinematic"


def stick_fraction(s):
    s = s.astype(float)
    moved_ball = np.abs(s[:, 21]) > 0.01
    moved_stick = (np.abs(s[:, 11] + 1.17) > 0.01) | (np.abs(s[:, 17] - 0.96) > 0.01)
    return float(np.mean(~moved_ball & moved_stick))


@pytest.mark.parametrize("seed", [0, 1])
def test_h_p_amb_reaches_stick_behaviour(seed):
    log = hacob_mj.run_trial(KIN, "H-P-AMB", 4000, seed).log
    assert stick_fraction(log.s[100 + 3000:]) > 0.05


def ball_fraction(s, world):
    return float(np.mean(behaviour(s, envs.spec(world).behaviour) == OBJECT))


@pytest.mark.slow
def test_tie_rule_decides_whether_the_ball_is_ever_moved():
    """DESIGN.md section 5: exact ties broken uniformly at random, not to the first stored
    point. Measured on the unclipped kinematic world (the one that matches the authors'
    trials), H-P-AMB, 4000 iterations, seeds 0-7: random ties moved the ball in 4-30 % of
    iterations 2000-4000 in 8 seeds of 8, first ties in 1 seed of 8 (seeds 0-2 never).
    Here: 3000 iterations, seeds 0-2 (random: 6-20 % of the last 1000)."""
    world = "planar_tools_kinematic_unclipped"
    for seed in (0, 1, 2):
        random_ties = hacob_mj.run_trial(world, "H-P-AMB", 3000, seed).log.s
        first_ties = hacob_mj.run_trial(world, "H-P-AMB", 3000, seed, overrides={"tie_rule": "first"}).log.s
        assert ball_fraction(random_ties[-1000:], world) > 0.03, seed
        assert ball_fraction(first_ties, world) == 0.0, seed


def test_random_motor_babbling_rarely_grasps():
    log = hacob_mj.run_trial(KIN, "F-RmB", 4000, 0).log
    assert stick_fraction(log.s[100 + 3000:]) < 0.03
