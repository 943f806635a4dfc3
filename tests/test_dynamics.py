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


@pytest.mark.parametrize("seed", [0, 1])
def test_h_p_amb_reaches_stick_behaviour(seed):
    log = hacob_mj.run_trial(KIN, "H-P-AMB", 4000, seed).log
    assert stick_fraction(log.s[100 + 3000:]) > 0.05


def test_random_motor_babbling_rarely_grasps():
    log = hacob_mj.run_trial(KIN, "F-RmB", 4000, 0).log
    assert stick_fraction(log.s[100 + 3000:]) < 0.03
