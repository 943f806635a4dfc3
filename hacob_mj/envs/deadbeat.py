"""The MuJoCo worlds' gains follow from the timestep and the armature: checked at load.

Why (the MJCF comments give the derivation): with Euler integration and explicit gains,
a position servo with kp = A / h^2 and kv = A / h on a joint of inertia exactly A (its
armature) removes the error to a new target within one substep of length h; a weld with
direct stiffness 1 / h^2 and damping 1 / h (a negative solref) does the same for the pose
it holds. That is what lets the arm track the DMP commands as exactly as the kinematic
model assumes. Other gains lag behind the commands or overshoot and diverge (armature 0.5
with the shipped gains: every episode fails), and the links, sticks and ball must be light
beside the armature (stick and ball masses x 10: magnets 1.6e-3 off the kinematic model,
beyond the 1e-3 claimed). The relation is checked, not applied: the gains stay the
MJCF's numbers, so the simulation is the one any MuJoCo tool loads from the file.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

RELATIVE_TOLERANCE = 1e-9
# Inertia a commanded arm joint may have beyond its armature, as a fraction of it, with
# every stick and the ball carried at their farthest: the shipped models have 2.4e-3 (2D)
# and 2.3e-3 (3D). Measured on the fidelity test's stick and ball episodes, the errors
# grow in proportion: 4.1e-3 (stick and ball masses x 3) keeps the hand within 2.4e-5
# and the magnets within 4.4e-4 of the kinematic model, 1.0e-2 (x 10) does not.
MAX_EXTRA_INERTIA = 5e-3


def _name(model, kind, i: int) -> str:
    return mujoco.mj_id2name(model, kind, i) or f"#{i}"


def _close(have: float, want: float) -> bool:
    return abs(have - want) <= RELATIVE_TOLERANCE * abs(want)


def check_servos(model: mujoco.MjModel, where: str) -> None:
    """Every actuator is a deadbeat position servo on a joint: kp = A / h^2, kv = A / h."""
    h = float(model.opt.timestep)
    for a in range(model.nu):
        name = _name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
        if model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT or \
                model.actuator_biastype[a] != mujoco.mjtBias.mjBIAS_AFFINE:
            raise ValueError(f"{where}: actuator {name!r} must be a position servo on a joint "
                             "(a joint transmission with biastype 'affine')")
        joint = int(model.actuator_trnid[a, 0])
        armature = float(model.dof_armature[model.jnt_dofadr[joint]])
        kp, kv = -float(model.actuator_biasprm[a, 1]), -float(model.actuator_biasprm[a, 2])
        if not (_close(kp, armature / h ** 2) and _close(kv, armature / h)):
            raise ValueError(
                f"{where}: actuator {name!r}: kp = {kp:.10g}, kv = {kv:.10g}; a deadbeat servo on joint "
                f"{_name(model, mujoco.mjtObj.mjOBJ_JOINT, joint)!r} (armature {armature:g}) at timestep "
                f"{h:.10g} needs kp = armature / timestep^2 = {armature / h ** 2:.10g} and kv = armature / "
                f"timestep = {armature / h:.10g} (biasprm = \"offset -kp -kv\", gainprm scaled with kp)")
        if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_HINGE and not (
                _close(float(model.actuator_gainprm[a, 0]), math.pi * kp) and model.actuator_biasprm[a, 0] == 0.0):
            raise ValueError(f"{where}: actuator {name!r}: a joint command q is the target pi * q rad, so "
                             f"gainprm must be pi * kp = {math.pi * kp:.10g} and the bias offset 0")


def check_welds(model: mujoco.MjModel, welds, where: str) -> None:
    """The welds the rules switch are deadbeat: solref = (-1 / h^2, -1 / h)."""
    h = float(model.opt.timestep)
    for eq in welds:
        k, b = -float(model.eq_solref[eq, 0]), -float(model.eq_solref[eq, 1])
        if not (_close(k, 1 / h ** 2) and _close(b, 1 / h)):
            raise ValueError(
                f"{where}: weld {_name(model, mujoco.mjtObj.mjOBJ_EQUALITY, int(eq))!r}: solref = "
                f"{-k:.10g} {-b:.10g}; a deadbeat weld at timestep {h:.10g} needs solref = -1 / timestep^2 "
                f"-1 / timestep = {-1 / h ** 2:.10g} {-1 / h:.10g}")


def extra_inertia(model: mujoco.MjModel, data: mujoco.MjData, rules) -> dict[str, float]:
    """Per commanded hinge that carries the gripper: (its inertia at rest - armature + the
    inertia of every stick and the ball held at their farthest) / armature.

    The farthest is the joint's distance to the gripper at rest plus the longest stick
    (handle to magnet): a bound, not the exact worst pose. ``data`` must be at rest."""
    carrying = set()
    body = rules.gripper_body
    while body > 0:
        carrying.add(body)
        body = int(model.body_parentid[body])
    loads = [*rules.stick_body, rules.ball_body]
    longest = max(float(np.linalg.norm(data.site_xpos[m] - data.site_xpos[h]))
                  for m, h in zip(rules.magnet_site, rules.handle_site))
    grip = data.site_xpos[rules.gripper_site]
    unit, column = np.zeros(model.nv), np.zeros(model.nv)
    out = {}
    for a in range(model.nu):
        joint = int(model.actuator_trnid[a, 0])
        if model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_HINGE or int(model.jnt_bodyid[joint]) not in carrying:
            continue
        dof = int(model.jnt_dofadr[joint])
        armature = float(model.dof_armature[dof])
        unit[:] = 0.0
        unit[dof] = 1.0
        mujoco.mj_mulM(model, data, column, unit)         # column dof of the mass matrix
        reach = float(np.linalg.norm(data.xanchor[joint] - grip)) + longest
        load = sum(float(model.body_mass[b]) * reach ** 2 + float(model.body_inertia[b].max()) for b in loads)
        out[_name(model, mujoco.mjtObj.mjOBJ_JOINT, joint)] = float((column[dof] - armature + load) / armature)
    return out


def check_model(model: mujoco.MjModel, data: mujoco.MjData, rules, where: str) -> None:
    """All three checks; ``data`` at rest (after mj_forward). ValueError names the actuator,
    weld or joint and the numbers it needs."""
    check_servos(model, where)
    check_welds(model, rules.welds, where)
    for joint, extra in extra_inertia(model, data, rules).items():
        if extra > MAX_EXTRA_INERTIA:
            raise ValueError(
                f"{where}: joint {joint!r} carries {extra:.3g} of its armature beyond it (links, and sticks "
                f"and ball when held); the deadbeat servos track the commands closely only below "
                f"{MAX_EXTRA_INERTIA:g}: make the moving bodies lighter or the armature larger "
                f"(and the gains with it)")
