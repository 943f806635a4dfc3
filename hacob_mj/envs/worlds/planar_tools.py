"""``planar_tools``: the paper's 2-D world simulated in MuJoCo (docs/model.md#the-mujoco-world).

The world is ``planar_mujoco.MujocoPlanarWorld`` (its rules ``PlanarRules``), its task
``planar_mujoco.make_environment``; its constants and spec are ``planar_spec``'s.
"""
from __future__ import annotations

from ..planar_spec import planar_spec
from ..registry import GymEnv, WorldEntry
from ..rule_config import RuleConfig, StickNames

MODEL_FILE = "planar_tools.xml"
# actuator name -> index of the command (3 joints + gripper) it receives
ACTUATOR_COMMANDS = {"joint1": 0, "joint2": 1, "joint3": 2, "gripper": 3, "gripper_right": 3}
# the MJCF's names for the rules, with the planar thresholds (RuleConfig's defaults)
PLANAR_RULES = RuleConfig(
    gripper_site="gripper",
    gripper_actuator="gripper",
    sticks=(
        StickNames("stick1", "handle1", "magnet1", "grasp1", "magnet1"),
        StickNames("stick2", "handle2", "magnet2", "grasp2", "magnet2"),
    ),
    ball_body="ball",
)

ENTRY = WorldEntry(
    name="planar_tools",
    description="the paper's 2D world in MuJoCo (3-joint arm + gripper, 2 sticks, ball, 10 boxes)",
    tags=("planar", "mujoco", "magnets"),
    world="hacob_mj.envs.planar_mujoco:MujocoPlanarWorld",
    spec=planar_spec,
    mjcf=MODEL_FILE,
    dm_task="hacob_mj.envs.planar_mujoco:make_environment",
    dm_task_description="4 commands per step (3 joint targets + gripper), 50 steps; observes joints, hand, "
                        "sticks, ball",
    gym=(GymEnv("hacob_mj/PlanarTools-v0", "episode",
                "one episode per step: action = the 12 motor parameters, achieved goal = the outcome"),
         GymEnv("hacob_mj/PlanarToolsSteps-v0", "steps",
                "50 control steps of 4 commands, proprioception observed, goal in an outcome space")),
)
