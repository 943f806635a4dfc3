"""The exact kinematic model of the planar world: the paper's own rules, vectorised.

It is the fidelity oracle of the MuJoCo world and a fast back end. Every rule of
DESIGN.md section 3 is applied per step, over a batch of independent episodes at once.
"""
from __future__ import annotations

import numpy as np

from ..dmp import N_STEPS, rollout
from . import planar_spec as P
from .base import World


def wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap angles in units of pi to [-1, 1)."""
    return (angle + 1.0) % 2.0 - 1.0


def arm_kinematics(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hand position (..., 2) and hand angle (...,) for joint commands q (..., 3)."""
    angles = 0.5 + np.cumsum(q, axis=-1)
    rad = np.pi * angles
    lengths = np.asarray(P.SEGMENTS)
    hand = np.stack([(lengths * np.cos(rad)).sum(-1), (lengths * np.sin(rad)).sum(-1)], -1)
    return hand, wrap(angles[..., -1])


def gripper_state(g: np.ndarray) -> np.ndarray:
    """+1 open (g >= 0), -1 closed."""
    return np.where(g >= 0.0, 1.0, -1.0)


def simulate(traj: np.ndarray) -> dict[str, np.ndarray]:
    """Apply the rules of section 3 to clipped command trajectories (n, 50, 4).

    Returns per-step arrays: hand (n, 50, 2), gripper (n, 50), magnets (n, 50, 2, 2)
    [step, stick, xy], and the final ball position (n, 2).
    """
    n = traj.shape[0]
    hand, hand_angle = arm_kinematics(traj[:, :, :3])
    grip = gripper_state(traj[:, :, 3])
    prev_grip = np.concatenate([np.zeros((n, 1)), grip[:, :-1]], axis=1)
    closing = (prev_grip == 1.0) & (grip == -1.0)
    changed = grip != prev_grip

    lengths = np.array([s[0] for s in P.STICKS])
    handle = np.tile(np.array([[s[1], s[2]] for s in P.STICKS]), (n, 1, 1))   # (n, 2, 2)
    angle = np.tile(np.array([s[3] for s in P.STICKS]), (n, 1))              # (n, 2)
    held = np.zeros((n, 2), dtype=bool)
    ball = np.tile(np.asarray(P.BALL_REST, dtype=float), (n, 1))
    caught_by = np.full(n, -1)
    magnets = np.empty((n, N_STEPS, 2, 2))
    rows = np.arange(n)

    for t in range(N_STEPS):
        h = hand[:, t]
        # release first: a held stick is let go at the first change of the gripper state
        held &= ~changed[:, t, None]
        near = np.linalg.norm(handle - h[:, None, :], axis=2) <= P.GRASP_RADIUS
        held |= closing[:, t, None] & near
        handle = np.where(held[:, :, None], h[:, None, :], handle)
        angle = np.where(held, hand_angle[:, t, None], angle)
        rad = np.pi * angle
        mag = handle + lengths[None, :, None] * np.stack([np.cos(rad), np.sin(rad)], -1)
        magnets[:, t] = mag
        free = caught_by < 0
        if free.any():
            d = np.linalg.norm(mag - ball[:, None, :], axis=2) <= P.MAGNET_RADIUS
            # stick 1 is checked before stick 2
            newly = free & d.any(axis=1)
            caught_by = np.where(newly, np.where(d[:, 0], 0, 1), caught_by)
        on = caught_by >= 0
        ball = np.where(on[:, None], mag[rows, np.maximum(caught_by, 0)], ball)
    return {"hand": hand, "gripper": grip, "magnets": magnets, "ball": ball}


def outcome(hand, gripper, magnets, ball) -> np.ndarray:
    """The 25-value outcome (before clipping) from per-step records, DESIGN.md layout."""
    k = list(P.SAMPLE_STEPS)
    box, dist = P.box_outcome(ball)
    return np.concatenate([
        hand[:, k, 0], hand[:, k, 1], gripper[:, k],
        magnets[:, k, 0, 0], magnets[:, k, 0, 1],
        magnets[:, k, 1, 0], magnets[:, k, 1, 1],
        ball, box[:, None], dist[:, None],
    ], axis=1)


class KinematicPlanarWorld(World):
    """envs.load("planar_tools_kinematic")."""

    def __init__(self, name: str = "planar_tools_kinematic"):
        self.spec = P.planar_spec(name)

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:
        traj = np.clip(rollout(M), -1.0, 1.0)
        rec = simulate(traj)
        return outcome(rec["hand"], rec["gripper"], rec["magnets"], rec["ball"])

    def simulate_trajectory(self, traj: np.ndarray) -> dict[str, np.ndarray]:
        """Rules applied to hand-built command trajectories (n, 50, 4), for tests and plots."""
        return simulate(np.clip(np.asarray(traj, dtype=float), -1.0, 1.0))
