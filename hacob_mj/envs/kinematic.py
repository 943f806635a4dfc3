"""The exact kinematic model of the planar world: the paper's own rules, one episode at a time.

It is the fidelity oracle of the MuJoCo world and a fast back end. The rules of
docs/model.md#the-world are written once, as plain Python over one episode (``_episode``),
and compiled ahead of time (hacob_mj/compiled.py): the learner's one episode per call and
the batch (a loop over the same function) run the same code; the kernels read no constant
of another module (the geometry and the outcome's slots are arguments). tests/test_kinematic_rules.py checks it against a
vectorised numpy restatement of the rules, bit for bit.

Bits: the cosines and sines come from numpy (which may use its own vectorised routines,
not the C library's, so a compiled ``cos`` could differ in the last bit); the compiled
code does only additions, multiplications, comparisons, ``%`` and ``sqrt``, which IEEE
arithmetic fixes exactly, in the order the numpy definitions use them (numba does not fuse
a multiply and an add unless asked to).
"""
from __future__ import annotations

import numpy as np

from ..compiled import kernel, kernels
from ..dmp import DEFAULT_DMP, N_STEPS, check_bounds, checked_commands, clip_value, dmp_set, rollout_into
from . import planar_spec as P
from .base import World
from .spec import WorldSpec


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles in units of pi to [-1, 1)."""
    return (angle + 1.0) % 2.0 - 1.0


def geometry() -> np.ndarray:
    """Every number the rules read, from planar_spec.py now, in one float64 vector (offsets
    ``_G_*``): the compiled rules take it as an argument, so that an edit of planar_spec.py
    cannot meet a stale compiled copy of its values."""
    handles = [[s[1], s[2]] for s in P.STICKS]
    magnets = [P.rest_magnet(i) for i in range(len(P.STICKS))]
    parts = [P.SEGMENTS, [P.GRASP_RADIUS, P.MAGNET_RADIUS, P.DIST_CLIP],
             [s[0] for s in P.STICKS], handles, magnets, P.BALL_REST,
             P.BOXES.ravel(), P.BOX_CENTRES.ravel()]
    return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts])


# offsets into the geometry vector
_G_SEG, _G_RADII, _G_LEN, _G_HANDLE, _G_MAGNET, _G_BALL, _G_BOXES = 0, 3, 6, 8, 12, 16, 18
GEOMETRY = geometry()
assert GEOMETRY.shape == (_G_BOXES + 6 * len(P.BOXES),) and len(P.STICKS) == 2   # then 4 bounds + a centre per box


def _slots() -> np.ndarray:
    """Where the compiled assembler writes each value in the outcome (``P.LAYOUT``): the
    sample steps, then the first index of each sampled channel in the order it fills them,
    then the final values'."""
    L = P.LAYOUT
    sampled = ("hand_x", "hand_y", "gripper", "stick1_x", "stick1_y", "stick2_x", "stick2_y")
    final = ("ball_x", "ball_y", "box", "dist")
    assert set(L.sampled) == set(sampled) and set(L.final) == set(final)
    return np.array(list(L.sample_steps) + [L.index(n, 0) for n in sampled] + [L.index(n) for n in final],
                    dtype=np.int64)


SLOTS = _slots()


@kernel
def _radians_one(q: np.ndarray, rad: np.ndarray) -> None:
    """pi times the absolute angles of the three segments (the joint commands' running sum
    plus 0.5, as ``0.5 + np.cumsum(q)``) in rad[:, :3], and pi times the hand angle wrapped
    to [-1, 1) in rad[:, 3]: the arguments of the cosines and sines, for the joint commands
    q[:, :3] of one episode (steps, >= 3)."""
    for t in range(q.shape[0]):
        a = q[t, 0]
        rad[t, 0] = np.pi * (0.5 + a)
        a = a + q[t, 1]
        rad[t, 1] = np.pi * (0.5 + a)
        a = 0.5 + (a + q[t, 2])
        rad[t, 2] = np.pi * a
        rad[t, 3] = np.pi * ((a + 1.0) % 2.0 - 1.0)


@kernel("void(f8[:, :, :], f8[:, :, :])")
def _radians(q: np.ndarray, rad: np.ndarray) -> None:
    """``_radians_one`` of each episode: q (n, steps, >= 3), rad (n, steps, 4)."""
    for i in range(q.shape[0]):
        _radians_one(q[i], rad[i])


@kernel("void(f8[:, :], f8[:, :], f8[:], f8[:, :])")
def _hand(cos: np.ndarray, sin: np.ndarray, geo: np.ndarray, hand: np.ndarray) -> None:
    """The hand (n, 2) from the cosines and sines of ``_radians`` (n, 4): the segments
    summed in joint order, (l0 c0 + l1 c1) + l2 c2, as numpy's sum over three adds them."""
    l0, l1, l2 = geo[_G_SEG], geo[_G_SEG + 1], geo[_G_SEG + 2]
    for t in range(cos.shape[0]):
        hand[t, 0] = l0 * cos[t, 0] + l1 * cos[t, 1] + l2 * cos[t, 2]
        hand[t, 1] = l0 * sin[t, 0] + l1 * sin[t, 1] + l2 * sin[t, 2]


@kernel
def _episode(grip: np.ndarray, cos: np.ndarray, sin: np.ndarray, geo: np.ndarray, slots: np.ndarray,
             hand: np.ndarray, mags: np.ndarray, row: np.ndarray) -> None:
    """The rules of docs/model.md#the-world over one episode, and its outcome.

    In: the gripper commands ``grip`` (50,), and the cosines and sines of ``_radians``
    (50, 4). Out: the hand per step ``hand`` (50, 2), the sticks' magnets per step ``mags``
    (50, 2, 2) [step, stick, xy], and the outcome ``row`` (25,) before clipping, whose
    values 18-19 (``slots``) are the final ball.
    """
    n_steps = grip.shape[0]
    r_grasp, r_magnet, dist_clip = geo[_G_RADII], geo[_G_RADII + 1], geo[_G_RADII + 2]
    _hand(cos, sin, geo, hand)
    length = np.empty(2)
    hx = np.empty(2)
    hy = np.empty(2)
    mx = np.empty(2)
    my = np.empty(2)
    held = np.zeros(2, dtype=np.bool_)
    for i in range(2):                # the sticks at rest
        length[i] = geo[_G_LEN + i]
        hx[i], hy[i] = geo[_G_HANDLE + 2 * i], geo[_G_HANDLE + 2 * i + 1]
        mx[i], my[i] = geo[_G_MAGNET + 2 * i], geo[_G_MAGNET + 2 * i + 1]
    bx, by = geo[_G_BALL], geo[_G_BALL + 1]
    # nothing but the arm moves before the first step that closes the gripper (open, the
    # command >= 0, at the step before) within reach of a handle at rest: t0
    t0 = n_steps
    for t in range(1, n_steps):
        if grip[t - 1] >= 0.0 and grip[t] < 0.0:
            for i in range(2):
                dx, dy = hand[t, 0] - hx[i], hand[t, 1] - hy[i]
                if np.sqrt(dx * dx + dy * dy) <= r_grasp:
                    t0 = t
            if t0 < n_steps:
                break
    for t in range(t0):
        for i in range(2):
            mags[t, i, 0], mags[t, i, 1] = mx[i], my[i]
    caught = -1
    for t in range(t0, n_steps):
        x, y = hand[t, 0], hand[t, 1]
        opened = grip[t] >= 0.0
        was_open = grip[t - 1] >= 0.0
        if opened != was_open:        # release first: let go at a change of the gripper state
            held[:] = False
        for i in range(2):
            if was_open and not opened and not held[i]:      # a grasp at a closing step
                dx, dy = hx[i] - x, hy[i] - y
                held[i] = np.sqrt(dx * dx + dy * dy) <= r_grasp
            if held[i]:               # a held stick follows the hand's position and angle
                hx[i], hy[i] = x, y
                mx[i], my[i] = x + length[i] * cos[t, 3], y + length[i] * sin[t, 3]
            mags[t, i, 0], mags[t, i, 1] = mx[i], my[i]
        if caught < 0:
            # stick 1 is checked before stick 2; a stick not held has not moved since its
            # last check (at t0 all are checked), which found it out of reach of the ball
            # (still at rest), so only the held ones can catch it
            for i in range(2):
                if held[i] or t == t0:
                    dx, dy = mx[i] - bx, my[i] - by
                    if np.sqrt(dx * dx + dy * dy) <= r_magnet:
                        caught = i
                        break
        if caught >= 0:               # a caught ball stays on its magnet
            bx, by = mx[caught], my[caught]
    # the outcome: hand x, y, gripper, the magnets at the sample steps; the final ball, its
    # box (the first that contains it, 1-10; 0 if none) and the clipped distance to the
    # nearest box centre
    n_k = slots.shape[0] - 11                          # the sample steps, before 7 + 4 slots
    for j in range(n_k):
        t = slots[j]
        row[slots[n_k] + j] = hand[t, 0]
        row[slots[n_k + 1] + j] = hand[t, 1]
        row[slots[n_k + 2] + j] = 1.0 if grip[t] >= 0.0 else -1.0
        for i in range(2):
            row[slots[n_k + 3 + 2 * i] + j] = mags[t, i, 0]
            row[slots[n_k + 4 + 2 * i] + j] = mags[t, i, 1]
    f = n_k + 7
    row[slots[f]], row[slots[f + 1]] = bx, by
    box = 0
    dist = np.inf
    n_boxes = (geo.shape[0] - _G_BOXES) // 6           # 4 bounds and a centre per box
    centres = _G_BOXES + 4 * n_boxes
    for b in range(n_boxes):
        x0, y0 = geo[_G_BOXES + 4 * b], geo[_G_BOXES + 4 * b + 1]
        x1, y1 = geo[_G_BOXES + 4 * b + 2], geo[_G_BOXES + 4 * b + 3]
        if box == 0 and x0 <= bx <= x1 and y0 <= by <= y1:
            box = b + 1
        dx, dy = bx - geo[centres + 2 * b], by - geo[centres + 2 * b + 1]
        dist = min(dist, np.sqrt(dx * dx + dy * dy))
    row[slots[f + 2]] = float(box)
    row[slots[f + 3]] = min(dist_clip, dist)


@kernel("void(f8[:, :], f8[:, :, :], f8[:, :, :], f8[:], i8[:], f8[:, :, :], f8[:, :, :, :], f8[:, :])")
def _episodes(grip, cos, sin, geo, slots, hand, mags, rows) -> None:
    """``_episode`` of each episode of a batch (arrays with a leading episode axis)."""
    for i in range(grip.shape[0]):
        _episode(grip[i], cos[i], sin[i], geo, slots, hand[i], mags[i], rows[i])


@kernel("b1(f8[:], f8[:], f8[:], f8[:, :], b1, b1, f8[:, :], f8[:])")
def _prepare_one(m, low, high, response, scaled, clip, rad, grip) -> bool:
    """One episode's inputs to ``_episode``: the motor parameters m clipped to [low, high],
    rolled out (``dmp.rollout_into``), the gripper commands into ``grip`` (50,) and the
    arguments of the trigonometry into ``rad`` (50, 4) (``_radians``). False, and nothing
    done, if m is not finite."""
    params = np.empty((1, m.shape[0]))
    for j in range(m.shape[0]):
        if not np.isfinite(m[j]):
            return False
        params[0, j] = clip_value(m[j], low[j], high[j])
    traj = np.empty((1, rad.shape[0], 4))
    rollout_into(params, 4, response, scaled, clip, traj)
    _radians_one(traj[0], rad)
    grip[:] = traj[0, :, 3]
    return True


@kernel("void(f8[:], f8[:, :], f8[:, :], f8[:], i8[:], f8[:], f8[:], f8[:])")
def _episode_clipped(grip, cos, sin, geo, slots, low, high, row) -> None:
    """``_episode``'s outcome, clipped to [low, high] as ``np.clip`` does (``World.execute``)."""
    n = grip.shape[0]
    _episode(grip, cos, sin, geo, slots, np.empty((n, 2)), np.empty((n, 2, 2)), row)
    for j in range(row.shape[0]):
        row[j] = clip_value(row[j], low[j], high[j])


def _trig(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cosines and sines of ``_radians`` of joint commands q (n, 50, 3), from numpy."""
    rad = np.empty(q.shape[:-1] + (4,))
    kernels(__name__)._radians(q, rad)
    return np.cos(rad), np.sin(rad)


def run_rules(traj: np.ndarray, geo: np.ndarray = GEOMETRY) -> dict[str, np.ndarray]:
    """The rules over command trajectories (n, 50, 4) (already clipped, or not, as the world
    does): per-step hand (n, 50, 2), gripper state (n, 50; +1 open, -1 closed), magnets
    (n, 50, 2, 2) [step, stick, xy], the final ball (n, 2) and the outcome before clipping
    (n, 25). ``geo``: the numbers of ``geometry()``."""
    traj = np.ascontiguousarray(traj, dtype=float)
    if traj.ndim != 3 or traj.shape[1:] != (N_STEPS, 4):
        raise ValueError(f"the rules take command trajectories of shape (n, {N_STEPS}, 4); got {traj.shape}")
    n = traj.shape[0]
    cos, sin = _trig(traj[:, :, :3])
    hand = np.empty((n, N_STEPS, 2))
    mags = np.empty((n, N_STEPS, 2, 2))
    rows = np.empty((n, P.LAYOUT.dim))
    grip = np.ascontiguousarray(traj[:, :, 3])
    kernels(__name__)._episodes(grip, cos, sin, geo, SLOTS, hand, mags, rows)
    ball = rows[:, [P.LAYOUT.index("ball_x"), P.LAYOUT.index("ball_y")]]
    return {"hand": hand, "gripper": np.where(grip >= 0.0, 1.0, -1.0), "magnets": mags, "ball": ball,
            "outcome": rows}


def arm_kinematics(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hand position (..., 2) and hand angle (..., in units of pi, in [-1, 1)) for joint
    commands q (..., 3): the rules' hand, and the angle's definition."""
    q = np.asarray(q, dtype=float)
    cos, sin = _trig(np.ascontiguousarray(q.reshape(1, -1, 3)))
    hand = np.empty((cos.shape[1], 2))
    kernels(__name__)._hand(cos[0], sin[0], GEOMETRY, hand)
    return hand.reshape(q.shape[:-1] + (2,)), wrap(0.5 + np.add.accumulate(q, axis=-1)[..., -1])


def simulate(traj: np.ndarray) -> dict[str, np.ndarray]:
    """The rules' per-step records of command trajectories (n, 50, 4): hand, gripper,
    magnets and the final ball (``run_rules`` without the outcome)."""
    rec = run_rules(traj)
    del rec["outcome"]
    return rec


class KinematicPlanarWorld(World):
    """envs.load("planar_tools_kinematic"); ``clip_commands=False`` is the variant
    "planar_tools_kinematic_unclipped" (joint commands are not clipped to [-1, 1]);
    ``dmp`` names the DMP parameter set (``hacob_mj.dmp.DMP_SETS``). ``spec``, when given,
    is the world's spec instead of ``planar_spec(name, dmp)`` (its registry entry's, which
    names the world and its set); the compiled rules write the planar layout, so it must
    have that layout."""

    def __init__(self, name: str = "planar_tools_kinematic", clip_commands: bool = True,
                 dmp: str = DEFAULT_DMP, spec: WorldSpec | None = None):
        self.spec = spec if spec is not None else P.planar_spec(name, dmp)
        if self.spec.layout != P.LAYOUT:
            raise ValueError(f"world {self.spec.name!r}: the kinematic rules write the planar outcome layout "
                             "(planar_spec.LAYOUT); its spec has another")
        check_bounds(self.spec.motor_low, self.spec.motor_high, self.spec.name)
        self.clip_commands = bool(clip_commands)
        self.dmp = dmp_set(dmp if spec is None else spec.dmp or DEFAULT_DMP)   # dmp: a set's name or a DmpSet

    def _trajectories(self, M: np.ndarray) -> np.ndarray:
        """The (n, 50, 4) commands of validated, clipped motor parameters M (n, 12)."""
        return checked_commands(M, clip=self.clip_commands, dmp=self.dmp)

    def execute(self, m) -> np.ndarray:
        """``World.execute`` (its checks, clips and errors), compiled: the learner's one
        episode per iteration."""
        x = np.asarray(m, dtype=float)
        if x.shape == (self.motor_dim,):
            spec, rad, grip = self.spec, np.empty((N_STEPS, 4)), np.empty(N_STEPS)
            k = kernels(__name__)
            if k._prepare_one(x, spec.motor_low, spec.motor_high, self.dmp.response, self.dmp.scaled,
                            self.clip_commands, rad, grip):
                row = np.empty(spec.sensory_dim)
                k._episode_clipped(grip, np.cos(rad), np.sin(rad), GEOMETRY, SLOTS, spec.sensory_low,
                                 spec.sensory_high, row)
                return row
        return super().execute(m)                  # says what is wrong with m

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:
        return run_rules(self._trajectories(M))["outcome"]

    def simulate_trajectory(self, traj: np.ndarray) -> dict[str, np.ndarray]:
        """Rules applied to hand-built command trajectories (n, 50, 4), for tests and plots
        (clipped to [-1, 1] unless this world does not clip)."""
        traj = np.asarray(traj, dtype=float)
        return simulate(np.clip(traj, -1.0, 1.0) if self.clip_commands else traj)
