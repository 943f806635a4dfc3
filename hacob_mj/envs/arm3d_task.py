"""The 3-D tool-use world as a dm_control task: ``envs.dm_env("arm3d_tools")``.

The MJCF, the rules (``FreeStickRules``) and the control-step loop of
``arm3d_mujoco.MujocoArm3DWorld`` (see ``tool_task``): an action is the 5 commands of one
control step (yaw and three pitch joint targets in units of pi, and the gripper: open
when >= 0), an episode lasts 50 steps, and the last step's ``outcome`` is the world's
35-value outcome.
"""
from __future__ import annotations

from pathlib import Path

from dm_control.rl import control

from ..paths import model_path
from . import arm3d_spec as A
from .arm3d_mujoco import ACTUATOR_COMMANDS, ARM3D_RULES, MODEL_FILE, FreeStickRules
from .mujoco_rules import RuleConfig
from .tool_task import ToolTask, tool_environment


class Arm3DToolsTask(ToolTask):
    """The 3-D task: the hand's orientation is ``hand_axis``, the unit vector along the
    last segment (in 3-D a direction, not one angle; a held stick points along it)."""

    dims = 3
    origin = (0.0, 0.0, A.SHOULDER_HEIGHT)
    reach = A.REACH + max(stick[0] for stick in A.STICKS)

    def __init__(self, rules: RuleConfig = ARM3D_RULES, name: str = "arm3d_tools"):
        super().__init__(A.arm3d_spec(name), rules, FreeStickRules, ACTUATOR_COMMANDS,
                         A.box_outcome)

    def hand_orientation(self, axis):
        return {"hand_axis": axis.copy()}


def make_environment(xml_path: str | Path | None = None, flat_observation: bool = False) -> control.Environment:
    """The 3-D world as a ``dm_control.rl.control.Environment`` (50 control steps)."""
    path = xml_path if xml_path is not None else model_path(MODEL_FILE)
    return tool_environment(Arm3DToolsTask(), path, flat_observation)
