"""The dm_control task as a Gymnasium environment, one control step per step:
``hacob_mj/PlanarToolsSteps-v0``, ``.../Arm3DToolsSteps-v0``.

The action is one control step's commands (4 in 2D, 5 in 3D, in [-1, 1]: joint targets
in units of pi, then the gripper, open when >= 0; values outside are clipped, as the
dm_control task clips them, and ``info["action_clipped"]`` says so); 50 steps make an
episode, run by ``hacob_mj.envs.dm_env(world)`` under the world's rules, and the 50th
ends it (``terminated``: the outcome is complete).

Observation (a dict, as Gymnasium-Robotics' ``GoalEnv``):
- ``observation``: the task's observations but the outcome, flattened in its order
  (joint angles and velocities, hand position and orientation, gripper state, magnets,
  ball, box, box distance), then ``time`` (steps done / 50, so that the observation
  tells how much of the episode is left); ``env.unwrapped.layout`` names the slices;
- ``achieved_goal``: the goal-space slice of the outcome so far (the outcome if the
  episode stopped moving now; at the last step, the episode's outcome);
- ``desired_goal``: the goal of this episode.
The reward of every step is ``compute_reward`` of the achieved goal so far.
``info["outcome"]`` is the outcome so far.
"""
from __future__ import annotations

import numpy as np
from gymnasium import spaces

from ..dmp import N_STEPS
from .goal_env import ToolsGoalEnv, prepare_rendering

OUTCOME = "outcome"


class ToolsStepsEnv(ToolsGoalEnv):
    """``world``: a world with a dm_control task (``hacob_mj.envs.dm_env_names()``);
    ``goal_space``: a sensory space of the world or ``"outcome"``."""

    def __init__(self, world: str = "planar_tools", goal_space: str = "object",
                 render_mode: str | None = None, width: int = 480, height: int = 480,
                 camera: str | None = None):
        prepare_rendering(render_mode)
        from .. import envs

        self.dm_env = envs.dm_env(world)
        act = self.dm_env.action_spec()
        self.action_space = spaces.Box(np.broadcast_to(act.minimum, act.shape), np.broadcast_to(act.maximum, act.shape),
                                       dtype=np.float64)
        obs_spec = self.dm_env.observation_spec()
        self._names = [name for name in obs_spec if name != OUTCOME]
        self.layout, low, high, start = {}, [], [], 0
        for name in self._names:
            s = obs_spec[name]
            self.layout[name] = slice(start, start + s.shape[0])
            start += s.shape[0]
            low.append(np.broadcast_to(s.minimum, s.shape))
            high.append(np.broadcast_to(s.maximum, s.shape))
        self.layout["time"] = slice(start, start + 1)
        self._observation_box = spaces.Box(np.concatenate([*low, [0.0]]), np.concatenate([*high, [1.0]]),
                                           dtype=np.float64)
        self._setup(envs.spec(world), goal_space, render_mode)
        self._t = 0
        if render_mode is not None:
            physics = self.dm_env.physics
            self._make_renderer(physics.model.ptr, width, height, camera)

    def _flat(self, observation) -> np.ndarray:
        return np.concatenate([*(observation[name] for name in self._names), [self._t / N_STEPS]])

    def _start(self):
        self._t = 0
        obs = self.dm_env.reset().observation
        return self._flat(obs), obs[OUTCOME], {"outcome": obs[OUTCOME].copy()}

    def _advance(self, action):
        ts = self.dm_env.step(np.asarray(action, dtype=np.float64))
        self._t += 1
        obs = ts.observation
        return self._flat(obs), obs[OUTCOME], ts.last(), {"outcome": obs[OUTCOME].copy()}

    def _scene(self):
        physics = self.dm_env.physics
        return physics.model.ptr, physics.data.ptr
