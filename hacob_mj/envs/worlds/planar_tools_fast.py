"""``planar_tools_fast``: ``planar_tools``' MJCF and rules at one substep per control step
while nothing is held, the arm 100 times lighter (docs/model.md#the-fast-mujoco-world).

The world is ``planar_fast.MujocoPlanarFastWorld``; its spec is the planar one. It has no
dm_control task or Gymnasium id of its own: those of ``planar_tools`` step the MJCF's
settings throughout.
"""
from __future__ import annotations

from ..planar_spec import planar_spec
from ..registry import WorldEntry
from .planar_tools import MODEL_FILE

ENTRY = WorldEntry(
    name="planar_tools_fast",
    description="planar_tools at 1 substep per control step while nothing is held, 3 while a stick is, "
                "the arm 100x lighter (docs/model.md#the-fast-mujoco-world)",
    tags=("planar", "mujoco", "magnets"),
    world="hacob_mj.envs.planar_fast:MujocoPlanarFastWorld",
    spec=planar_spec,
    mjcf=MODEL_FILE,
    options={"idle_substeps": 1, "arm_mass_scale": 0.01},
)
