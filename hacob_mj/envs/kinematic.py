"""The exact kinematic model of the planar world: the paper's own rules, vectorised.

It is the fidelity oracle of the MuJoCo world and a fast back end. Every rule of
docs/model.md#the-world is applied per step, over a batch of independent episodes at once.
"""
from __future__ import annotations

import math

import numpy as np

from ..dmp import DEFAULT_DMP, N_STEPS, check_bounds, checked_commands, dmp_set
from . import planar_spec as P
from .base import World


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles in units of pi to [-1, 1)."""
    return (angle + 1.0) % 2.0 - 1.0


# the arm's segment lengths and the rest of the sticks and the ball (docs/model.md#the-world), built once
_LENGTHS = tuple(float(s) for s in P.SEGMENTS)
REST_HANDLE = np.array([[s[1], s[2]] for s in P.STICKS])
REST_MAGNET = np.array([P.rest_magnet(i) for i in range(len(P.STICKS))])
BALL_REST = np.asarray(P.BALL_REST, dtype=float)


def arm_kinematics(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hand position (..., 2) and hand angle (...,) for joint commands q (..., 3).

    The hand is the sum of the segments in joint order: ``(l0 c0 + l1 c1) + l2 c2``, as
    numpy's sum over the last axis of three adds them."""
    hand, angles = _hand(q)
    return hand, wrap(angles[..., -1])


def _hand(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``arm_kinematics``' hand, and the absolute angles of the segments before wrapping."""
    angles = 0.5 + np.add.accumulate(q, axis=-1)          # np.cumsum's own arithmetic
    rad = np.pi * angles
    l0, l1, l2 = _LENGTHS
    hand = np.empty(q.shape[:-1] + (2,))
    for axis, f in enumerate((np.cos, np.sin)):
        v = f(rad)
        hand[..., axis] = l0 * v[..., 0] + l1 * v[..., 1] + l2 * v[..., 2]
    return hand, angles


def gripper_state(g: np.ndarray) -> np.ndarray:
    """+1 open (g >= 0), -1 closed."""
    return np.where(g >= 0.0, 1.0, -1.0)


def simulate(traj: np.ndarray) -> dict[str, np.ndarray]:
    """Apply the rules of section 3 to command trajectories (n, 50, 4).

    Returns per-step arrays: hand (n, 50, 2), gripper (n, 50), magnets (n, 50, 2, 2)
    [step, stick, xy], and the final ball position (n, 2).

    Nothing but the arm moves before the first grasp, and a first grasp can only happen
    at a closing step near a handle at rest; so the step-by-step rules run only for the
    episodes that have such a step, from the first one on (most random episodes have none).
    """
    n = traj.shape[0]
    hand, hand_angle = arm_kinematics(traj[:, :, :3])
    grip = gripper_state(traj[:, :, 3])
    prev_grip = np.empty_like(grip)
    prev_grip[:, 0] = 0.0
    prev_grip[:, 1:] = grip[:, :-1]
    closing = (prev_grip == 1.0) & (grip == -1.0)
    changed = grip != prev_grip

    magnets = np.empty((n, N_STEPS, 2, 2))
    magnets[...] = REST_MAGNET
    ball = np.empty((n, 2))
    ball[...] = BALL_REST

    # a grasp at a closing step within reach of a handle at rest (the distance as the
    # rules compute it: sqrt(dx^2 + dy^2))
    can_grasp = np.zeros(closing.shape, dtype=bool)
    rows, steps = np.nonzero(closing)
    if rows.size:
        d = hand[rows, steps][:, None, :] - REST_HANDLE
        near = np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]) <= P.GRASP_RADIUS
        can_grasp[rows, steps] = near.any(axis=1)
    active = np.flatnonzero(can_grasp.any(axis=1))
    if active.size:
        t0 = int(can_grasp[active].any(axis=0).argmax())
        step = _step_rules_one if active.size == 1 else _step_rules
        mags, ball[active] = step(hand[active], hand_angle[active], closing[active],
                                  changed[active], t0)
        magnets[active, t0:] = mags
    return {"hand": hand, "gripper": grip, "magnets": magnets, "ball": ball}


def _step_rules(hand, hand_angle, closing, changed, t0):
    """The per-step rules from step t0 on (everything is at rest before t0)."""
    n = hand.shape[0]
    lengths = np.array([s[0] for s in P.STICKS])
    handle = np.tile(np.array([[s[1], s[2]] for s in P.STICKS]), (n, 1, 1))   # (n, 2, 2)
    angle = np.tile(np.array([s[3] for s in P.STICKS]), (n, 1))              # (n, 2)
    held = np.zeros((n, 2), dtype=bool)
    ball = np.tile(np.asarray(P.BALL_REST, dtype=float), (n, 1))
    caught_by = np.full(n, -1)
    magnets = np.empty((n, N_STEPS - t0, 2, 2))
    rows = np.arange(n)
    for t in range(t0, N_STEPS):
        h = hand[:, t]
        # release first: a held stick is let go at the first change of the gripper state
        held &= ~changed[:, t, None]
        near = np.linalg.norm(handle - h[:, None, :], axis=2) <= P.GRASP_RADIUS
        held |= closing[:, t, None] & near
        handle = np.where(held[:, :, None], h[:, None, :], handle)
        angle = np.where(held, hand_angle[:, t, None], angle)
        rad = np.pi * angle
        mag = handle + lengths[None, :, None] * np.stack([np.cos(rad), np.sin(rad)], -1)
        magnets[:, t - t0] = mag
        free = caught_by < 0
        if free.any():
            d = np.linalg.norm(mag - ball[:, None, :], axis=2) <= P.MAGNET_RADIUS
            # stick 1 is checked before stick 2
            newly = free & d.any(axis=1)
            caught_by = np.where(newly, np.where(d[:, 0], 0, 1), caught_by)
        on = caught_by >= 0
        ball = np.where(on[:, None], mag[rows, np.maximum(caught_by, 0)], ball)
    return magnets, ball


def _step_rules_one(hand, hand_angle, closing, changed, t0):
    """``_step_rules`` for one episode, on Python floats: the same operations in the same
    order, so the same bits (numpy's per-step overhead made a single episode cost ~1 ms).
    The cosines and sines come from numpy, as in the batched rules."""
    rec, ball = _rules_one(hand[0].tolist(), hand_angle, closing[0].tolist(), changed[0].tolist(), t0)
    return np.array(rec)[None], np.array([ball])


def _rules_one(h, hand_angle, closing, changed, t0):
    """``_step_rules_one`` on the hand positions (a list of 50 (x, y)) and the closing and
    changed steps as lists: the magnets of steps t0..49 as a list of ((x, y), (x, y)), and
    the final ball (x, y)."""
    cos_h = np.cos(np.pi * hand_angle[0]).tolist()
    sin_h = np.sin(np.pi * hand_angle[0]).tolist()
    rest = np.array([s[3] for s in P.STICKS])
    cos_r, sin_r = np.cos(np.pi * rest).tolist(), np.sin(np.pi * rest).tolist()
    lengths = [s[0] for s in P.STICKS]
    sticks = range(len(P.STICKS))
    hx = [s[1] for s in P.STICKS]
    hy = [s[2] for s in P.STICKS]
    mags = [(hx[i] + lengths[i] * cos_r[i], hy[i] + lengths[i] * sin_r[i]) for i in sticks]
    held = [False] * len(lengths)
    r_grasp, r_magnet = P.GRASP_RADIUS, P.MAGNET_RADIUS
    bx, by = (float(v) for v in P.BALL_REST)
    caught = -1
    rec = []
    for t in range(t0, N_STEPS):
        x, y = h[t]
        if changed[t]:                # release first: let go at a change of the gripper state
            held = [False] * len(lengths)
        for i in sticks:
            if closing[t] and not held[i]:
                dx, dy = hx[i] - x, hy[i] - y
                held[i] = math.sqrt(dx * dx + dy * dy) <= r_grasp
            if held[i]:
                hx[i], hy[i] = x, y
                mags[i] = (x + lengths[i] * cos_h[t], y + lengths[i] * sin_h[t])
        rec.append(tuple(mags))
        if caught < 0:
            # stick 1 is checked before stick 2; a stick not held has not moved since its
            # last check (at t0 all are checked), which found it out of reach of the ball
            # (still at rest), so only the held ones can catch it
            for i in sticks:
                if held[i] or t == t0:
                    dx, dy = mags[i][0] - bx, mags[i][1] - by
                    if math.sqrt(dx * dx + dy * dy) <= r_magnet:
                        caught = i
                        break
        if caught >= 0:
            bx, by = mags[caught]
    return rec, (bx, by)


_K = list(P.LAYOUT.sample_steps)
_REST_MAGNET_ROWS = REST_MAGNET.tolist()
_REST_HANDLE_ROWS = REST_HANDLE.tolist()
_SPAN = {name: P.LAYOUT.span(name) for name in P.LAYOUT.sampled}
_BALL_BOX_DIST = P.LAYOUT.span("ball_x", "dist")


def _rest_outcome() -> np.ndarray:
    """The outcome of an episode in which nothing but the arm moves, its hand and gripper
    values left to fill (they are zero here)."""
    n = N_STEPS
    rec = {"hand": np.zeros((1, n, 2)), "gripper": np.zeros((1, n)),
           "magnets": np.broadcast_to(REST_MAGNET, (1, n, 2, 2)), "ball": BALL_REST[None].copy()}
    return outcome(**rec)


def outcome_one(traj: np.ndarray) -> np.ndarray:
    """``outcome(**simulate(traj))`` of one command trajectory (1, 50, 4), as (1, 25): the
    same operations in the same order on the values the outcome reads, so the same bits
    (the learner's one episode per call, where the batched path's per-call overhead was
    most of the cost). tests/test_kinematic_rules.py checks that the two paths agree."""
    hand, angles = _hand(traj[:, :, :3])                  # the hand angle only for a grasp
    opened = traj[0, :, 3] >= 0.0
    # the first step that closes (open at the step before) within reach of a handle at rest
    t0 = -1
    closing = np.flatnonzero(opened[:-1] & ~opened[1:]) + 1
    if closing.size:
        h = hand[0].tolist()
        for t in closing.tolist():
            x, y = h[t]
            if any(math.sqrt((x - hx) * (x - hx) + (y - hy) * (y - hy)) <= P.GRASP_RADIUS
                   for hx, hy in _REST_HANDLE_ROWS):
                t0 = t
                break
    out = _REST_ROW.copy()
    row = out[0]
    samples = hand[0, _K]
    row[_SPAN["hand_x"]] = samples[:, 0]
    row[_SPAN["hand_y"]] = samples[:, 1]
    row[_SPAN["gripper"]] = np.where(opened[_K], 1.0, -1.0)
    if t0 >= 0:                       # a grasp: the rules from t0 on (sticks, ball, box)
        o = opened.tolist()                   # step 0 changes from 0 and closes nothing
        closing_at = [False] + [a and not b for a, b in zip(o, o[1:])]
        changed = [True] + [a != b for a, b in zip(o, o[1:])]
        rec, ball = _rules_one(h, wrap(angles[..., -1]), closing_at, changed, t0)
        mags = np.array([rec[k - t0] if k >= t0 else _REST_MAGNET_ROWS for k in _K])   # (3, 2, 2)
        for i, stick in enumerate(("stick1", "stick2")):
            row[_SPAN[f"{stick}_x"]] = mags[:, i, 0]
            row[_SPAN[f"{stick}_y"]] = mags[:, i, 1]
        box, dist = P.box_outcome(np.array([ball]))
        row[_BALL_BOX_DIST] = [ball[0], ball[1], box[0], dist[0]]
    return out


def outcome(hand, gripper, magnets, ball) -> np.ndarray:
    """The 25-value outcome (before clipping) from per-step records, in ``P.LAYOUT``."""
    L = P.LAYOUT
    k = list(L.sample_steps)
    points = {"hand": hand[:, k], "stick1": magnets[:, k, 0], "stick2": magnets[:, k, 1], "ball": ball}
    box, dist = P.box_outcome(ball)
    scalars = {"gripper": gripper[:, k], "box": box, "dist": dist}
    values = {}
    for name in L.sampled + L.final:
        point, axis = L.split(name)
        values[name] = scalars[name] if axis is None else points[point][..., axis]
    return L.assemble(values)


_REST_ROW = _rest_outcome()


class KinematicPlanarWorld(World):
    """envs.load("planar_tools_kinematic"); ``clip_commands=False`` is the variant
    "planar_tools_kinematic_unclipped" (joint commands are not clipped to [-1, 1]);
    ``dmp`` names the DMP parameter set (``hacob_mj.dmp.DMP_SETS``)."""

    def __init__(self, name: str = "planar_tools_kinematic", clip_commands: bool = True,
                 dmp: str = DEFAULT_DMP):
        self.spec = P.planar_spec(name, dmp)
        check_bounds(self.spec.motor_low, self.spec.motor_high, name)
        self.clip_commands = bool(clip_commands)
        self.dmp = dmp_set(dmp)

    def _trajectories(self, M: np.ndarray) -> np.ndarray:
        """The (n, 50, 4) commands of validated, clipped motor parameters M (n, 12)."""
        return checked_commands(M, clip=self.clip_commands, dmp=self.dmp)

    def _execute_one(self, m: np.ndarray) -> np.ndarray:
        return outcome_one(self._trajectories(m[None]))[0]

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:
        rec = simulate(self._trajectories(M))
        return outcome(rec["hand"], rec["gripper"], rec["magnets"], rec["ball"])

    def simulate_trajectory(self, traj: np.ndarray) -> dict[str, np.ndarray]:
        """Rules applied to hand-built command trajectories (n, 50, 4), for tests and plots
        (clipped to [-1, 1] unless this world does not clip)."""
        traj = np.asarray(traj, dtype=float)
        return simulate(np.clip(traj, -1.0, 1.0) if self.clip_commands else traj)
