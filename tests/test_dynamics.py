"""Sanity of the learning dynamics on the kinematic world (DESIGN.md section 6 behaviours).

Random motor babbling grasps a stick in about 1 % of episodes; the hierarchical learner,
which can aim at stick positions, must do so far more often after a few thousand
iterations. A failure here means a semantic difference with DESIGN.md section 5, not a
constant to tune.
"""
import numpy as np
import pytest

import hacob_mj

KIN = "planar_tools_kinematic"


def stick_fraction(s):
    s = s.astype(float)
    moved_ball = np.abs(s[:, 21]) > 0.01
    moved_stick = (np.abs(s[:, 11] + 1.17) > 0.01) | (np.abs(s[:, 17] - 0.96) > 0.01)
    return float(np.mean(~moved_ball & moved_stick))


@pytest.mark.parametrize("rule", ["buffered", "random"])
def test_h_p_amb_reaches_stick_behaviour(rule):
    # measured, seeds 0-3, iterations 3000-4000: buffered 12.5, 0.0, 22.9, 15.7 %; random
    # 17.7, 25.5, 42.4, 35.4 % (random motor babbling: 0.8 %). A trial may stay with the
    # hand for thousands of iterations (the authors' did too), so the test is on 4 seeds.
    fractions = [stick_fraction(hacob_mj.run_trial(KIN, "H-P-AMB", 4000, seed,
                                                   overrides={"nn_tie_rule": rule}).log.s[100 + 3000:])
                 for seed in range(4)]
    assert np.mean(fractions) > 0.10 and sum(f > 0.05 for f in fractions) >= 3


def test_random_motor_babbling_rarely_grasps():
    log = hacob_mj.run_trial(KIN, "F-RmB", 4000, 0).log
    assert stick_fraction(log.s[100 + 3000:]) < 0.03
