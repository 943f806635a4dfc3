"""The 3-D tool-use world as constants and a WorldSpec: ``envs.spec("arm3d_tools")``.

The same experiment as the paper's planar world, on a table: an arm with a rotating base
(yaw) and three pitch joints plus a two-finger gripper, a long and a short stick lying on
the table on either side of the arm, a ball out of the hand's reach but within reach of
either stick, ten boxes on the table. As in 2D, where the ball lies on the arm's rest
axis 1.2 from its base, the ball hangs on the rest axis 1.2 above the shoulder (like an
infant's crib mobile); it can be brought down into the boxes. The rules are those of
docs/model.md#the-world with 3-D distances: a stick is grasped when the gripper closes within
``GRASP_RADIUS`` of its handle and follows the hand, aligned with the last segment; the
ball sticks to the first magnet that comes within ``MAGNET_RADIUS``. Lengths are in world units, z is up, the table top is z = 0.

The MJCF (``models/arm3d_tools.xml``) holds the geometry; these numbers are its rest
values (tests check that the two agree), the rule thresholds and the outcome layout, so
that the measures can read a trial without loading MuJoCo. The placements and the grasp
radius were chosen by measurement (docs/arm3d.md): random motor babbling grasps each
stick in about 2 episodes per thousand and moves the ball in about one per ten thousand.
"""
from __future__ import annotations

import numpy as np

from ..dmp import DEFAULT_DMP, dmp_set
from .layout import PAPER_SAMPLE_STEPS, OutcomeLayout
from .spec import BehaviourRule, Space, TOOL_CHOICE, TOOL_EXPLORATION, TOOL_HIERARCHY, WorldSpec

N_JOINTS = 4                     # yaw, then three pitch joints
N_DMPS = N_JOINTS + 1            # + the gripper
MOTOR_DIM = 3 * N_DMPS           # 2 weights + 1 goal per DMP
SEGMENTS = (0.5, 0.3, 0.2)
SHOULDER_HEIGHT = 0.2            # the first pitch joint, on a column over the base
# 0.3, not 2D's 0.2: a grasp happens at one closing step, and a 0.3 ball (volume 0.11)
# holds about as much of the reachable space as 2D's 0.2 disc (area 0.13) does in the plane
GRASP_RADIUS = 0.3
MAGNET_RADIUS = 0.1
STICK_RADIUS = 0.015             # sticks lie on the table: their axis at z = STICK_RADIUS
BALL_RADIUS = 0.05
STICKS = (  # (length, handle x, handle y, direction in the table plane in units of pi)
    (0.6, -0.8, 0.0, 0.75),
    (0.3, 0.8, 0.0, 0.25),
)
BALL_REST = (0.0, 0.0, SHOULDER_HEIGHT + 1.2)
BOX_SIZE = 0.2                   # boxes: 0.2 x 0.2 footprints, 0.2 high, on the table
BOX_HEIGHT = 0.2
# box centres on the table: (+-0.7, +-0.7), and 0.6, 1.0, 1.4 along +-y (the sticks lie
# along x)
_BOX_XY = np.array([(-0.7, 0.7), (0.0, 0.6), (0.0, 1.0), (0.0, 1.4), (0.7, 0.7),
                    (0.7, -0.7), (0.0, -0.6), (0.0, -1.0), (0.0, -1.4), (-0.7, -0.7)])
BOXES = np.hstack([_BOX_XY - BOX_SIZE / 2, _BOX_XY + BOX_SIZE / 2])   # (xmin, ymin, xmax, ymax)
BOX_CENTRES = np.column_stack([0.5 * (BOXES[:, :2] + BOXES[:, 2:]), np.full(len(BOXES), 0.5 * BOX_HEIGHT)])
DIST_CLIP = 0.3
TABLE = (-2.0, 2.0, -2.0, 2.0)   # the table top (xmin, xmax, ymin, ymax): the exploration grid

REACH = sum(SEGMENTS)            # the hand is within REACH of the shoulder


def stick_z() -> float:
    return STICK_RADIUS


def rest_handle(stick: int) -> np.ndarray:
    _, hx, hy, _ = STICKS[stick]
    return np.array([hx, hy, stick_z()])


def rest_magnet(stick: int) -> np.ndarray:
    length, hx, hy, angle = STICKS[stick]
    a = np.pi * angle
    return np.array([hx + length * np.cos(a), hy + length * np.sin(a), stick_z()])


def box_outcome(ball: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Box number (1-10, 0 if none: the first box whose volume holds the ball centre) and
    the distance to the nearest box centre clipped to DIST_CLIP, for balls (n, 3)."""
    ball = np.asarray(ball, dtype=float)
    if ball.ndim != 2 or ball.shape[1] != 3:
        raise ValueError(f"box_outcome takes ball positions of shape (n, 3); got {ball.shape}")
    x, y, z = ball[:, None, 0], ball[:, None, 1], ball[:, None, 2]
    inside = ((x >= BOXES[None, :, 0]) & (x <= BOXES[None, :, 2])
              & (y >= BOXES[None, :, 1]) & (y <= BOXES[None, :, 3])
              & (z >= 0.0) & (z <= BOX_HEIGHT))
    box = np.where(inside.any(axis=1), inside.argmax(axis=1) + 1, 0)
    dist = np.linalg.norm(ball[:, None, :] - BOX_CENTRES[None], axis=2).min(axis=1)
    return box.astype(float), np.minimum(DIST_CLIP, dist)


# ------------------------------------------------------------------ outcome layout
# each channel's 3 samples, channel by channel, as in 2D, then the ball, box and distance
LAYOUT = OutcomeLayout(
    sample_steps=PAPER_SAMPLE_STEPS,
    sampled=("hand_x", "hand_y", "hand_z", "gripper", "stick1_x", "stick1_y", "stick1_z",
             "stick2_x", "stick2_y", "stick2_z"),
    final=("ball_x", "ball_y", "ball_z", "box", "dist"),
    discrete=("gripper",),
)
HAND = LAYOUT.span("hand_x", "gripper")
STICK1 = LAYOUT.span("stick1_x", "stick1_z")
STICK2 = LAYOUT.span("stick2_x", "stick2_z")
OBJECT = LAYOUT.span("ball_x", "ball_z")
BOXES_SPACE = LAYOUT.span("box", "dist")
SENSORY_DIM = LAYOUT.dim


def _bounds() -> tuple[np.ndarray, np.ndarray]:
    """The clipping and goal-sampling bounds: tight boxes around what can be reached.

    The hand is within REACH of the shoulder; a held stick's magnet within REACH + its
    length; the ball only moves on a magnet, so within REACH + the long stick's length.
    The magnets' and the ball's heights start at the table top (as 2D's stick y starts at
    0): a position the arm takes through the table (there are no contacts) is clipped to
    it."""
    h = SHOULDER_HEIGHT
    bounds = {}

    def around(point: str, r: float, floor: float | None = None):
        bounds.update({f"{point}_x": (-r, r), f"{point}_y": (-r, r),
                       f"{point}_z": (h - r if floor is None else floor, h + r)})

    around("hand", REACH)
    bounds["gripper"] = (-1.0, 1.0)
    for i, (length, *_) in enumerate(STICKS):
        around(f"stick{i + 1}", REACH + length, floor=0.0)
    around("ball", REACH + max(s[0] for s in STICKS), floor=0.0)
    bounds["box"] = (0.0, float(len(BOXES)))
    bounds["dist"] = (0.0, DIST_CLIP)
    return (LAYOUT.vector({name: lo for name, (lo, _) in bounds.items()}),
            LAYOUT.vector({name: hi for name, (_, hi) in bounds.items()}))


SENSORY_LOW, SENSORY_HIGH = _bounds()


def _space(name: str, sl: slice) -> Space:
    return Space(name, sl, SENSORY_LOW[sl].copy(), SENSORY_HIGH[sl].copy())


def arm3d_spec(name: str = "arm3d_tools", dmp: str = DEFAULT_DMP) -> WorldSpec:
    spaces = {
        "hand": _space("hand", HAND),
        "stick1": _space("stick1", STICK1),
        "stick2": _space("stick2", STICK2),
        "object": _space("object", OBJECT),
        "boxes": _space("boxes", BOXES_SPACE),
    }
    ball = np.asarray(BALL_REST)
    m1, m2 = rest_magnet(0), rest_magnet(1)
    behaviour = BehaviourRule(
        object=tuple((LAYOUT.index(f"ball_{axis}"), float(ball[c])) for c, axis in enumerate("xyz")),
        stick=tuple((LAYOUT.last(f"stick{i + 1}_{axis}"), float(rest[c]))
                    for i, rest in enumerate((m1, m2)) for c, axis in enumerate("xyz")),
    )
    return WorldSpec(
        name=name,
        motor_dim=MOTOR_DIM,
        motor_low=-np.ones(MOTOR_DIM),
        motor_high=np.ones(MOTOR_DIM),
        sensory_low=SENSORY_LOW.copy(),
        sensory_high=SENSORY_HIGH.copy(),
        spaces=spaces,
        hierarchy=TOOL_HIERARCHY,
        tool_choice=dict(TOOL_CHOICE),
        behaviour=behaviour,
        # final positions in the table plane (x, y), on a 100 x 100 grid over the table
        exploration={label: LAYOUT.final_xy(point) for label, point in TOOL_EXPLORATION.items()},
        exploration_bounds=TABLE,
        box_index=LAYOUT.index("box"),
        flat_spaces=("hand", "stick1"),   # as the 2D world (the authors' F-RGB)
        layout=LAYOUT,
        dmp=dmp_set(dmp).name,
    )
