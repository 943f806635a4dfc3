"""The planar tool-use world simulated in MuJoCo: ``envs.load("planar_tools")``.

The episode loop is ``MujocoToolWorld``'s (12 motor parameters, 4 DMPs: 3 joints +
gripper; the fast path the learner calls once per iteration: raw ``mujoco`` bindings,
index arrays computed once, no per-step allocation), and so is the reading of the 25
outcome values in ``planar_spec.LAYOUT`` (docs/model.md#the-world). This class names the MJCF
and its actuators, computes the box and distance, and gives the records in the plane.

For rendering and inspection, ``world.model`` / ``world.data`` are the raw MuJoCo objects
and ``world.run_episode(m, on_step)`` runs one episode calling ``on_step(t, model, data)``
after each of the 50 control steps (rules applied, positions up to date).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..dmp import DEFAULT_DMP
from ..paths import model_path
from . import planar_spec as P
from .mujoco_rules import PLANAR_RULES, RuleConfig
from .mujoco_world import MujocoToolWorld

MODEL_FILE = "planar_tools.xml"
# actuator name -> index of the command (3 joints + gripper) it receives
ACTUATOR_COMMANDS = {"joint1": 0, "joint2": 1, "joint3": 2, "gripper": 3, "gripper_right": 3}
_BOX, _DIST, _BALL = P.LAYOUT.index("box"), P.LAYOUT.index("dist"), P.LAYOUT.span("ball_x", "ball_y")


class MujocoPlanarWorld(MujocoToolWorld):
    """The paper's 2D world in MuJoCo. ``xml_path`` selects another MJCF (same names)."""

    def __init__(self, name: str = "planar_tools", xml_path: str | Path | None = None,
                 rules: RuleConfig = PLANAR_RULES, dmp: str = DEFAULT_DMP):
        super().__init__(P.planar_spec(name, dmp), xml_path if xml_path is not None else model_path(MODEL_FILE),
                         rules, ACTUATOR_COMMANDS)

    def _finish_batch(self, out: np.ndarray) -> None:
        out[:, _BOX], out[:, _DIST] = P.box_outcome(out[:, _BALL])

    def run_commands(self, cmd, on_step=None) -> dict[str, np.ndarray]:
        """The base records in the plane: ``hand`` (50, 2), ``hand_angle`` (50,) in units
        of pi (the last segment's absolute angle), ``magnets`` (50, 2, 2), ``ball`` (50, 2);
        ``hand_axis``, ``held``, ``caught_by``, ``qpos``, ``outcome`` as the base's."""
        rec = super().run_commands(cmd, on_step)
        axis = rec["hand_axis"]
        rec["hand_angle"] = np.arctan2(axis[:, 1], axis[:, 0]) / np.pi
        rec["hand"] = rec["hand"][:, :2]
        rec["magnets"] = rec["magnets"][..., :2]
        rec["ball"] = rec["ball"][:, :2]
        return rec
