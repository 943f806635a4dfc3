"""The planar world's rules restated as vectorised numpy over a batch of episodes: the
reference the compiled rules (hacob_mj.envs.kinematic) must equal bit for bit.

This is the code the kinematic world ran before its rules were compiled (every trial
file of the committed studies came from it); it stays here, outside the library, as the
readable statement the tests hold the library's one implementation to.
"""
import numpy as np

from hacob_mj.dmp import N_STEPS
from hacob_mj.envs import planar_spec as P

_LENGTHS = tuple(float(s) for s in P.SEGMENTS)
REST_HANDLE = np.array([[s[1], s[2]] for s in P.STICKS])
REST_MAGNET = np.array([P.rest_magnet(i) for i in range(len(P.STICKS))])
BALL_REST = np.asarray(P.BALL_REST, dtype=float)


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles in units of pi to [-1, 1)."""
    return (angle + 1.0) % 2.0 - 1.0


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
        mags, ball[active] = _step_rules(hand[active], hand_angle[active], closing[active],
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
