"""The grasp / release / magnet rules of docs/model.md#the-world on a live MuJoCo simulation.

One implementation, used by the fast episode runner (``mujoco_world``) and by the
dm_control task (``tool_task``). Every decision is made from simulated positions
(``site_xpos``, ``xpos``, ``xmat``) and every effect is a weld equality constraint switched
in ``data.eq_active``; the kinematic model is never consulted.

Within one control step the order is the kinematic model's (``kinematic.simulate``):

1. ``before_physics()`` once the step's commands are in ``data.ctrl``: the gripper state
   (+1 open if the gripper command >= 0, else -1; 0 before the first step) is read from
   the actuator command; at a state change the held sticks are released (weld off,
   velocities zeroed) *before* the physics runs, so a released stick stays where it was
   at the end of the previous step, as in the kinematic model.
2. the physics step (the caller's): held sticks follow the gripper through their welds,
   a caught ball follows its magnet.
3. ``after_physics()``: on an open -> closed change, each stick whose handle is within
   the grasp radius of the gripper is placed at the gripper, aligned with it, and welded
   there; then, while the ball is free, the magnets are checked in order (stick 1 first)
   and the first within the magnet radius catches the ball (placed on the magnet, welded)
   for the rest of the episode.

The rules know only names and thresholds (``rule_config.RuleConfig``, each world's from
its module in ``envs.worlds``); distances are 3-D. Placing a stick and stopping a
released one are methods a subclass may override (the planar versions rotate about z and
translate; a 3-D world with free joints overrides them).

A weld is switched on holding the bodies as they are, and MuJoCo keeps that relative pose
in the *model* (``eq_data``): per-episode state in the MjModel. So is one option: when the
welds are the model's only possible constraints (no joint or tendon limits, contacts,
friction loss, flexes or other equalities: ``welds_only_constraints``), the constraint
stage is switched off (``mjDSBL_CONSTRAINT``) while no weld is on. It then has nothing to
solve, and skipping it changes no bit (tests/test_fidelity.py) but saves about 5 % of a
physics step. So one MjModel serves one simulation: rules built on a model that already
has rules on another MjData (a ``physics.copy(share_model=True)``, say) are refused; give
each simulation its own model.
"""
from __future__ import annotations

import math
import weakref
from math import dist

import mujoco
import numpy as np

from .rule_config import RuleConfig


# MjModel -> (a weak reference to) the MjData whose rules write its eq_data
_SIMULATION_OF_MODEL: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def claim_model(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Make ``data`` the one simulation whose rules may write ``model.eq_data``; ValueError
    if another MjData still alive holds it."""
    held = _SIMULATION_OF_MODEL.get(model)
    other = held() if held is not None else None
    if other is not None and other is not data:
        raise ValueError(
            "this MjModel already has tool rules running on another MjData: the rules write each "
            "episode's weld poses into model.eq_data, so simulations sharing a model would move each "
            "other's welds; give each its own model (copy.copy(model), physics.copy(share_model=False), "
            "or one world per thread)")
    _SIMULATION_OF_MODEL[model] = weakref.ref(data)


def _id(model, objtype, name: str, what: str) -> int:
    i = mujoco.mj_name2id(model, objtype, name)
    if i < 0:
        raise KeyError(f"the model has no {what} named {name!r}")
    return i


_CONSTRAINT = int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
# joint kinds as plain ints: comparing an MjModel entry with the enum itself costs
# microseconds a time, and a grasp's moves compare a few (docs/speed.md)
_FREE, _SLIDE, _HINGE = (int(k) for k in (mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_SLIDE,
                                          mujoco.mjtJoint.mjJNT_HINGE))


def welds_only_constraints(model: mujoco.MjModel, welds) -> bool:
    """True if, with the equalities ``welds`` off, the model can have no constraint at all."""
    flags = model.opt.disableflags
    off = lambda bit: bool(flags & int(bit))
    D = mujoco.mjtDisableBit
    contacts = not off(D.mjDSBL_CONTACT) and bool((model.geom_contype | model.geom_conaffinity).any())
    friction = not off(D.mjDSBL_FRICTIONLOSS) and bool(model.dof_frictionloss.any() or model.tendon_frictionloss.any())
    limits = not off(D.mjDSBL_LIMIT) and bool(model.jnt_limited.any() or model.tendon_limited.any())
    others = sorted(int(w) for w in welds) != list(range(model.neq))
    return not (contacts or friction or limits or others or model.nflex)


def body_dofs(model, body: int) -> np.ndarray:
    """Indices in qvel of the dofs of the joints of ``body`` (not of its children)."""
    start, num = int(model.body_dofadr[body]), int(model.body_dofnum[body])
    return np.arange(start, start + max(num, 0))


class ToolRules:
    """Applies the rules to one (MjModel, MjData) pair; holds the per-episode state.

    State (read-only for callers): ``gripper_state`` (0 before the first step),
    ``held`` (one bool per stick), ``caught_by`` (index of the stick whose magnet holds
    the ball, -1 while free).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, config: RuleConfig):
        claim_model(model, data)
        self.model, self.data, self.config = model, data, config
        self.gripper_site = _id(model, mujoco.mjtObj.mjOBJ_SITE, config.gripper_site, "site")
        self.gripper_body = int(model.site_bodyid[self.gripper_site])
        self.gripper_act = _id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, config.gripper_actuator, "actuator")
        self.ball_body = _id(model, mujoco.mjtObj.mjOBJ_BODY, config.ball_body, "body")
        self.ball_dofs = body_dofs(model, self.ball_body)
        n = len(config.sticks)
        self.stick_body = [_id(model, mujoco.mjtObj.mjOBJ_BODY, s.body, "body") for s in config.sticks]
        self.handle_site = [_id(model, mujoco.mjtObj.mjOBJ_SITE, s.handle_site, "site") for s in config.sticks]
        self.magnet_site = [_id(model, mujoco.mjtObj.mjOBJ_SITE, s.magnet_site, "site") for s in config.sticks]
        self.grasp_weld = [_id(model, mujoco.mjtObj.mjOBJ_EQUALITY, s.grasp_weld, "equality") for s in config.sticks]
        magnets = [s.magnet_weld is not None for s in config.sticks]
        if any(magnets) and not all(magnets):
            raise ValueError("either every stick has a magnet weld or none has")
        self.magnet_weld = [_id(model, mujoco.mjtObj.mjOBJ_EQUALITY, s.magnet_weld, "equality")
                            for s in config.sticks if s.magnet_weld is not None]
        self.stick_dofs = [body_dofs(model, b) for b in self.stick_body]
        for i in range(n):
            self._check_weld(self.grasp_weld[i], self.gripper_body, self.stick_body[i])
            if self.magnet_weld:
                self._check_weld(self.magnet_weld[i], self.stick_body[i], self.ball_body)
        self.welds = np.array(self.grasp_weld + self.magnet_weld)
        # activation rewrites the welds' eq_data (the relative pose to hold); reset puts
        # back what the MJCF declared
        self._eq_data0 = model.eq_data[self.welds].copy()
        # the constraint stage: off while no weld is on, if nothing else can constrain
        # (set switch_constraints False before a reset to keep it on: same bits, slower)
        self._flags = int(model.opt.disableflags)
        self._touched = True                 # reset() rewrites welds, eq_data and that flag
        self.switch_constraints = welds_only_constraints(model, self.welds)
        # welds the MJCF declares on: a reset must switch them off every time
        self._welds_start_on = bool(model.eq_active0[self.welds].any())
        self._grasp_r = config.grasp_radius
        # no magnet welds: no magnet ever catches the ball
        self._magnet_r = config.magnet_radius if self.magnet_weld else -math.inf
        self._n = n
        # which MJCF element each read-out point is, the one place that says it: point
        # name -> (MjData position array, row). The hand is the gripper site, ``stickN``
        # stick N's magnet site, the ball its body. The outcome's channels (``hand_x``,
        # ``stick1_y``, ``ball_z``: MujocoToolWorld), the per-step records, the dm_control
        # task's observations and these rules read them by ``point`` / ``hand`` /
        # ``magnet`` / ``ball``.
        self.points = {"hand": ("site_xpos", self.gripper_site), "ball": ("xpos", self.ball_body)}
        self.points.update({f"stick{i + 1}": ("site_xpos", s) for i, s in enumerate(self.magnet_site)})
        # row views into the data's arrays (MjData never reallocates them): the per-step
        # checks then read positions without creating arrays
        self._ctrl = data.ctrl
        self._hand_pos = self.hand()
        self._handle_pos = [data.site_xpos[s] for s in self.handle_site]
        self._magnet_pos = [self.magnet(i) for i in range(n)]
        self._ball_pos = self.ball()
        self.reset()

    def _check_weld(self, eq: int, body1: int, body2: int) -> None:
        m = self.model
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_EQUALITY, eq)
        if m.eq_type[eq] != mujoco.mjtEq.mjEQ_WELD or m.eq_objtype[eq] != mujoco.mjtObj.mjOBJ_BODY:
            raise ValueError(f"equality {name!r} must be a weld between bodies")
        if (int(m.eq_obj1id[eq]), int(m.eq_obj2id[eq])) != (body1, body2):
            want = (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, body1),
                    mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, body2))
            raise ValueError(f"weld {name!r} must join bodies {want[0]!r} (body1) and {want[1]!r} (body2)")

    # ---------------------------------------------------------------- read-outs
    # Views of the live MjData rows (up to date once the positions are: after a step's
    # kinematics); a caller that keeps one past the step copies it.
    def point(self, name: str) -> np.ndarray:
        """The world position (3,) of read-out point ``name`` (``self.points``)."""
        field, row = self.points[name]
        return getattr(self.data, field)[row]

    def hand(self) -> np.ndarray:
        """The hand: the gripper site's position."""
        return self.point("hand")

    def hand_axis(self) -> np.ndarray:
        """The gripper site's x axis: the direction a held stick points."""
        return self.data.site_xmat[self.gripper_site].reshape(3, 3)[:, 0]

    def magnet(self, i: int) -> np.ndarray:
        """Stick ``i``'s magnet site (0-based; outcome channel ``stick{i + 1}_*``)."""
        return self.point(f"stick{i + 1}")

    def ball(self) -> np.ndarray:
        """The ball body's position."""
        return self.point("ball")

    # ---------------------------------------------------------------- episode state
    def reset(self) -> None:
        """Episode start: all welds off (with the MJCF's eq_data), gripper state 0,
        nothing held, ball free. (Welds, eq_data and the constraint flag are rewritten
        only if a weld was switched on since the last reset: only the rules touch them.)"""
        if self._touched or self._welds_start_on:
            self.data.eq_active[self.welds] = 0
            self.model.eq_data[self.welds] = self._eq_data0
            self._constraints(False)
            self._touched = False
        self.gripper_state = 0.0
        self.closing = False
        self.held = [False] * self._n
        self.n_held = 0
        self.caught_by = -1

    def control_step(self, ctrl, physics) -> None:
        """One control step under the rules, its order written here once (the module's
        1-3): the step's commands ``ctrl`` to the actuators, release on a gripper change
        (``before_physics``), the substeps of physics (``physics()``: the caller's, plain
        or ramped), then ``end_step``: positions refreshed, grasp on closing, the magnets.
        The episode runner (``MujocoToolWorld._episode``, at every step under the rules)
        and the dm_control task (``tool_task.RampedPhysics.step``) both run it."""
        self._ctrl[:] = ctrl
        self.before_physics()
        physics()
        self.end_step()

    def end_step(self) -> None:
        """The end of a control step, after its physics: the positions brought up to date
        (``mj_kinematics``), then ``after_physics``. Also the end of the step after a
        native stretch of quiet steps (``MujocoToolWorld._episode``: ``idle`` has noted
        what ``before_physics`` would have)."""
        mujoco.mj_kinematics(self.model, self.data)
        self.after_physics()

    def before_physics(self) -> None:
        """After the step's commands are written, before stepping: release on a change."""
        state = 1.0 if self._ctrl[self.gripper_act] >= 0.0 else -1.0
        prev = self.gripper_state
        self.gripper_state = state
        self.closing = prev == 1.0 and state == -1.0
        if state != prev:
            for i in range(self._n):
                if self.held[i]:
                    self.release(i)

    def idle(self, state: float, now: float) -> None:
        """Control steps ran with nothing held, none closing (no rule could act, so
        ``before_physics`` was not called): the gripper state moved to ``state``. ``now``
        is the state of the step whose commands are in ``data.ctrl``; this notes it as
        ``before_physics`` would (with nothing held, that is all it would do)."""
        if self.n_held:
            raise RuntimeError("idle steps with a stick held: the rules must run at every step")
        self.gripper_state = float(now)
        self.closing = state == 1.0 and now == -1.0

    def after_physics(self) -> None:
        """After stepping (positions up to date): grasp on closing, then the magnets."""
        if self.closing:
            self._grasp()
        # only a held stick's magnet moves (a released one is stopped, and was checked at
        # its last held step), so with none held there is nothing to catch
        if self.caught_by < 0 and self.n_held:
            self._magnets()

    # ---------------------------------------------------------------- the rules
    def _grasp(self) -> None:
        hand = self._hand_pos.tolist()
        near = [dist(h.tolist(), hand) <= self._grasp_r for h in self._handle_pos]
        # decide from the positions of this step first, then move: grasping one stick
        # must not change whether the other one is within reach
        for i in range(self._n):
            if near[i]:
                self.place_stick(i)
                self._activate(self.grasp_weld[i])
                self.held[i] = True
                self.n_held += 1
                mujoco.mj_forward(self.model, self.data)

    def _magnets(self) -> None:
        ball = self._ball_pos.tolist()
        for i, mag in enumerate(self._magnet_pos):
            if dist(mag.tolist(), ball) <= self._magnet_r:
                self.place_ball(i)
                self._activate(self.magnet_weld[i])
                self.caught_by = i
                mujoco.mj_forward(self.model, self.data)
                return

    def release(self, i: int) -> None:
        """Let go of stick ``i``: weld off, then stop it where it is.

        ``mj_forward`` then refreshes what depends on the welds and velocities, so that a
        split step (dm_control's ``mj_step2`` after ``mj_step1``) sees the change too."""
        self.data.eq_active[self.grasp_weld[i]] = 0
        self.held[i] = False
        self.n_held -= 1
        if not (self.n_held or self.caught_by >= 0):
            self._constraints(False)
        self.stop_stick(i)
        mujoco.mj_forward(self.model, self.data)

    # ---------------------------------------------------------------- overridable moves
    # Each must leave the positions (xpos, xquat, site_xpos) up to date, e.g. with
    # mj_kinematics: the weld then takes the new relative pose and mj_forward follows.
    def place_stick(self, i: int) -> None:
        """Put stick i's handle on the gripper site, its handle->magnet axis (the handle
        site's x axis) along the gripper site's x axis. Planar: rotate the stick's hinge
        about z, then translate it along its slide joints."""
        m, d = self.model, self.data
        g = d.site_xmat[self.gripper_site]
        h = d.site_xmat[self.handle_site[i]]
        # x axes are the first column of the row-major 3x3 matrices
        delta = math.atan2(g[3], g[0]) - math.atan2(h[3], h[0])
        rotate_about_z(m, d, self.stick_body[i], delta)
        mujoco.mj_kinematics(m, d)
        translate_body(m, d, self.stick_body[i], d.site_xpos[self.gripper_site] - d.site_xpos[self.handle_site[i]])
        d.qvel[self.stick_dofs[i]] = 0.0
        mujoco.mj_kinematics(m, d)

    def place_ball(self, i: int) -> None:
        """Put the ball's centre on magnet i (translation only)."""
        m, d = self.model, self.data
        translate_body(m, d, self.ball_body, d.site_xpos[self.magnet_site[i]] - d.xpos[self.ball_body])
        d.qvel[self.ball_dofs] = 0.0
        mujoco.mj_kinematics(m, d)

    def stop_stick(self, i: int) -> None:
        """A released stick stays where it is: zero its velocities (and the ball's, if its
        magnet holds the ball, so that the magnet weld does not drag the stick on)."""
        d = self.data
        d.qvel[self.stick_dofs[i]] = 0.0
        if self.caught_by == i:
            d.qvel[self.ball_dofs] = 0.0

    # ---------------------------------------------------------------- weld switching
    def _activate(self, eq: int) -> None:
        """Weld on, holding the two bodies in their current relative pose."""
        set_weld_to_current_pose(self.model, self.data, eq)
        self._touched = True
        self.data.eq_active[eq] = 1
        self._constraints(True)

    @property
    def switch_constraints(self) -> bool:
        """Whether the constraint stage is switched off while no weld is on (applied from
        the next reset)."""
        return self._switch

    @switch_constraints.setter
    def switch_constraints(self, value: bool) -> None:
        self._switch = bool(value)
        self._touched = True

    def _constraints(self, on: bool) -> None:
        """The constraint stage on (a weld is on) or off (none is; if ``switch_constraints``)."""
        off = not on and self._switch
        self.model.opt.disableflags = self._flags | _CONSTRAINT if off else self._flags


def set_weld_to_current_pose(model, data, eq: int) -> None:
    """Write into ``model.eq_data[eq]`` the current pose of body2 in body1's frame, with
    the anchor at body2's origin, so that the weld holds the bodies as they are now."""
    b1, b2 = int(model.eq_obj1id[eq]), int(model.eq_obj2id[eq])
    p1, q1 = data.xpos[b1], data.xquat[b1]
    p2, q2 = data.xpos[b2], data.xquat[b2]
    q1inv = np.empty(4)
    mujoco.mju_negQuat(q1inv, q1)
    relpos = np.empty(3)
    mujoco.mju_rotVecQuat(relpos, p2 - p1, q1inv)
    relquat = np.empty(4)
    mujoco.mju_mulQuat(relquat, q1inv, q2)
    eqd = model.eq_data[eq]
    eqd[0:3] = 0.0
    eqd[3:6] = relpos
    eqd[6:10] = relquat


def translate_body(model, data, body: int, delta: np.ndarray) -> None:
    """Move ``body`` by the world vector ``delta`` through its own joints: the first 3
    qpos of a free joint, or its slide joints (axes taken as orthonormal)."""
    start, num = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    kinds, adrs, qpos, axes = model.jnt_type, model.jnt_qposadr, data.qpos, data.xaxis
    moved = np.zeros(3)
    for j in range(start, start + num):
        adr, kind = int(adrs[j]), int(kinds[j])
        if kind == _FREE:
            qpos[adr:adr + 3] += delta
            return
        if kind == _SLIDE:
            axis = axes[j]
            step = float(axis @ delta)
            qpos[adr] += step
            moved += step * axis
    if dist(moved.tolist(), np.asarray(delta, float).tolist()) > 1e-9:
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)
        raise ValueError(f"body {name!r} cannot be translated by {delta} with its slide joints")


def rotate_about_z(model, data, body: int, angle: float) -> None:
    """Turn ``body`` by ``angle`` rad about its hinge joint with a z axis."""
    start, num = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    kinds, axes = model.jnt_type, data.xaxis
    for j in range(start, start + num):
        z = float(axes[j, 2])
        if int(kinds[j]) == _HINGE and abs(abs(z) - 1.0) < 1e-9:
            data.qpos[int(model.jnt_qposadr[j])] += angle if z > 0.0 else -angle
            return
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)
    raise ValueError(f"body {name!r} has no hinge about z to rotate it with")
