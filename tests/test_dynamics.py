"""Sanity of the learning dynamics on the kinematic world (docs/model.md#measures behaviours).

Random motor babbling grasps a stick in about 1 % of episodes; the hierarchical learner,
which can aim at stick positions, must do so far more often after a few thousand
iterations. A failure here means a semantic difference with docs/model.md#the-learner, not a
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


@pytest.mark.parametrize("rule", ["buffered", "random"])
def test_h_p_amb_reaches_stick_behaviour(rule):
    # measured, seeds 0-3, iterations 3000-4000: buffered 13.1, 18.3, 28.0, 33.1 %; random
    # 16.3, 31.1, 26.5, 36.7 % (random motor babbling: 0.9 %). A trial may stay with the
    # hand for thousands of iterations (the authors' did too), so the test is on 4 seeds.
    fractions = [stick_fraction(hacob_mj.run_trial(KIN, "H-P-AMB", 4000, seed,
                                                   overrides={"nn_tie_rule": rule}).log.s[100 + 3000:])
                 for seed in range(4)]
    assert np.mean(fractions) > 0.10 and sum(f > 0.05 for f in fractions) >= 3


def ball_fraction(s, world):
    return float(np.mean(behaviour(s, envs.spec(world).behaviour) == OBJECT))


@pytest.mark.slow
def test_tie_rule_decides_whether_the_ball_is_ever_moved():
    """docs/model.md#nearest-neighbour-ties: ties broken uniformly at random instead of
    to the first stored point change the dynamics. Measured on the default kinematic world,
    H-P-AMB, 4000 iterations, seeds 0-7: random ties moved the ball in 6 seeds of 8 (2.2-21.4 %
    of the last 1000 iterations), first ties in 4 of 8 (14-540 episodes of 4100). Here:
    seeds 2 and 5 (random: 7.4 and 16.9 %; first: never)."""
    world = KIN
    for seed in (2, 5):
        random_ties = hacob_mj.run_trial(world, "H-P-AMB", 4000, seed, overrides={"nn_tie_rule": "random"}).log.s
        first_ties = hacob_mj.run_trial(world, "H-P-AMB", 4000, seed, overrides={"nn_tie_rule": "first"}).log.s
        assert ball_fraction(random_ties[-1000:], world) > 0.05, seed
        assert ball_fraction(first_ties, world) == 0.0, seed


def test_random_motor_babbling_rarely_grasps():
    log = hacob_mj.run_trial(KIN, "F-RmB", 4000, 0).log
    assert stick_fraction(log.s[100 + 3000:]) < 0.03
