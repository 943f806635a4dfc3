"""The MJCF names and thresholds the tool rules read (docs/model.md#the-world), as plain data.

A world's module (``envs.worlds``) holds its ``RuleConfig`` beside its MJCF and actuator
map; the rules themselves (``mujoco_rules.ToolRules``) need MuJoCo, this does not, so a
world's declaration can be read without loading a simulator.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import planar_spec


@dataclass(frozen=True)
class StickNames:
    """MJCF names of one stick: its body, handle and magnet sites, and its two welds
    (gripper -> stick, stick -> ball). ``magnet_weld`` None: no magnet (a world whose
    sticks move the ball by contact; then no stick has one)."""

    body: str
    handle_site: str
    magnet_site: str
    grasp_weld: str
    magnet_weld: str | None


@dataclass(frozen=True)
class RuleConfig:
    """Names and thresholds the rules need; nothing else about the world."""

    gripper_site: str                 # the hand; its x axis is the direction a stick takes
    gripper_actuator: str             # its command's sign is the gripper state
    sticks: tuple[StickNames, ...]    # in checking order (stick 1 before stick 2)
    ball_body: str
    # the planar world's thresholds by default, from its spec (a world with others, the
    # 3-D one, gives its own: worlds.arm3d_tools.ARM3D_RULES)
    grasp_radius: float = planar_spec.GRASP_RADIUS
    magnet_radius: float = planar_spec.MAGNET_RADIUS
