"""Exact nearest neighbour for outputs with coordinates that repeat exact values.

The gripper's samples in an outcome are +1 or -1, never anything between, and the hand
module (9 values in 2D) and the flat learner (15) hold one outcome per episode. The
points fall into at most 2^3 groups by their gripper values (the ``discrete``
coordinates), and a query's distance to a group is at least the distance of its gripper
values to the group's: ``c_g``. Groups are scanned in increasing ``c_g`` over their other
coordinates only, and a group is skipped once ``c_g`` exceeds the best distance found; a
query whose gripper values are near one pattern (a goal sampled close to +-1, or an
observed outcome) scans about one group.

``blocks`` do the same for objects at rest. A block is a set of coordinates (a stick's
samples in the flat learner's outcome); the points whose block holds exactly the block's
reference values (those of the first point stored: at rest, in a trial) are grouped apart,
and there the block's coordinates count in ``c_g`` instead of being scanned: most of a
flat learner's outcomes leave the sticks where they were.

The answer is ``ExactIndex.nearest``'s: every point at the exact minimum of ``sqdist``
over all stored points. The scans are filters with the same float32 error margin as
``ExactIndex``; the final choice is made on ``sqdist`` of the full stored rows. Only
``nearest`` (the sensorimotor inverse) is offered.
"""
from __future__ import annotations

import numpy as np

from ..compiled import compiled_in_use, kernels
from .nn_index import _EPS32, _REL, StoredPoints


class _Group:
    """The points of one pattern: their ids, and the filter's copy of the coordinates the
    pattern does not fix (``scanned``; float32, one row per coordinate, and |p|^2)."""

    def __init__(self, scanned: np.ndarray):
        self.scanned = scanned
        self.ids = np.empty(64, dtype=np.intp)
        self.pt = np.empty((len(scanned), 64), dtype=np.float32)
        self.sq = np.empty(64, dtype=np.float32)
        self.approx = np.empty(64, dtype=np.float32)     # the compiled scan's scratch
        self.n = 0

    def add(self, i: int, x: np.ndarray) -> None:
        n = self.n
        if n == self.ids.shape[0]:
            self.ids = np.concatenate([self.ids, np.empty_like(self.ids)])
            self.pt = np.concatenate([self.pt, np.empty_like(self.pt)], axis=1)
            self.sq = np.concatenate([self.sq, np.empty_like(self.sq)])
            self.approx = np.empty_like(self.sq)
        x32 = x[self.scanned].astype(np.float32)
        self.ids[n] = i
        self.pt[:, n] = x32
        self.sq[n] = x32 @ x32
        self.n = n + 1


class GroupedIndex(StoredPoints):
    """Points in ``dim`` dimensions, ids 0, 1, ... in insertion order, grouped by their
    exact values at the coordinates ``discrete`` (any values work; few distinct ones are
    what makes it fast) and by whether each of ``blocks`` holds its reference values."""

    def __init__(self, dim: int, discrete, capacity: int = 1024, blocks=(), compiled: bool | None = None):
        discrete = sorted({int(j) for j in discrete})
        blocks = [sorted({int(j) for j in block}) for block in blocks]
        used = discrete + [j for block in blocks for j in block]
        if dim < 1 or not used or min(used) < 0 or max(used) >= dim or len(set(used)) != len(used):
            raise ValueError(f"grouped index: discrete coordinates and blocks must be disjoint, non-empty "
                             f"subsets of 0..{dim - 1}; got {discrete} and {blocks}")
        super().__init__(dim, capacity)
        self.discrete = np.array(discrete, dtype=np.intp)
        self.blocks = [np.array(block, dtype=np.intp) for block in blocks if block]
        self.continuous = np.array([j for j in range(dim) if j not in set(discrete)], dtype=np.intp)
        self._reference: list[np.ndarray] | None = None      # each block's values at rest
        self._sq_max = 0.0                      # max |p_continuous|^2, for the margin
        self._groups: dict[bytes, _Group] = {}
        self._order: list[_Group] = []
        # compiled (by default where the kernels are): each group's filter and the exact
        # choice run as kernels (hacob_mj.agent.nn_index), with twice the margin for the
        # filter's other order of its float32 sums
        self._compiled_exact = compiled_in_use("hacob_mj.agent.nn_index") if compiled is None else bool(compiled)
        self._values = np.empty((0, dim))      # per group: its values at its fixed coordinates, else 0
        self._fixed = np.empty((0, dim))       # per group: 1 at its fixed coordinates, else 0

    def add(self, x) -> int:
        x, n = self._append(x)
        if self._reference is None:
            self._reference = [x[block] + 0.0 for block in self.blocks]
        x0 = x + 0.0                            # + 0.0: -0.0 and 0.0 are one pattern
        at_rest = [bool((x0[block] == ref).all()) for block, ref in zip(self.blocks, self._reference)]
        key = x0[self.discrete].tobytes() + bytes(at_rest)
        group = self._groups.get(key)
        if group is None:
            fixed = np.concatenate([self.discrete, *(b for b, rest in zip(self.blocks, at_rest) if rest)])
            scanned = np.setdiff1d(np.arange(self.dim), fixed).astype(np.intp)
            group = self._groups[key] = _Group(scanned)
            self._order.append(group)
            mask = np.zeros((1, self.dim))
            mask[0, fixed] = 1.0
            self._fixed = np.concatenate([self._fixed, mask])
            self._values = np.concatenate([self._values, x0 * mask])
        group.add(n, x)
        xc = x[self.continuous]
        sq = float(xc @ xc)
        if sq > self._sq_max:
            self._sq_max = sq
        return n

    def _candidates(self, x: np.ndarray, k: int = 1) -> np.ndarray:
        """Ids whose approximate squared distance is within a safe margin of the minimum
        (``nearest``'s candidates: only k = 1)."""
        if k != 1:
            raise ValueError("the grouped index answers only the nearest (k = 1)")
        xc = x[self.continuous]
        # the float32 error of any group's scan, as in ExactIndex._filter (a group scans
        # some of the continuous coordinates); 8x that as margin
        factor = 16.0 if self._compiled_exact else 8.0
        bound = factor * (len(self.continuous) + 7) * _EPS32 * (np.sqrt(self._sq_max) + np.sqrt(float(xc @ xc))) ** 2
        diff = (x - self._values) * self._fixed
        lower = np.add.reduce(diff * diff, axis=1)          # c_g: no point of g is nearer
        best = np.inf                                        # the least full distance, estimated
        scanned = []
        fast = kernels("hacob_mj.agent.nn_index") if self._compiled_exact else None
        for g in np.argsort(lower, kind="stable"):
            c = float(lower[g])
            if c > best + 2.0 * bound + _REL * best:
                break                                        # this group and the rest are farther
            group = self._order[g]
            xs = x[group.scanned]
            k = group.n
            if self._compiled_exact:
                low = fast._filter_min(group.pt, group.sq, k, xs, group.approx)
                approx = group.approx[:k]
            else:
                approx = np.einsum("j,ji->i", xs.astype(np.float32), group.pt[:, :k])   # |p|^2 - 2 p.x
                approx *= -2.0
                approx += group.sq[:k]
                low = approx.min()
            offset = float(xs @ xs) + c
            m = float(low) + offset
            if m < best:
                best = m
            scanned.append((group, approx, offset, low))
        limit = best + 2.0 * bound + _REL * max(best, 0.0)
        # a group whose least value is above its limit has no candidate (the same float32
        # comparison as the array's): no pass over it
        return np.concatenate([group.ids[: group.n][approx <= limit - offset]
                               for group, approx, offset, low in scanned if low <= limit - offset])
