"""``planar_tools_kinematic``: the planar world as the paper's exact kinematic rules, the
fidelity oracle of the MuJoCo world and its fast twin (docs/model.md#the-world); and
``planar_tools_kinematic_unclipped``, the same without clipping the DMP commands
(docs/authors-data.md). The world is ``kinematic.KinematicPlanarWorld``; no MJCF, no task.
"""
from __future__ import annotations

from ..planar_spec import planar_spec
from ..registry import WorldEntry

ENTRY = WorldEntry(
    name="planar_tools_kinematic",
    description="the same world as the paper's exact kinematic rules (fast, the fidelity oracle)",
    tags=("planar", "kinematic", "magnets"),
    world="hacob_mj.envs.kinematic:KinematicPlanarWorld",
    spec=planar_spec,
)

UNCLIPPED = WorldEntry(
    name="planar_tools_kinematic_unclipped",
    description="planar_tools_kinematic without clipping the DMP commands to [-1, 1] (docs/authors-data.md)",
    tags=ENTRY.tags,
    world=ENTRY.world,
    spec=planar_spec,
    options={"clip_commands": False},
)
