"""Exact nearest neighbour for outputs with a few exactly repeated coordinates.

The gripper's samples in an outcome are +1 or -1, never anything between, and the hand
module (9 values in 2D) and the flat learner (15) hold one outcome per episode. The
points fall into at most 2^3 groups by their gripper values, and a query's distance to a
group is at least the distance of its gripper values to the group's: ``c_g``. Groups are
scanned in increasing ``c_g`` over their other coordinates only, and a group is skipped
once ``c_g`` exceeds the best distance found; a query whose gripper values are near one
pattern (a goal sampled close to +-1, or an observed outcome) scans about one group.

The answer is ``ExactIndex.nearest``'s: every point at the exact minimum of ``sqdist``
over all stored points. The scans are filters with the same float32 error margin as
``ExactIndex``; the final choice is made on ``sqdist`` of the full stored rows. Only
``nearest`` (the sensorimotor inverse) is offered.
"""
from __future__ import annotations

import numpy as np

from .nn_index import _EPS32, _REL, StoredPoints, sqdist


class _Group:
    """The points of one pattern of the discrete coordinates: ids and the filter's copy
    of their continuous coordinates (float32, one row per coordinate, and |p|^2)."""

    def __init__(self, n_cont: int):
        self.ids = np.empty(64, dtype=np.intp)
        self.pt = np.empty((n_cont, 64), dtype=np.float32)
        self.sq = np.empty(64, dtype=np.float32)
        self.n = 0

    def add(self, i: int, xc: np.ndarray) -> None:
        n = self.n
        if n == self.ids.shape[0]:
            self.ids = np.concatenate([self.ids, np.empty_like(self.ids)])
            self.pt = np.concatenate([self.pt, np.empty_like(self.pt)], axis=1)
            self.sq = np.concatenate([self.sq, np.empty_like(self.sq)])
        x32 = xc.astype(np.float32)
        self.ids[n] = i
        self.pt[:, n] = x32
        self.sq[n] = x32 @ x32
        self.n = n + 1


class GroupedIndex(StoredPoints):
    """Points in ``dim`` dimensions, ids 0, 1, ... in insertion order, grouped by their
    exact values at the coordinates ``discrete`` (any values work; few distinct ones are
    what makes it fast)."""

    def __init__(self, dim: int, discrete, capacity: int = 1024):
        discrete = sorted({int(j) for j in discrete})
        if dim < 1 or not discrete or discrete[0] < 0 or discrete[-1] >= dim:
            raise ValueError(f"grouped index: discrete coordinates must be a non-empty subset of 0..{dim - 1}; "
                             f"got {discrete}")
        super().__init__(dim, capacity)
        self.discrete = np.array(discrete, dtype=np.intp)
        self.continuous = np.array([j for j in range(dim) if j not in set(discrete)], dtype=np.intp)
        self._sq_max = 0.0                      # max |p_continuous|^2, for the margin
        self._groups: dict[bytes, _Group] = {}
        self._values = np.empty((0, len(discrete)))   # each group's discrete values, in order
        self._order: list[_Group] = []

    def add(self, x) -> int:
        x, n = self._append(x)
        xd = x[self.discrete] + 0.0             # + 0.0: -0.0 and 0.0 are one pattern
        key = xd.tobytes()
        group = self._groups.get(key)
        if group is None:
            group = self._groups[key] = _Group(len(self.continuous))
            self._order.append(group)
            self._values = np.concatenate([self._values, xd[None]])
        xc = x[self.continuous]
        group.add(n, xc)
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
        x32 = xc.astype(np.float32)
        xx = float(xc @ xc)
        # the continuous part's float32 error, as in ExactIndex._filter; 8x that as margin
        bound = 8.0 * (len(self.continuous) + 7) * _EPS32 * (np.sqrt(self._sq_max) + np.sqrt(xx)) ** 2
        diff = self._values - x[self.discrete]
        lower = np.add.reduce(diff * diff, axis=1)          # c_g: no point of g is nearer
        best = np.inf                                        # the least full distance, estimated
        scanned = []
        for g in np.argsort(lower, kind="stable"):
            c = float(lower[g])
            if c > best + 2.0 * bound + _REL * best:
                break                                        # this group and the rest are farther
            group = self._order[g]
            k = group.n
            approx = np.einsum("j,ji->i", x32, group.pt[:, :k])   # |p|^2 - 2 p.x, float32
            approx *= -2.0
            approx += group.sq[:k]
            m = float(approx.min()) + xx + c
            if m < best:
                best = m
            scanned.append((group, approx, xx + c))
        limit = best + 2.0 * bound + _REL * max(best, 0.0)
        return np.concatenate([group.ids[: group.n][approx <= limit - offset]
                               for group, approx, offset in scanned])
