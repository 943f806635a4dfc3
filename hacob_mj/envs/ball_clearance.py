"""Whether a control step of the contact world can touch the ball: a bound, not a guess.

The contact world needs its fine timestep only where a stick may meet the ball (it is
chosen so that no stick passes through the ball between two collision checks). A control
step is *clear* when no geom of any stick can come within contact distance of the ball
during it, whatever the physics does between its substeps. Such a step makes no contact
at either timestep, so it may run at the coarse settings, whose damping keeps the
distance a coasting ball travels (``physics_settings.PhysicsSettings.retimed``;
docs/contact.md#fine-only-near-the-ball).

The bound, in the plane (every body moves in it; the distance in the plane is at most the
distance in space):
- each stick is its axis (handle site to magnet site) and a radius ``R`` about it that
  holds every geom of the stick (computed at load from the geoms' sizes and margins);
- during the step the arm's hinge angles move from where they are to the ramped targets
  between the previous command and this one (deadbeat servos: each substep ends on its
  target), so each joint angle stays within ``span_j`` = max(|pi c[t-1] - q|, |pi c[t] - q|)
  of its start; a point of a held stick at most ``rho_j`` from joint j's axis (the links
  from j to the gripper stretched, plus the stick's extent from its handle) then moves at
  most sum_j span_j rho_j from where it starts;
- the ball, coasting (slide joints only, damped: its speed only decays), moves at most
  its speed x the control step's length; a free stick must be slower than the rest
  speed (a stick's dofs are coupled, and only the ball pushes one), and then moves at
  most its speed (its hinge's times the stick's extent) x the control step's length;
- the step is clear if, for every stick, the distance from the ball's centre to its axis
  minus the two displacements exceeds ``R`` + the ball's radius + ``MARGIN``. ``MARGIN``
  covers the servos' and welds' tracking (1e-5 m measured).
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

MARGIN = 0.01            # m, beyond the geoms' own sizes and contact margins


def _segment_distance(p, a, b) -> float:
    """The distance in the plane from point p to the segment a-b (each x, y first)."""
    px, py, ax, ay = p[0], p[1], a[0], a[1]
    ux, uy = b[0] - ax, b[1] - ay
    den = ux * ux + uy * uy
    s = 0.0 if den == 0.0 else min(1.0, max(0.0, ((px - ax) * ux + (py - ay) * uy) / den))
    return math.hypot(px - ax - s * ux, py - ay - s * uy)


def _geom_reach(model, data, g: int, a: np.ndarray, b: np.ndarray) -> float:
    """How far from the segment a-b any point of geom g (plus its contact margin) lies: a
    sphere's centre distance plus radius, a capsule's farther end plus radius, any other
    shape its bounding sphere."""
    c = data.geom_xpos[g][:2]
    a, b = a.tolist(), b.tolist()
    extra = float(model.geom_margin[g])
    kind = int(model.geom_type[g])
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return _segment_distance(c.tolist(), a, b) + float(model.geom_size[g, 0]) + extra
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        half = float(model.geom_size[g, 1]) * data.geom_xmat[g].reshape(3, 3)[:2, 2]
        ends = max(_segment_distance((c + half).tolist(), a, b), _segment_distance((c - half).tolist(), a, b))
        return ends + float(model.geom_size[g, 0]) + extra
    return _segment_distance(c.tolist(), a, b) + float(model.geom_rbound[g]) + extra


class BallClearance:
    """The clearance test of one contact world (the module's docstring). Built on the
    model at rest; ``arm_actuators``: the hinge servos of the arm (target pi * command)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, rules, arm_actuators: np.ndarray,
                 rest_speed: float, control_step: float):
        self.model, self.data, self.rules = model, data, rules
        self.rest_speed, self.control_step = float(rest_speed), float(control_step)
        joints = model.actuator_trnid[arm_actuators, 0]
        self.arm_actuators = np.asarray(arm_actuators)
        self.qpos_adr = model.jnt_qposadr[joints]
        # rho: the links from each joint to the gripper stretched (joint anchors in chain
        # order, then the gripper site)
        points = np.vstack([data.xanchor[joints][:, :2], data.site_xpos[rules.gripper_site][:2]])
        links = np.linalg.norm(np.diff(points, axis=0), axis=1)
        to_gripper = np.cumsum(links[::-1])[::-1]
        self.handle, self.magnet = list(rules.handle_site), list(rules.magnet_site)
        self.rho, self.reach, self.extent = [], [], []
        ball_geoms = [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) == rules.ball_body]
        ball_c = data.xpos[rules.ball_body][:2]
        ball_r = max(float(np.linalg.norm(data.geom_xpos[g][:2] - ball_c)) + float(model.geom_rbound[g])
                     + float(model.geom_margin[g]) for g in ball_geoms)
        self.ball_radius = ball_r
        for i, body in enumerate(rules.stick_body):
            a, b = data.site_xpos[self.handle[i]][:2].copy(), data.site_xpos[self.magnet[i]][:2].copy()
            geoms = [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) == body]
            radius = max(_geom_reach(model, data, g, a, b) for g in geoms)
            extent = float(np.linalg.norm(b - a)) + radius       # the farthest point from the handle
            self.rho.append(to_gripper + extent)
            self.extent.append(extent)
            self.reach.append(radius + ball_r + MARGIN)
        self.ball_dofs = np.asarray(rules.ball_dofs)
        self.stick_dofs = [np.asarray(d) for d in rules.stick_dofs]
        self._rho = [[float(r) for r in rho] for rho in self.rho]  # (Python floats: the per-step test)
        # which of a stick's dofs turn it (their speed times its extent is a point's)
        hinge = lambda d: model.jnt_type[model.dof_jntid[d]] == mujoco.mjtJoint.mjJNT_HINGE
        self.stick_turns = [[bool(hinge(d)) for d in dofs] for dofs in self.stick_dofs]

    def clear(self, previous: np.ndarray, command: np.ndarray) -> bool:
        """True if the control step from the current state towards ``command`` (the arm
        hinges' commands, ramped from ``previous``) cannot touch the ball."""
        data, rules = self.data, self.rules
        qvel, rest, dt = data.qvel, self.rest_speed, self.control_step
        v = qvel[self.ball_dofs].tolist()
        ball_moves = math.hypot(*v) * dt if any(v) else 0.0
        held = rules.held
        ball = data.xpos[rules.ball_body].tolist()
        xpos = data.site_xpos
        span = None
        for i in range(len(self.rho)):
            if held[i]:
                if span is None:
                    pi = math.pi
                    span = [max(abs(pi * p - q), abs(pi * c - q)) for p, c, q in
                            zip(previous.tolist(), command.tolist(), data.qpos[self.qpos_adr].tolist())]
                moves = math.fsum([s * r for s, r in zip(span, self._rho[i])])
            else:
                v = qvel[self.stick_dofs[i]].tolist()
                if not any(v):
                    moves = 0.0
                else:
                    if max(map(abs, v)) >= rest:
                        return False
                    turns = self.stick_turns[i]
                    slide = math.hypot(*[x for x, turn in zip(v, turns) if not turn])
                    moves = (slide + sum(abs(x) for x, turn in zip(v, turns) if turn) * self.extent[i]) * dt
            gap = _segment_distance(ball, xpos[self.handle[i]].tolist(), xpos[self.magnet[i]].tolist())
            if gap - moves - ball_moves <= self.reach[i]:
                return False
        return True
