"""The planar tool-use world simulated in MuJoCo: ``envs.load("planar_tools")``, and its
dm_control task, ``envs.dm_env("planar_tools")`` (``make_environment``). Its MJCF,
actuator map, rule configuration and registry entry are ``worlds.planar_tools``'.

The episode loop is ``MujocoToolWorld``'s (12 motor parameters, 4 DMPs: 3 joints +
gripper; the fast path the learner calls once per iteration: raw ``mujoco`` bindings,
index arrays computed once, no per-step allocation), and so is the reading of the 25
outcome values in ``planar_spec.LAYOUT`` (docs/model.md#the-world; ``OutcomeReader``). This
class names the MJCF, its actuators, its rules (``PlanarRules``) and its box and distance
(``planar_spec.box_outcome``), and gives the records in the plane.

The task steps the same MJCF under the same rules (this class's) one control step at a
time (``tool_task``): an action is the 4 commands of one control step (3 joint targets in
units of pi, and the gripper: open when >= 0), an episode lasts 50 steps, and feeding the
clipped DMP commands of motor parameters m step by step gives
``envs.load("planar_tools").execute(m)`` as the last step's ``outcome`` (it does not
rerun an unstable episode, below).

For rendering and inspection, ``world.model`` / ``world.data`` are the raw MuJoCo objects
and ``world.run_episode(m, on_step)`` runs one episode calling ``on_step(t, model, data)``
after each of the 50 control steps (rules applied, positions up to date).

One episode in which the simulation goes unstable is run again (``_episode``): when a
stick is grasped while its magnet holds the ball, the rules teleport the stick onto the
gripper (turned by up to pi, moved up to a metre) but leave the ball where it was, so the
magnet weld must swing the ball into place within one substep. Its rotational
correction is linearised (MuJoCo's quaternion residual), and from a turn of about 2 rad
on, with the ball's rotational inertia 1e-7 and no armature, it overshoots and diverges
(``mjWARN_BADQACC`` at dof 13, ``ball_rot``; run_trial planar_tools F-RGB seed 2,
iteration 9315). Such an episode is rerun from rest with ``PlanarRules.carry_ball`` on:
the grasp then moves the caught ball with its stick (same pose relative to the stick, as
the kinematic model's ball follows its magnet), and its outcome is returned. Every other
episode, stable ones with such a grasp included, runs exactly as before, to the bit: the
first run is always the old one, and only its failure starts the second.
"""
from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from ..dmp import DEFAULT_DMP
from ..paths import model_path
from . import planar_spec as P
from .base import SimulationError
from .mujoco_rules import ToolRules, rotate_about_z, translate_body
from .mujoco_world import MujocoToolWorld
from .rule_config import RuleConfig
from .spec import WorldSpec
from .worlds.planar_tools import ACTUATOR_COMMANDS, MODEL_FILE, PLANAR_RULES


class PlanarRules(ToolRules):
    """``ToolRules`` with the rerun's option ``carry_ball`` (off by default: exactly
    ``ToolRules``): a stick grasped while its magnet holds the ball takes the ball with it
    (the ball keeps its pose relative to the stick, velocities zeroed), instead of leaving
    it for the magnet weld to drag into place. ``regrasped_caught`` says whether the
    episode so far had such a grasp (either way)."""

    carry_ball = False

    def reset(self) -> None:
        super().reset()
        self.regrasped_caught = False

    def place_stick(self, i: int) -> None:
        if self.caught_by != i:
            super().place_stick(i)
            return
        self.regrasped_caught = True
        if not self.carry_ball:
            super().place_stick(i)
            return
        m, d = self.model, self.data
        stick, ball = self.stick_body[i], self.ball_body
        rot = d.xmat[stick].reshape(3, 3)
        rel = rot.T @ (d.xpos[ball] - d.xpos[stick])          # the ball in the stick's frame
        before = math.atan2(rot[1, 0], rot[0, 0])
        super().place_stick(i)                                # positions up to date
        rot = d.xmat[stick].reshape(3, 3)
        rotate_about_z(m, d, ball, math.atan2(rot[1, 0], rot[0, 0]) - before)
        mujoco.mj_kinematics(m, d)
        translate_body(m, d, ball, d.xpos[stick] + rot @ rel - d.xpos[ball])
        d.qvel[self.ball_dofs] = 0.0
        mujoco.mj_kinematics(m, d)


class MujocoPlanarWorld(MujocoToolWorld):
    """The paper's 2D world in MuJoCo. ``xml_path`` selects another MJCF (same names);
    ``spec``, when given, is the world's spec instead of ``planar_spec(name, dmp)`` (a
    variant's, from its registry entry: it names the world and its DMP set)."""

    rules_class = PlanarRules
    box_outcome = staticmethod(P.box_outcome)

    def __init__(self, name: str = "planar_tools", xml_path: str | Path | None = None,
                 rules: RuleConfig = PLANAR_RULES, dmp: str = DEFAULT_DMP, spec: WorldSpec | None = None):
        super().__init__(spec if spec is not None else P.planar_spec(name, dmp),
                         xml_path if xml_path is not None else model_path(MODEL_FILE),
                         rules, ACTUATOR_COMMANDS)

    def _episode(self, ctrl_traj, out, episode, on_step=None) -> None:
        """The base's episode; if it goes unstable after a grasp of the stick that holds
        the ball, once more from rest with the rules' ``carry_ball`` on (the module's
        docstring), and that outcome (``on_step`` is then called again from step 0). An
        instability without such a grasp, or again in the rerun, raises the first error."""
        rules = self.rules
        try:
            super()._episode(ctrl_traj, out, episode, on_step)
            return
        except SimulationError as first:
            if not rules.regrasped_caught:
                raise
            error = first
        mujoco.mj_resetData(self.model, self.data)
        rules.carry_ball = True
        try:
            super()._episode(ctrl_traj, out, episode, on_step)
        except SimulationError as again:
            raise error from again
        finally:
            rules.carry_ball = False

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


def make_environment(xml_path: str | Path | None = None, flat_observation: bool = False,
                      spec: WorldSpec | None = None):
    """The planar world as a ``dm_control.rl.control.Environment`` (50 control steps), on
    ``spec`` (a variant's; by default ``planar_tools``'). The hand's orientation is
    observed as ``hand_angle`` (``tool_task``); rules and box outcome are the world's
    (``MujocoPlanarWorld``)."""
    from .tool_task import ToolTask, tool_environment      # dm_control: for the task only
    world = MujocoPlanarWorld
    task = ToolTask(spec if spec is not None else P.planar_spec("planar_tools"), PLANAR_RULES, world.rules_class,
                    ACTUATOR_COMMANDS, world.box_outcome,
                    origin=(0.0, 0.0), reach=sum(P.SEGMENTS) + max(stick[0] for stick in P.STICKS))
    return tool_environment(task, xml_path if xml_path is not None else model_path(MODEL_FILE), flat_observation)
