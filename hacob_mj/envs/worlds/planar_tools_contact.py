"""``planar_tools_contact``: the planar world with tool use through contact, the sticks
pushing a damped ball and no magnets (docs/contact.md).

The world is ``planar_contact.MujocoContactWorld`` (the planar world's arm, actuators and
grasp on its own MJCF); its spec is the planar one. It has no dm_control task: its
episode steps on after the 50 control steps until the ball is at rest, which a 50-step
task does not.
"""
from __future__ import annotations

from dataclasses import replace

from ..planar_spec import planar_spec
from ..registry import WorldEntry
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
)
