"""``planar_tools_contact``: the planar world with tool use through contact, the sticks
pushing a damped ball and no magnets (docs/contact.md).

The world is ``planar_contact.MujocoContactWorld`` (the planar world's arm, actuators and
grasp on its own MJCF); its spec is the planar one. Its dm_control task,
``planar_contact.make_environment``, runs every step fine and settles after the last one,
as the world's episode runner does (docs/contact.md#the-dm_control-task-and-gymnasium).
"""
from __future__ import annotations

from dataclasses import replace

from ..planar_spec import planar_spec
from ..registry import GymEnv, WorldEntry
from .planar_tools import PLANAR_RULES

MODEL_FILE = "planar_tools_contact.xml"
# the planar names, without the magnet welds
CONTACT_RULES = replace(PLANAR_RULES, sticks=tuple(replace(s, magnet_weld=None) for s in PLANAR_RULES.sticks))

ENTRY = WorldEntry(
    name="planar_tools_contact",
    description="planar_tools with tool use through contact: the sticks push a damped ball, no magnets "
                "(docs/contact.md)",
    tags=("planar", "mujoco", "contact"),
    world="hacob_mj.envs.planar_contact:MujocoContactWorld",
    spec=planar_spec,
    mjcf=MODEL_FILE,
    dm_task="hacob_mj.envs.planar_contact:make_environment",
    dm_task_description="planar_tools' 4 commands per step, 50 steps, every step at the fine timestep, "
                        "then settled; observes joints, hand, sticks, ball",
    gym=(GymEnv("hacob_mj/PlanarToolsContact-v0", "episode",
                "one episode per step: action = the 12 motor parameters, achieved goal = the outcome"),
         GymEnv("hacob_mj/PlanarToolsContactSteps-v0", "steps",
                "50 control steps of 4 commands (the last one settles), goal in an outcome space")),
)
