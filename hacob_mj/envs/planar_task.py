"""The planar tool-use world as a dm_control task, for step-wise (RL) use.

Same MJCF and the same rules (``mujoco_rules.ToolRules``) as the episode runner
``planar_mujoco.MujocoPlanarWorld``: this module only adapts them to dm_control's
``Task`` / ``Physics`` / ``control.Environment`` protocol. Every episode starts from rest;
an action is the 4 commands of one control step (3 joint targets in units of pi, and the
gripper: open when >= 0), each in [-1, 1] (clipped); an episode lasts 50 control steps
(0.04 s each), like the learner's episodes. Feeding the clipped DMP commands of motor
parameters m step by step reproduces ``envs.load("planar_tools").execute(m)``.

The world has no extrinsic reward (the paper's learner is intrinsically motivated):
``get_reward`` is 0; RL users wrap the environment with their own reward on the
observations.

    from hacob_mj.envs.planar_task import make_environment
    env = make_environment()
    ts = env.reset()
    while not ts.last():
        ts = env.step(action)          # action: (4,) in [-1, 1]
    ts.observation["ball"]
"""
from __future__ import annotations

import collections
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.rl import control
from dm_control.suite import base
from dm_env import specs

from ..dmp import N_STEPS
from ..paths import model_path
from . import planar_spec as P
from .mujoco_rules import PLANAR_RULES, RuleConfig, ToolRules
from .mujoco_world import actuator_map, substeps_of
from .planar_mujoco import ACTUATOR_COMMANDS, MODEL_FILE

N_COMMANDS = 4


class Physics(dm_mujoco.Physics):
    """Named read-outs of the planar world (world coordinates, x and y)."""

    def site_xy(self, name: str) -> np.ndarray:
        return self.named.data.site_xpos[name][:2].copy()

    def hand(self) -> np.ndarray:
        return self.site_xy(PLANAR_RULES.gripper_site)

    def magnet(self, stick: int) -> np.ndarray:
        return self.site_xy(PLANAR_RULES.sticks[stick].magnet_site)

    def ball(self) -> np.ndarray:
        return self.named.data.xpos[PLANAR_RULES.ball_body][:2].copy()


class PlanarToolsTask(base.Task):
    """Reset to rest, apply the 4 commands, run the rules around each physics step."""

    def __init__(self, rules: RuleConfig = PLANAR_RULES, random=None):
        super().__init__(random=random)
        self._config = rules
        self._rules: ToolRules | None = None
        self._command_of_actuator: np.ndarray | None = None

    def rules(self, physics) -> ToolRules:
        """The rule state bound to this physics' MjModel / MjData (built on first use)."""
        model, data = physics.model.ptr, physics.data.ptr
        if self._rules is None or self._rules.data is not data or self._rules.model is not model:
            self._rules = ToolRules(model, data, self._config)
            self._command_of_actuator = actuator_map(model, ACTUATOR_COMMANDS)
        return self._rules

    # ------------------------------------------------------------------ dm_control API
    def action_spec(self, physics):
        return specs.BoundedArray(shape=(N_COMMANDS,), dtype=np.float64, minimum=-1.0, maximum=1.0,
                                  name="joint1,joint2,joint3,gripper")

    def initialize_episode(self, physics):
        """Rest state of everything (physics.reset_context has already reset MjData)."""
        rules = self.rules(physics)
        rules.reset()
        super().initialize_episode(physics)

    def before_step(self, action, physics):
        action = np.asarray(getattr(action, "continuous_actions", action), dtype=float)
        if action.shape != (N_COMMANDS,):
            raise ValueError(f"action must have shape ({N_COMMANDS},) (3 joints + gripper); got {action.shape}")
        if not np.all(np.isfinite(action)):
            raise ValueError(f"action must be finite; got {action}")
        rules = self.rules(physics)
        physics.data.ptr.ctrl[:] = np.clip(action, -1.0, 1.0)[self._command_of_actuator]
        rules.before_physics()

    def after_step(self, physics):
        mujoco.mj_kinematics(physics.model.ptr, physics.data.ptr)
        self.rules(physics).after_physics()
        super().after_step(physics)

    def get_observation(self, physics):
        rules = self.rules(physics)
        ball = physics.ball()
        box, dist = P.box_outcome(ball[None])
        obs = collections.OrderedDict()
        obs["hand"] = physics.hand()
        obs["gripper"] = np.array([rules.gripper_state])
        obs["stick1_magnet"] = physics.magnet(0)
        obs["stick2_magnet"] = physics.magnet(1)
        obs["ball"] = ball
        obs["box"] = box
        obs["box_distance"] = dist
        return obs

    def get_reward(self, physics):
        return 0.0


def make_environment(xml_path: str | Path | None = None, random=None,
                     flat_observation: bool = False) -> control.Environment:
    """A ``dm_control.rl.control.Environment`` of the planar world: 50 control steps of
    ``hacob_substeps`` physics steps each, then the episode ends (and the next step
    resets it to rest)."""
    path = Path(xml_path) if xml_path is not None else model_path(MODEL_FILE)
    physics = Physics.from_xml_path(str(path))
    n_sub = substeps_of(physics.model.ptr)
    control_dt = physics.timestep() * n_sub
    # the environment ends an episode once step_count >= time_limit / control_dt; half a
    # step of margin keeps that exactly 50 whatever the rounding of the product
    time_limit = (N_STEPS - 0.5) * control_dt
    return control.Environment(physics, PlanarToolsTask(random=random), time_limit=time_limit,
                               n_sub_steps=n_sub, flat_observation=flat_observation)
