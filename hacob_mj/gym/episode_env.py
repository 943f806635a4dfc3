"""One episode of a world per Gymnasium step: ``hacob_mj/PlanarTools-v0``, ``.../Arm3DTools-v0``.

The action is the world's motor parameters m (12 in 2D, 15 in 3D, in [-1, 1]; values
outside are clipped, as ``world.execute`` clips them, and ``info["action_clipped"]`` says
so); the step runs ``world.execute(m)``, the episode of the HACOB learner, and the episode ends
(``terminated``). This is the learner's own setting as a goal-conditioned bandit: a
policy maps a desired goal to motor parameters.

Observation (a dict, as Gymnasium-Robotics' ``GoalEnv``):
- ``observation``: the world's outcome vector (docs/model.md#the-world layout); at reset the
  outcome of the motionless episode (m = 0: everything at rest, the gripper open);
- ``achieved_goal``: its goal-space slice; ``desired_goal``: the goal of this episode.
``info["outcome"]`` is the outcome vector too, for relabelling in other spaces.
"""
from __future__ import annotations

import numpy as np
from gymnasium import spaces

from .goal_env import ToolsGoalEnv, prepare_rendering


class ToolsEpisodeEnv(ToolsGoalEnv):
    """``world``: any ``hacob_mj.envs`` name (rendering needs a MuJoCo one);
    ``goal_space``: a sensory space of the world or ``"outcome"``."""

    def __init__(self, world: str = "planar_tools", goal_space: str = "object",
                 render_mode: str | None = None, width: int = 480, height: int = 480,
                 camera: str | None = None):
        prepare_rendering(render_mode)
        from .. import envs

        self.world = envs.load(world)
        spec = self.world.spec
        self.action_space = spaces.Box(spec.motor_low, spec.motor_high, dtype=np.float64)
        self._observation_box = spaces.Box(spec.sensory_low, spec.sensory_high, dtype=np.float64)
        self._setup(spec, goal_space, render_mode)
        self._still = self.world.execute(np.zeros(spec.motor_dim))
        if render_mode is not None:
            if not hasattr(self.world, "model"):
                raise ValueError(f"world {world!r} has no MuJoCo model to render; "
                                 f"render a MuJoCo world (e.g. planar_tools)")
            self._make_renderer(self.world.model, width, height, camera)

    def _start(self):
        if hasattr(self.world, "reset"):
            self.world.reset()               # so that render() shows the rest state
        return self._still, self._still, {"outcome": self._still.copy()}

    def _advance(self, action):
        s = self.world.execute(action)
        return s, s, True, {"outcome": s.copy()}

    def _scene(self):
        return self.world.model, self.world.data
