"""The planar tool-use world of the paper as constants and a WorldSpec (DESIGN.md section 3).

Both planar worlds (MuJoCo and kinematic) share these numbers: the kinematic model uses
them as its rules, the MuJoCo task uses them only for the rule thresholds and the outcome
layout; its geometry comes from the MJCF.
"""
from __future__ import annotations

import numpy as np

from .spec import BehaviourRule, Space, TOOL_CHOICE, TOOL_HIERARCHY, WorldSpec

SEGMENTS = (0.5, 0.3, 0.2)
GRASP_RADIUS = 0.2
MAGNET_RADIUS = 0.1
STICKS = (  # (length, handle x, handle y, angle in units of pi)
    (0.6, -0.75, 0.25, 0.75),
    (0.3, 0.75, 0.25, 0.25),
)
BALL_REST = (0.0, 1.2)
BOX_SIZE = 0.2
BOXES = np.array([  # (xmin, ymin, xmax, ymax), box number = row + 1
    (-1.5, -0.1, -1.3, 0.1),
    (-1.2, 1.0, -1.0, 1.2),
    (-0.1, 1.3, 0.1, 1.5),
    (1.0, 1.0, 1.2, 1.2),
    (1.3, -0.1, 1.5, 0.1),
    (-1.0, -0.1, -0.8, 0.1),
    (-0.7, 0.5, -0.5, 0.7),
    (-0.1, 0.8, 0.1, 1.0),
    (0.5, 0.5, 0.7, 0.7),
    (0.8, -0.1, 1.0, 0.1),
])
BOX_CENTRES = 0.5 * (BOXES[:, :2] + BOXES[:, 2:])
DIST_CLIP = 0.3
SAMPLE_STEPS = (15, 32, 49)

SENSORY_LOW = np.array([-1.0] * 9 + [-1.5] * 3 + [0.0] * 3 + [-1.5] * 3 + [0.0] * 3
                       + [-2.0, -2.0, 0.0, 0.0])
SENSORY_HIGH = np.array([1.0] * 9 + [1.5] * 3 + [1.5] * 3 + [1.5] * 3 + [1.5] * 3
                        + [2.0, 2.0, 10.0, DIST_CLIP])


def rest_magnet(stick: int) -> tuple[float, float]:
    length, hx, hy, angle = STICKS[stick]
    return hx + length * np.cos(np.pi * angle), hy + length * np.sin(np.pi * angle)


def box_outcome(ball: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Box number (1-10, 0 if none; the first that contains the ball) and clipped distance
    to the nearest box centre, for ball positions of shape (n, 2)."""
    inside = ((ball[:, None, 0] >= BOXES[None, :, 0]) & (ball[:, None, 0] <= BOXES[None, :, 2])
              & (ball[:, None, 1] >= BOXES[None, :, 1]) & (ball[:, None, 1] <= BOXES[None, :, 3]))
    box = np.where(inside.any(axis=1), inside.argmax(axis=1) + 1, 0)
    dist = np.linalg.norm(ball[:, None, :] - BOX_CENTRES[None], axis=2).min(axis=1)
    return box.astype(float), np.minimum(DIST_CLIP, dist)


def _space(name: str, sl: slice) -> Space:
    return Space(name, sl, SENSORY_LOW[sl].copy(), SENSORY_HIGH[sl].copy())


def planar_spec(name: str) -> WorldSpec:
    spaces = {
        "hand": _space("hand", slice(0, 9)),
        "stick1": _space("stick1", slice(9, 15)),
        "stick2": _space("stick2", slice(15, 21)),
        "object": _space("object", slice(21, 23)),
        "boxes": _space("boxes", slice(23, 25)),
    }
    behaviour = BehaviourRule(
        object=((21, BALL_REST[0]),),
        # DESIGN.md section 6 uses the rounded rest values -1.17 and 0.96
        stick=((11, -1.17), (17, 0.96)),
    )
    return WorldSpec(
        name=name,
        motor_dim=12,
        motor_low=-np.ones(12),
        motor_high=np.ones(12),
        sensory_low=SENSORY_LOW.copy(),
        sensory_high=SENSORY_HIGH.copy(),
        spaces=spaces,
        hierarchy=TOOL_HIERARCHY,
        tool_choice=dict(TOOL_CHOICE),
        behaviour=behaviour,
        exploration={"hand": (2, 5), "stick_1": (11, 14), "stick_2": (17, 20), "object": (21, 22)},
        exploration_bounds=(-2.0, 2.0, -2.0, 2.0),
        box_index=23,
        flat_spaces=("hand", "stick1"),   # the as-run F-RGB: outcome values 0-14
    )
