"""``arm3d_tools``: the same experiment with an arm that moves in three dimensions (docs/arm3d.md).

The world is ``arm3d_mujoco.MujocoArm3DWorld`` (its rules ``FreeStickRules``), its task
``arm3d_mujoco.make_environment``; its constants and spec are ``arm3d_spec``'s.
"""
from __future__ import annotations

from dataclasses import replace

from .. import arm3d_spec as A
from ..registry import GymEnv, WorldEntry
from .planar_tools import PLANAR_RULES

MODEL_FILE = "arm3d_tools.xml"
# actuator name -> index of the DMP dimension (4 joints + gripper) it follows
ACTUATOR_COMMANDS = {"joint1": 0, "joint2": 1, "joint3": 2, "joint4": 3, "gripper": 4, "gripper_right": 4}
# the planar names (the MJCF uses the same ones), with the 3-D thresholds
ARM3D_RULES = replace(PLANAR_RULES, grasp_radius=A.GRASP_RADIUS, magnet_radius=A.MAGNET_RADIUS)

ENTRY = WorldEntry(
    name="arm3d_tools",
    description="the same experiment in 3D (yaw + 3 pitch joints + gripper on a table, 2 sticks, ball, 10 boxes)",
    tags=("3d", "mujoco", "magnets"),
    world="hacob_mj.envs.arm3d_mujoco:MujocoArm3DWorld",
    spec=A.arm3d_spec,
    mjcf=MODEL_FILE,
    dm_task="hacob_mj.envs.arm3d_mujoco:make_environment",
    dm_task_description="5 commands per step (yaw + 3 pitch targets + gripper), 50 steps; observes joints, "
                        "hand, sticks, ball",
    gym=(GymEnv("hacob_mj/Arm3DTools-v0", "episode",
                "one episode per step: action = the 15 motor parameters, achieved goal = the outcome"),
         GymEnv("hacob_mj/Arm3DToolsSteps-v0", "steps",
                "50 control steps of 5 commands, proprioception observed, goal in an outcome space")),
)
