"""The dm_control environment of the planar world: specs, reset, 50 steps, same physics."""
import dm_env
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.planar_task import make_environment

OBS = {"hand": (2,), "gripper": (1,), "stick1_magnet": (2,), "stick2_magnet": (2,),
       "ball": (2,), "box": (1,), "box_distance": (1,)}


@pytest.fixture(scope="module")
def env():
    return make_environment()


def test_specs(env):
    spec = env.action_spec()
    assert spec.shape == (4,)
    np.testing.assert_array_equal(spec.minimum, -1.0)
    np.testing.assert_array_equal(spec.maximum, 1.0)
    obs_spec = env.observation_spec()
    assert list(obs_spec) == list(OBS)
    for name, shape in OBS.items():
        assert obs_spec[name].shape == shape


def test_reset_then_fifty_steps(env):
    ts = env.reset()
    assert ts.step_type == dm_env.StepType.FIRST
    for name, shape in OBS.items():
        assert ts.observation[name].shape == shape
    np.testing.assert_allclose(ts.observation["hand"], [0.0, 1.0], atol=1e-12)
    assert ts.observation["gripper"][0] == 0.0
    np.testing.assert_allclose(ts.observation["stick1_magnet"], P.rest_magnet(0), atol=1e-12)
    np.testing.assert_allclose(ts.observation["stick2_magnet"], P.rest_magnet(1), atol=1e-12)
    np.testing.assert_allclose(ts.observation["ball"], P.BALL_REST, atol=1e-12)
    rng = np.random.default_rng(0)
    steps = []
    for _ in range(50):
        ts = env.step(rng.uniform(-1, 1, 4))
        steps.append(ts.step_type)
        assert ts.reward == 0.0 and ts.discount == 1.0
        assert np.all(np.isfinite(np.concatenate(list(ts.observation.values()))))
    assert steps[:-1] == [dm_env.StepType.MID] * 49 and steps[-1] == dm_env.StepType.LAST
    # the next step starts a new episode from rest
    ts = env.step(np.zeros(4))
    assert ts.step_type == dm_env.StepType.FIRST
    np.testing.assert_allclose(ts.observation["hand"], [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(ts.observation["stick1_magnet"], P.rest_magnet(0), atol=1e-12)


def test_bad_action_raises(env):
    env.reset()
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, np.nan, 0.0, 0.0]))


def motor_sets():
    """A random m, one that grasps a stick and one that moves the ball (kinematic search)."""
    kin = envs.load("planar_tools_kinematic")
    rule = kin.spec.behaviour
    rng = np.random.default_rng(11)
    M = rng.uniform(-1, 1, (4000, 12))
    cat = behaviour(kin.execute_batch(M), rule)
    stick = M[cat == STICK]
    near = np.clip(np.repeat(stick, 40, axis=0) + rng.normal(0, 0.1, (len(stick) * 40, 12)), -1, 1)
    moved = near[behaviour(kin.execute_batch(near), rule) == OBJECT]
    assert len(stick) and len(moved)
    return {"random": M[0], "stick": stick[0], "object": moved[0]}


# the observation that holds each point of the outcome layout
POINT_OBS = {"hand": "hand", "stick1": "stick1_magnet", "stick2": "stick2_magnet", "ball": "ball"}
SCALAR_OBS = {"gripper": "gripper", "box": "box", "dist": "box_distance"}


def channels(obs, k):
    """Each outcome channel of ``P.LAYOUT`` from the observations of the 50 steps: the
    samples at steps k, the final values at the last step."""
    values = {}
    for name in P.LAYOUT.sampled + P.LAYOUT.final:
        point, axis = P.LAYOUT.split(name)
        steps = k if name in P.LAYOUT.sampled else [-1]
        read = [obs[t][SCALAR_OBS[name]][0] if axis is None else obs[t][POINT_OBS[point]][axis] for t in steps]
        values[name] = np.array([read]) if name in P.LAYOUT.sampled else np.array(read)
    return values


def test_step_wise_commands_reproduce_the_episode_world(env):
    """Feeding the DMP commands of m one step at a time gives execute(m)'s outcome."""
    world = envs.load("planar_tools")
    for name, m in motor_sets().items():
        commands = world.commands(m)
        ts = env.reset()
        obs = []
        while not ts.last():
            ts = env.step(commands[len(obs)])
            obs.append(ts.observation)
        assert len(obs) == 50
        k = list(P.LAYOUT.sample_steps)
        got = P.LAYOUT.assemble(channels(obs, k))[0]
        expected = world.execute(m)
        np.testing.assert_allclose(np.clip(got, P.SENSORY_LOW, P.SENSORY_HIGH), expected, atol=1e-9, err_msg=name)


def test_flat_observation():
    env = make_environment(flat_observation=True)
    ts = env.reset()
    assert ts.observation["observations"].shape == (sum(np.prod(s) for s in OBS.values()),)
