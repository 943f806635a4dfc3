"""A MuJoCo world's outcome read from its live simulation, in the order of its spec's
``OutcomeLayout`` (docs/model.md#outcome, docs/model.md#the-mujoco-world).

The one assembler of the episode runner (``MujocoToolWorld``: a whole episode, its
outcomes in batches) and of the dm_control task (``ToolTask``: the outcome so far, at
every step), so that the two cannot write an outcome differently.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .layout import OutcomeLayout
from .mujoco_rules import ToolRules

# box number and distance to the nearest box centre, of ball positions (n, d) (the spec's)
BoxOutcome = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
BOX_CHANNELS = ("box", "dist")


class OutcomeReader:
    """Writes a layout's outcome values from the simulation that ``rules`` run on.

    A channel ``<point>_<x|y|z>`` is that coordinate of one of the rules' read-out points
    (``ToolRules.points``: ``hand`` the gripper site, ``stickN`` stick N's magnet site,
    ``ball`` the ball body), ``gripper`` the rules' gripper state; final ``box`` and
    ``dist`` are ``box_outcome`` of the ball's final coordinates. Everything else is
    refused here, when the world or task is built.

    The positions are read through flat views of MjData's arrays by index arrays worked
    out once: ``sample`` (once per sample step) and ``final`` are in the episode runner's
    fast path."""

    def __init__(self, rules: ToolRules, layout: OutcomeLayout, box_outcome: BoxOutcome | None, world: str):
        self.rules, self.layout = rules, layout
        data = rules.data
        flat = {"site_xpos": data.site_xpos.reshape(-1), "xpos": data.xpos.reshape(-1)}
        if not all(np.shares_memory(v, getattr(data, f)) for f, v in flat.items()):
            raise RuntimeError("MjData's position arrays are not contiguous: the outcome would be read from copies")

        def coordinate(name: str) -> tuple[str, int] | None:
            """(MjData array, flat index) of a point's coordinate channel, else None."""
            point, axis = OutcomeLayout.split(name)
            if axis is None or point not in rules.points:
                return None
            field, row = rules.points[point]
            return field, 3 * int(row) + axis

        # per sample k: (flat array, its indices, where they go) per array; the gripper's places
        reads: dict[str, tuple[list[int], list[int]]] = {}
        gripper = []
        for name in layout.sampled:
            where, first = coordinate(name), layout.index(name, 0)
            if name == "gripper":
                gripper.append(first)
            elif where is None:
                raise KeyError(f"world {world!r}: no way to read outcome channel {name!r} (points: "
                               f"{', '.join(rules.points)}, each with _x/_y/_z; and gripper)")
            else:
                reads.setdefault(where[0], ([], []))[0].append(where[1])
                reads[where[0]][1].append(first)
        self._sample_reads = [[(flat[f], np.array(src), np.array(dst) + k) for f, (src, dst) in reads.items()]
                              for k in range(layout.n_samples)]
        self._gripper_at = [[first + k for first in gripper] for k in range(layout.n_samples)]
        # (flat array, index, outcome index) per final value read from the simulation
        self._finals = [(flat[where[0]], where[1], layout.index(name)) for name in layout.final
                        if (where := coordinate(name)) is not None]
        computed = tuple(name for name in layout.final if coordinate(name) is None)
        self._box_outcome = box_outcome if computed else None
        if not computed:
            return
        ball = [name for name in layout.final if OutcomeLayout.split(name)[0] == "ball"]
        span = layout.span(ball[0], ball[-1]) if ball[:1] == ["ball_x"] else None   # box_outcome's (n, d)
        if (sorted(computed) != sorted(BOX_CHANNELS) or box_outcome is None or span is None
                or span.stop - span.start != len(ball)):
            raise ValueError(f"world {world!r}: final values {', '.join(computed)} are no point's coordinates; "
                             "the only others are box and dist, together, from the world's box_outcome of the "
                             "ball's final coordinates (adjacent, from ball_x)"
                             + ("; it has no box_outcome" if box_outcome is None else ""))
        self._ball, self._box, self._dist = span, layout.index("box"), layout.index("dist")

    def sample(self, k: int, out: np.ndarray) -> None:
        """Write sample ``k`` of every sampled channel into ``out`` (dim,): the positions
        as they are now (after the step's kinematics), the rules' gripper state."""
        for values, src, dst in self._sample_reads[k]:
            out[dst] = values[src]
        for i in self._gripper_at[k]:
            out[i] = self.rules.gripper_state

    def final(self, out: np.ndarray) -> None:
        """Write the final values read from the simulation (the ball's coordinates)."""
        for values, src, i in self._finals:
            out[i] = values[src]

    def finish(self, out: np.ndarray) -> None:
        """Fill box and distance of outcomes ``out`` (n, dim) whose ball is written: one
        ``box_outcome`` call for the batch."""
        if self._box_outcome is not None:
            out[:, self._box], out[:, self._dist] = self._box_outcome(out[:, self._ball])

    def now(self, out: np.ndarray, reached: int) -> None:
        """The outcome (unclipped) if the episode ended now, into ``out`` (dim,), whose
        first ``reached`` samples are written: the samples not reached yet take the
        current values, then the final values and box and distance."""
        for k in range(reached, self.layout.n_samples):
            self.sample(k, out)
        self.final(out)
        self.finish(out[None])
