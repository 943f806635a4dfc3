"""The dm_control tasks of the MuJoCo worlds (``envs.dm_env``): specs, rest, 50 steps,
bad actions, the dm_env conformance mixin, and step-wise commands that reproduce the
episode world's outcome exactly."""
import unittest

import dm_env
import numpy as np
import pytest
from dm_env import test_utils

from hacob_mj import envs
from hacob_mj.analysis.behaviour import OBJECT, behaviour
from hacob_mj.envs import arm3d_spec as A
from hacob_mj.envs import planar_spec as P
from records import layout_values

WORLDS = ("planar_tools", "arm3d_tools")
BOX_OUTCOME = {"planar_tools": P.box_outcome, "arm3d_tools": A.box_outcome}


def obs_shapes(world):
    d, n_joints, orientation = (2, 3, {"hand_angle": (1,)}) if world == "planar_tools" else (3, 4, {"hand_axis": (3,)})
    sensory = envs.spec(world).sensory_dim
    return {"joint_angles": (n_joints,), "joint_velocities": (n_joints,), "hand": (d,), **orientation,
            "gripper": (1,), "stick1_magnet": (d,), "stick2_magnet": (d,), "ball": (d,), "box": (1,),
            "box_distance": (1,), "outcome": (sensory,)}


REST = {  # hand, magnets and ball at rest, from the specs
    "planar_tools": dict(hand=[0.0, 1.0], magnets=[P.rest_magnet(0), P.rest_magnet(1)], ball=P.BALL_REST),
    "arm3d_tools": dict(hand=[0.0, 0.0, A.SHOULDER_HEIGHT + A.REACH], magnets=[A.rest_magnet(0), A.rest_magnet(1)],
                        ball=A.BALL_REST),
}


@pytest.fixture(scope="module", params=WORLDS)
def world_env(request):
    return request.param, envs.dm_env(request.param)


def test_registry():
    # the contact world's task: tests/test_contact_task.py
    assert envs.dm_env_names() == sorted(WORLDS + ("planar_tools_contact",))
    assert set(envs.dm_env_names()) <= set(envs.names())
    with pytest.raises(KeyError, match="planar_tools_kinematic.*planar_tools"):
        envs.dm_env("planar_tools_kinematic")


def test_specs(world_env):
    world, env = world_env
    n = envs.spec(world).motor_dim // 3
    spec = env.action_spec()
    assert spec.shape == (n,)
    np.testing.assert_array_equal(spec.minimum, -1.0)
    np.testing.assert_array_equal(spec.maximum, 1.0)
    obs_spec = env.observation_spec()
    shapes = obs_shapes(world)
    assert list(obs_spec) == list(shapes)
    for name, shape in shapes.items():
        assert obs_spec[name].shape == shape
    np.testing.assert_array_equal(obs_spec["outcome"].minimum, envs.spec(world).sensory_low)
    np.testing.assert_array_equal(obs_spec["outcome"].maximum, envs.spec(world).sensory_high)


def test_reset_is_rest(world_env):
    world, env = world_env
    obs = env.reset().observation
    rest = REST[world]
    np.testing.assert_array_equal(obs["joint_angles"], 0.0)
    np.testing.assert_array_equal(obs["joint_velocities"], 0.0)
    np.testing.assert_allclose(obs["hand"], rest["hand"], atol=1e-12)
    if world == "planar_tools":
        np.testing.assert_allclose(obs["hand_angle"], [0.5], atol=1e-12)     # straight up
    else:
        np.testing.assert_allclose(obs["hand_axis"], [0.0, 0.0, 1.0], atol=1e-12)
    assert obs["gripper"][0] == 0.0
    for i in range(2):
        np.testing.assert_allclose(obs[f"stick{i + 1}_magnet"], rest["magnets"][i], atol=1e-12)
    np.testing.assert_allclose(obs["ball"], rest["ball"], atol=1e-12)


@pytest.mark.parametrize("world", WORLDS)
@pytest.mark.parametrize("t", [5, 20])
def test_outcome_so_far_is_the_outcome_of_stopping_now(world, t):
    """Mid-episode, ``outcome`` is the outcome the episode would have if it stopped
    moving now: that of the same commands held from step t on (the servos hold the arm
    to ~1e-5)."""
    episode_world, env = envs.load(world), envs.dm_env(world)
    commands = episode_world.commands(np.random.default_rng(5).uniform(-1, 1, episode_world.motor_dim))
    env.reset()
    for k in range(t + 1):
        now = env.step(commands[k]).observation["outcome"]
    held = commands.copy()
    held[t + 1:] = commands[t]
    stopped = episode_world.run_commands(held)["outcome"]
    np.testing.assert_allclose(now, stopped, atol=1e-4)
    assert np.abs(now - episode_world.run_commands(commands)["outcome"]).max() > 0.05   # it did move on


@pytest.mark.parametrize("world", WORLDS)
def test_outcome_so_far_is_the_world_records_at_this_step(world, motor_sets):
    """At every step t, ``outcome`` is the layout read off the episode world's own records
    of the same commands (``run_commands``), to the bit: each sample at its step if
    reached, else at step t; ball, box and distance at step t. On an episode that grasps
    a stick and moves the ball."""
    episode_world, env = envs.load(world), envs.dm_env(world)
    spec = episode_world.spec
    layout = spec.layout
    commands = episode_world.commands(motor_sets(world)["object"])
    rec = episode_world.run_commands(commands)
    env.reset()
    for t in range(50):
        obs = env.step(commands[t]).observation
        want = layout.assemble(layout_values(layout, rec, BOX_OUTCOME[world], t))[0]
        clipped = np.clip(want, spec.sensory_low, spec.sensory_high)
        np.testing.assert_array_equal(obs["outcome"], clipped, err_msg=f"step {t}")
        np.testing.assert_array_equal(obs["box_distance"], want[[layout.index("dist")]], err_msg=f"step {t}")


def test_fifty_steps_then_a_new_episode(world_env):
    world, env = world_env
    ts = env.reset()
    assert ts.step_type == dm_env.StepType.FIRST
    rng = np.random.default_rng(0)
    steps = []
    for _ in range(50):
        ts = env.step(rng.uniform(-1, 1, env.action_spec().shape))
        steps.append(ts.step_type)
        assert ts.reward == 0.0 and ts.discount == 1.0
    assert steps[:-1] == [dm_env.StepType.MID] * 49 and steps[-1] == dm_env.StepType.LAST
    # the next step starts a new episode from rest
    ts = env.step(np.zeros(env.action_spec().shape))
    assert ts.step_type == dm_env.StepType.FIRST
    np.testing.assert_allclose(ts.observation["hand"], REST[world]["hand"], atol=1e-12)
    np.testing.assert_allclose(ts.observation["stick1_magnet"], REST[world]["magnets"][0], atol=1e-12)


def test_bad_action_raises(world_env):
    world, env = world_env
    n = env.action_spec().shape[0]
    env.reset()
    with pytest.raises(ValueError, match=rf"shape \({n},\)"):
        env.step(np.zeros(n - 1))
    bad = np.zeros(n)
    bad[1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)


@pytest.mark.parametrize("world", WORLDS)
def test_step_wise_commands_reproduce_the_episode_world(world, motor_sets):
    """Feeding the DMP commands of m one step at a time gives execute(m)'s outcome, to the
    bit (same model, rules and step loop); the joints follow the commands, and the hand's
    orientation is the last segment's (docs/model.md#the-world in 2D)."""
    episode_world, env = envs.load(world), envs.dm_env(world)
    sets = motor_sets(world)
    for name, m in sets.items():
        commands = episode_world.commands(m)
        ts = env.reset()
        obs = []
        while not ts.last():
            ts = env.step(commands[len(obs)])
            obs.append(ts.observation)
        assert len(obs) == 50
        spec = env.observation_spec()
        for o in obs:                     # within the bounded specs, grasps included
            for key, value in o.items():
                spec[key].validate(value)
        np.testing.assert_array_equal(obs[-1]["outcome"], episode_world.execute(m), err_msg=name)
        angles = np.array([o["joint_angles"] for o in obs])
        np.testing.assert_allclose(angles, commands[:, :-1], atol=1e-4, err_msg=name)
        assert np.abs(np.array([o["joint_velocities"] for o in obs])).max() < 1.0
        if world == "planar_tools":
            want = (0.5 + angles.sum(axis=1) + 1.0) % 2.0 - 1.0
            got = np.array([o["hand_angle"][0] for o in obs])
            np.testing.assert_allclose((got - want + 1.0) % 2.0 - 1.0, 0.0, atol=1e-9, err_msg=name)
        else:
            yaw, tilt = np.pi * angles[:, 0], np.pi * angles[:, 1:].sum(axis=1)
            want = np.column_stack([np.sin(tilt) * np.cos(yaw), np.sin(tilt) * np.sin(yaw), np.cos(tilt)])
            np.testing.assert_allclose([o["hand_axis"] for o in obs], want, atol=1e-9, err_msg=name)
    assert behaviour(episode_world.execute(sets["object"])[None], episode_world.spec.behaviour)[0] == OBJECT


def test_flat_observation():
    env = envs.dm_env("planar_tools", flat_observation=True)
    ts = env.reset()
    size = sum(np.prod(s) for s in obs_shapes("planar_tools").values())
    assert ts.observation["observations"].shape == (size,)
    env.observation_spec()["observations"].validate(ts.observation["observations"])


class _Conformance(test_utils.EnvironmentTestMixin):
    """dm_env's own interface checks; the action sequence runs two full episodes and
    into a third, so the LAST -> FIRST contract is checked too, and every observation
    is validated against the bounded specs."""

    world = ""

    def make_object_under_test(self):
        return envs.dm_env(self.world)

    def make_action_sequence(self):
        spec = self.environment.action_spec()
        rng = np.random.default_rng(3)
        for _ in range(110):
            yield rng.uniform(spec.minimum, spec.maximum, spec.shape)


class PlanarToolsConformance(_Conformance, unittest.TestCase):
    world = "planar_tools"


class Arm3DToolsConformance(_Conformance, unittest.TestCase):
    world = "arm3d_tools"
