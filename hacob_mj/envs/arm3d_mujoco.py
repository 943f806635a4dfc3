"""The 3-D tool-use world in MuJoCo: ``envs.load("arm3d_tools")``, and its dm_control task,
``envs.dm_env("arm3d_tools")`` (``make_environment``). Its MJCF, actuator map, rule
configuration and registry entry are ``worlds.arm3d_tools``'.

15 motor parameters drive 5 DMPs (yaw, three pitch joints, gripper); the episode loop
and the stability checks are ``MujocoToolWorld``'s, the grasp / release / magnet rules
``ToolRules``' with 3-D distances. The sticks are free bodies, so placing one at the
gripper sets its whole pose (``FreeStickRules``). The 35 outcome values, read from the
simulation, are laid out by ``arm3d_spec.LAYOUT``: hand x, y, z and gripper state at the
three sample steps, each magnet's x, y, z at them, the ball's final x, y, z, box and
distance.

The MJCF ramps the joint targets across the substeps of a control step and ends each
step at rest on its command (``hacob_ramp_substeps``, models/arm3d_tools.xml says why: a
held stick follows a hand turning about axes that do not commute); ``hand_turns``
measures the turns that ramp has to spread.
"""
from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from ..dmp import DEFAULT_DMP
from ..paths import model_path
from . import arm3d_spec as A
from .mujoco_rules import ToolRules
from .mujoco_world import MujocoToolWorld
from .rule_config import RuleConfig
from .spec import WorldSpec
from .worlds.arm3d_tools import ACTUATOR_COMMANDS, ARM3D_RULES, MODEL_FILE


def hand_turns(M: np.ndarray, dmp: str = DEFAULT_DMP, first_step: int = 2) -> np.ndarray:
    """Per episode of motor parameters M (n, 15), the largest angle (rad) the last segment
    turns through in one control step from ``first_step`` on (2: the first step a held
    stick moves in), along the joint paths the ramp produces: the yaw rate about z and
    the summed pitch rate about the turning y axis are orthogonal, so the path's length
    is hypot(yaw change, summed pitch change). How the MJCF's timestep and ramp were
    sized (models/arm3d_tools.xml): the ramp spreads it over its substeps."""
    from ..dmp import checked_commands, dmp_set
    q = np.pi * checked_commands(np.asarray(M, dtype=float), A.N_DMPS, dmp=dmp_set(dmp))[:, :, :A.N_JOINTS]
    dq = np.diff(np.concatenate([np.zeros((q.shape[0], 1, A.N_JOINTS)), q], axis=1), axis=1)
    return np.hypot(dq[..., 0], dq[..., 1:].sum(axis=-1))[:, first_step:].max(axis=1)


def free_joint_qpos(model: mujoco.MjModel, body: int) -> int:
    """qpos address of the free joint of ``body`` (a KeyError names the body otherwise)."""
    start, num = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    if num == 1 and model.jnt_type[start] == mujoco.mjtJoint.mjJNT_FREE:
        return int(model.jnt_qposadr[start])
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)
    raise KeyError(f"body {name!r} must have exactly one free joint")


class FreeStickRules(ToolRules):
    """The rules for sticks on free joints: a grasped stick takes the gripper's pose."""

    def __init__(self, model, data, config: RuleConfig = ARM3D_RULES):
        super().__init__(model, data, config)
        self._stick_qpos = [free_joint_qpos(model, b) for b in self.stick_body]
        for i, (b, s) in enumerate(zip(self.stick_body, self.handle_site)):
            if int(model.site_bodyid[s]) != b or int(model.body_parentid[b]) != 0:
                raise ValueError(f"stick {i + 1}: its handle site must be on its body, a child of the world")

    def place_stick(self, i: int) -> None:
        """Put stick i's handle site on the gripper site, with the same orientation: the
        handle -> magnet axis (the handle's x axis) along the last segment."""
        m, d = self.model, self.data
        q_grip = np.empty(4)
        mujoco.mju_mat2Quat(q_grip, d.site_xmat[self.gripper_site])
        h = self.handle_site[i]
        q_local_inv = np.empty(4)
        mujoco.mju_negQuat(q_local_inv, m.site_quat[h])
        q_body = np.empty(4)
        mujoco.mju_mulQuat(q_body, q_grip, q_local_inv)
        offset = np.empty(3)
        mujoco.mju_rotVecQuat(offset, m.site_pos[h], q_body)
        adr = self._stick_qpos[i]
        d.qpos[adr:adr + 3] = d.site_xpos[self.gripper_site] - offset
        d.qpos[adr + 3:adr + 7] = q_body
        d.qvel[self.stick_dofs[i]] = 0.0
        mujoco.mj_forward(m, d)


class MujocoArm3DWorld(MujocoToolWorld):
    """The 3-D world. ``xml_path`` selects another MJCF with the same names; ``spec``, when
    given, is the world's spec instead of ``arm3d_spec(name, dmp)`` (a variant's)."""

    rules_class = FreeStickRules
    box_outcome = staticmethod(A.box_outcome)

    def __init__(self, name: str = "arm3d_tools", xml_path: str | Path | None = None,
                 rules: RuleConfig = ARM3D_RULES, dmp: str = DEFAULT_DMP, spec: WorldSpec | None = None):
        super().__init__(spec if spec is not None else A.arm3d_spec(name, dmp),
                         xml_path if xml_path is not None else model_path(MODEL_FILE),
                         rules, ACTUATOR_COMMANDS)


def make_environment(xml_path: str | Path | None = None, flat_observation: bool = False,
                     spec: WorldSpec | None = None):
    """The 3-D world as a ``dm_control.rl.control.Environment`` (50 control steps), on
    ``spec`` (a variant's; by default ``arm3d_tools``'): an action is the 5 commands of
    one control step (yaw and three pitch joint targets in units of pi, and the gripper:
    open when >= 0), and the last step's ``outcome`` is the world's 35-value outcome. The
    hand's orientation is observed as ``hand_axis`` (``tool_task``); rules and box outcome
    are the world's (``MujocoArm3DWorld``)."""
    from .tool_task import ToolTask, tool_environment      # dm_control: for the task only
    world = MujocoArm3DWorld
    task = ToolTask(spec if spec is not None else A.arm3d_spec(), ARM3D_RULES, world.rules_class,
                    ACTUATOR_COMMANDS, world.box_outcome,
                    origin=(0.0, 0.0, A.SHOULDER_HEIGHT), reach=A.REACH + max(stick[0] for stick in A.STICKS))
    return tool_environment(task, xml_path if xml_path is not None else model_path(MODEL_FILE), flat_observation)
