"""What follows the timestep in a deadbeat MuJoCo world, and how it is retimed.

The planar worlds' servos and welds are deadbeat at their timestep (``deadbeat``): a world
that runs some control steps at another number of substeps (the contact world coarse where
no contact can happen, ``planar_tools_fast`` with one substep while nothing is held) keeps
both sets here and writes one into the model before the steps that use it.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from . import deadbeat

CONTROL_STEP = 0.04                   # s, the DMP dt


def dof_inertia(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Each dof's own inertia (the mass matrix's diagonal: a slide's mass, a hinge's
    inertia about its axis) in the configuration ``data`` holds."""
    unit, column, out = np.zeros(model.nv), np.zeros(model.nv), np.empty(model.nv)
    for d in range(model.nv):
        unit[:] = 0.0
        unit[d] = 1.0
        mujoco.mj_mulM(model, data, column, unit)
        out[d] = column[d]
    return out


@dataclass(frozen=True, eq=False)
class PhysicsSettings:
    """What follows the timestep: the timestep, the servos' gain and bias
    (``actuator_gainprm[:, 0]``, ``actuator_biasprm[:, :3]``), the welds' solref and the
    joints' damping (``dof_damping``). The contacts' solref is the MJCF's settings' only:
    the contact world's coarse step is one that no contact can happen in."""
    substeps: int
    timestep: float
    gain: np.ndarray
    bias: np.ndarray
    weld_solref: np.ndarray
    damping: np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel, welds: np.ndarray, substeps: int) -> "PhysicsSettings":
        """The model's current settings, ``substeps`` per control step."""
        return cls(substeps, float(model.opt.timestep), model.actuator_gainprm[:, 0].copy(),
                   model.actuator_biasprm[:, :3].copy(), model.eq_solref[welds].copy(),
                   model.dof_damping.copy())

    def retimed(self, substeps: int, inertia: np.ndarray) -> "PhysicsSettings":
        """The same servos and welds at ``substeps`` per control step, still deadbeat: kp
        (and the gain and offset that scale with it) and a weld's stiffness go as 1 / h^2,
        kv and a weld's damping as 1 / h (deadbeat.py). A damped dof of inertia I
        (``inertia``: each dof's own, the mass matrix's diagonal) keeps the distance it
        coasts from a given speed: explicit Euler at step h with damping b coasts
        v (I / b - h), so the new damping is I / (I / b - h_self + h), and a ball that
        changes settings mid-coast comes to rest where it would have at either one
        (docs/contact.md#fine-only-near-the-ball)."""
        h = CONTROL_STEP / substeps
        r = self.timestep / h
        bias = self.bias * np.array([r * r, r * r, r])
        damped = self.damping > 0
        damping = self.damping.copy()
        damping[damped] = inertia[damped] / (inertia[damped] / self.damping[damped] - self.timestep + h)
        return PhysicsSettings(substeps, h, self.gain * (r * r), bias, self.weld_solref * np.array([r * r, r]),
                               damping)

    def apply(self, model: mujoco.MjModel, welds: np.ndarray) -> None:
        """Write these settings into the model, in place (assigned, never scaled: the same
        bytes every time)."""
        model.opt.timestep = self.timestep
        model.actuator_gainprm[:, 0] = self.gain
        model.actuator_biasprm[:, :3] = self.bias
        model.eq_solref[welds] = self.weld_solref
        model.dof_damping[:] = self.damping


def mjcf_and_retimed(model: mujoco.MjModel, data: mujoco.MjData, welds: np.ndarray, substeps: int,
                     other: int, where: str) -> tuple[PhysicsSettings, PhysicsSettings]:
    """The model's settings (the MJCF's, ``substeps`` per control step) and the same
    retimed to ``other`` substeps, these checked deadbeat at their timestep (ValueError
    naming ``where`` and the numbers needed); the model is left at the MJCF's. ``data``
    at rest (each dof's inertia is read from it)."""
    mjcf = PhysicsSettings.of(model, welds, substeps)
    retimed = mjcf.retimed(other, dof_inertia(model, data))
    retimed.apply(model, welds)
    try:
        deadbeat.check_servos(model, where)
        deadbeat.check_welds(model, welds, where)
    finally:
        mjcf.apply(model, welds)
    return mjcf, retimed
