"""The contact world's dm_control task and Gymnasium environments: every step fine, the
joint targets ramped as the world's fine rows, the settling after the last step, so that
feeding the DMP commands of m step by step gives the all-fine world's ``execute(m)`` to the
bit, and the default world's within its agreement; every observation, a pushed ball's
included, within the bounded specs; dm_env's own interface checks."""
import unittest

import numpy as np
import pytest
from dm_env import test_utils

from hacob_mj import envs
from hacob_mj.bench.world import search_episodes
from hacob_mj.envs import planar_contact as C
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.planar_contact import MujocoContactWorld

WORLD = "planar_tools_contact"
BALL = P.LAYOUT.span("ball_x", "ball_y")


@pytest.fixture(scope="module")
def episodes():
    """3 random motor vectors, 3 that grasp a stick and 5 that push the ball far."""
    stick, obj = search_episodes(envs.load("planar_tools_kinematic"), 10, 30, seed=2016, scan=20000)
    world = envs.load(WORLD)
    moved = obj[np.abs(world.execute_batch(obj)[:, BALL] - P.BALL_REST).max(axis=1) > 0.1]
    assert len(moved) >= 5
    return np.concatenate([np.random.default_rng(3).uniform(-1, 1, (3, 12)), stick[:3], moved[:5]])


def run(env, commands):
    ts, obs = env.reset(), []
    while not ts.last():
        ts = env.step(commands[len(obs)])
        obs.append(ts.observation)
    return obs


def test_step_wise_commands_give_the_all_fine_worlds_outcome_to_the_bit(episodes):
    """The last step's outcome is the all-fine world's execute(m), bit for bit (same
    model, rules, ramp, substeps and settling), and the default world's within 2e-5; the
    ball's final position is where it came to rest: the settling ran."""
    fine, world, env = MujocoContactWorld(coarse_until_grasp=False), envs.load(WORLD), envs.dm_env(WORLD)
    spec = env.observation_spec()
    pushed = 0
    for m in episodes:
        obs = run(env, world.commands(m))
        assert len(obs) == 50
        for o in obs:
            for key, value in o.items():
                spec[key].validate(value)
        last = obs[-1]["outcome"]
        assert last.tobytes() == fine.execute(m).tobytes()
        assert np.abs(last - world.execute(m)).max() < 2e-5
        pushed += fine.settle_steps > 0 and np.abs(last[BALL] - P.BALL_REST).max() > 0.1
        np.testing.assert_array_equal(obs[-1]["ball"], fine.rules.ball()[:2])        # where it came to rest
    assert pushed >= 3


def test_the_specs_hold_a_ball_pushed_anywhere_a_push_can_take_it():
    """The ball and the sticks are bounded by the arm's reach plus the farthest a push can
    send them: twice the fastest a ball leaves a stick times the slowest damping's time
    constant (0.05 s, the MJCF's damping rounded to 4 digits)."""
    env = envs.dm_env(WORLD)
    spec = env.observation_spec()
    reach = sum(P.SEGMENTS) + P.STICKS[0][0]
    travel = 2 * C.BALL_SPEED_FACTOR * C.MAX_TIP_SPEED * 0.05
    np.testing.assert_allclose(spec["ball"].maximum, 1.25 * (reach + travel), rtol=1e-4)
    np.testing.assert_allclose(spec["stick1_magnet"].minimum, -1.25 * (reach + travel), rtol=1e-4)
    np.testing.assert_allclose(spec["hand"].maximum, 1.25 * reach)           # the hand as in planar_tools


class ContactConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    """dm_env's own interface checks over two episodes and into a third."""

    def make_object_under_test(self):
        return envs.dm_env(WORLD)

    def make_action_sequence(self):
        spec = self.environment.action_spec()
        rng = np.random.default_rng(3)
        for _ in range(110):
            yield rng.uniform(spec.minimum, spec.maximum, spec.shape)


def test_the_gymnasium_environments_give_the_worlds_outcomes(episodes):
    """The episode environment is the default world's execute(m) to the bit; the steps
    environment, through the task, the all-fine world's."""
    gym = pytest.importorskip("gymnasium")
    import hacob_mj.gym  # noqa: F401 (registers)
    fine, world = MujocoContactWorld(coarse_until_grasp=False), envs.load(WORLD)
    one = gym.make("hacob_mj/PlanarToolsContact-v0", goal_space="outcome")
    steps = gym.make("hacob_mj/PlanarToolsContactSteps-v0", goal_space="outcome")
    for m in episodes[[0, 4, 7]]:
        one.reset(seed=0)
        obs = one.step(m)[0]
        assert obs["achieved_goal"].tobytes() == world.execute(m).tobytes()
        steps.reset(seed=0)
        for c in world.commands(m):
            obs, reward, terminated, truncated, info = steps.step(c)
        assert terminated and obs["achieved_goal"].tobytes() == fine.execute(m).tobytes()
