"""The planar tool-use world as a dm_control task: ``envs.dm_env("planar_tools")``.

The MJCF, the rules and the control-step loop of ``planar_mujoco.MujocoPlanarWorld``
(see ``tool_task``): an action is the 4 commands of one control step (3 joint targets in
units of pi, and the gripper: open when >= 0), an episode lasts 50 steps. Feeding the
clipped DMP commands of motor parameters m step by step gives
``envs.load("planar_tools").execute(m)`` as the last step's ``outcome``.

    from hacob_mj import envs
    env = envs.dm_env("planar_tools")
    ts = env.reset()
    while not ts.last():
        ts = env.step(action)          # action: (4,) in [-1, 1]
    ts.observation["ball"], ts.observation["outcome"]
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from dm_control.rl import control

from ..paths import model_path
from . import planar_spec as P
from .mujoco_rules import PLANAR_RULES, RuleConfig, ToolRules
from .planar_mujoco import ACTUATOR_COMMANDS, MODEL_FILE
from .tool_task import ToolTask, tool_environment


class PlanarToolsTask(ToolTask):
    """The planar task: the hand's orientation is ``hand_angle``, the last segment's
    absolute angle in units of pi, wrapped to [-1, 1) (docs/model.md#the-world)."""

    dims = 2
    origin = (0.0, 0.0)
    reach = sum(P.SEGMENTS) + max(stick[0] for stick in P.STICKS)

    def __init__(self, rules: RuleConfig = PLANAR_RULES, name: str = "planar_tools"):
        super().__init__(P.planar_spec(name), rules, ToolRules, ACTUATOR_COMMANDS,
                         P.box_outcome)

    def hand_orientation(self, axis):
        angle = np.arctan2(axis[1], axis[0]) / np.pi
        return {"hand_angle": np.array([(angle + 1.0) % 2.0 - 1.0])}


def make_environment(xml_path: str | Path | None = None, flat_observation: bool = False) -> control.Environment:
    """The planar world as a ``dm_control.rl.control.Environment`` (50 control steps)."""
    path = xml_path if xml_path is not None else model_path(MODEL_FILE)
    return tool_environment(PlanarToolsTask(), path, flat_observation)
