"""The planar tool-use world of the paper as constants and a WorldSpec (docs/model.md#the-world).

Both planar worlds (MuJoCo and kinematic) share these numbers: the kinematic model uses
them as its rules, the MuJoCo task uses them only for the rule thresholds and the outcome
layout; its geometry comes from the MJCF.
"""
from __future__ import annotations

import math

import numpy as np

from ..dmp import DEFAULT_DMP, dmp_set
from .layout import PAPER_SAMPLE_STEPS, OutcomeLayout
from .spec import BehaviourRule, Space, TOOL_CHOICE, TOOL_EXPLORATION, TOOL_HIERARCHY, WorldSpec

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

# the 25 outcome values: hand x, y and gripper state, then each stick's magnet x, y, each
# at steps 15, 32 and 49 (0-based); then the ball's final x, y, its box and distance
LAYOUT = OutcomeLayout(
    sample_steps=PAPER_SAMPLE_STEPS,
    sampled=("hand_x", "hand_y", "gripper", "stick1_x", "stick1_y", "stick2_x", "stick2_y"),
    final=("ball_x", "ball_y", "box", "dist"),
    discrete=("gripper",),
)
SAMPLE_STEPS = LAYOUT.sample_steps
# the clipping bounds, also the goal-sampling bounds
BOUNDS = {"hand_x": (-1.0, 1.0), "hand_y": (-1.0, 1.0), "gripper": (-1.0, 1.0),
          "stick1_x": (-1.5, 1.5), "stick1_y": (0.0, 1.5), "stick2_x": (-1.5, 1.5), "stick2_y": (0.0, 1.5),
          "ball_x": (-2.0, 2.0), "ball_y": (-2.0, 2.0), "box": (0.0, 10.0), "dist": (0.0, DIST_CLIP)}
SENSORY_LOW = LAYOUT.vector({name: lo for name, (lo, _) in BOUNDS.items()})
SENSORY_HIGH = LAYOUT.vector({name: hi for name, (_, hi) in BOUNDS.items()})


def rest_magnet(stick: int) -> tuple[float, float]:
    length, hx, hy, angle = STICKS[stick]
    return hx + length * np.cos(np.pi * angle), hy + length * np.sin(np.pi * angle)


# The behaviour rule's stick rest values: each stick's magnet's rest x rounded to 2
# decimals, round(rest_magnet(i)[0], 2) (-1.1743 and 0.9621), as the authors' analysis
# used them (docs/model.md#measures, docs/authors-data.md); tests/test_layout.py checks
# them against rest_magnet. Written as the rounded literals the analysis compared with.
STICK_REST_X = (-1.17, 0.96)


def box_outcome(ball: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Box number (1-10, 0 if none; the first that contains the ball) and clipped distance
    to the nearest box centre, for ball positions of shape (n, 2). One position (the
    learner's one episode per call) takes a scalar path with the same operations in the
    same order, so the same bits, at a tenth of the cost."""
    if ball.shape[0] == 1:
        return _box_outcome_one(float(ball[0, 0]), float(ball[0, 1]))
    inside = ((ball[:, None, 0] >= BOXES[None, :, 0]) & (ball[:, None, 0] <= BOXES[None, :, 2])
              & (ball[:, None, 1] >= BOXES[None, :, 1]) & (ball[:, None, 1] <= BOXES[None, :, 3]))
    box = np.where(inside.any(axis=1), inside.argmax(axis=1) + 1, 0)
    dist = np.linalg.norm(ball[:, None, :] - BOX_CENTRES[None], axis=2).min(axis=1)
    return box.astype(float), np.minimum(DIST_CLIP, dist)


_BOX_ROWS = BOXES.tolist()
_CENTRE_ROWS = BOX_CENTRES.tolist()


def _box_outcome_one(x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
    box = next((i + 1 for i, (x0, y0, x1, y1) in enumerate(_BOX_ROWS) if x0 <= x <= x1 and y0 <= y <= y1), 0)
    dist = min(math.sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy)) for cx, cy in _CENTRE_ROWS)
    return np.array([float(box)]), np.array([min(DIST_CLIP, dist)])


def _space(name: str, sl: slice) -> Space:
    return Space(name, sl, SENSORY_LOW[sl].copy(), SENSORY_HIGH[sl].copy())


def planar_spec(name: str, dmp: str = DEFAULT_DMP) -> WorldSpec:
    L = LAYOUT
    spaces = {
        "hand": _space("hand", L.span("hand_x", "gripper")),
        "stick1": _space("stick1", L.span("stick1_x", "stick1_y")),
        "stick2": _space("stick2", L.span("stick2_x", "stick2_y")),
        "object": _space("object", L.span("ball_x", "ball_y")),
        "boxes": _space("boxes", L.span("box", "dist")),
    }
    behaviour = BehaviourRule(
        object=((L.index("ball_x"), BALL_REST[0]),),
        # docs/model.md#measures uses the rounded rest values (STICK_REST_X)
        stick=tuple((L.index(f"stick{i + 1}_x", -1), x) for i, x in enumerate(STICK_REST_X)),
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
        # final positions: (x index, y index) of each point's value at the end
        exploration={label: L.final_xy(point) for label, point in TOOL_EXPLORATION.items()},
        exploration_bounds=(-2.0, 2.0, -2.0, 2.0),
        box_index=L.index("box"),
        flat_spaces=("hand", "stick1"),   # the as-run F-RGB: outcome values 0-14
        layout=L,
        dmp=dmp_set(dmp).name,
    )
