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

The groups' points live in flat arrays (each group a block of rows: its scanned
coordinates in float32, then |p|^2), so that where the kernels are compiled one call
answers a query: the groups' bounds, their order, the scans (a tile of points at a
time, keeping the candidates as they come), and the exact choice
(``_grouped_nearest``), without Python between the groups.
"""
from __future__ import annotations

import numpy as np

from ..compiled import compiled_in_use, kernel, kernels
from .nn_index import _EPS32, _REL, SCAN_TILE, StoredPoints, _keep_least, _scan_tile, _sqdist_one


class _Group:
    """One pattern: its number and the coordinates it does not fix (``scanned``); how many
    points it holds is the index's ``_count[number]`` (what the compiled query reads)."""

    def __init__(self, index: "GroupedIndex", number: int, scanned: np.ndarray):
        self._index = index
        self.number = number
        self.scanned = scanned

    @property
    def n(self) -> int:
        return int(self._index._count[self.number])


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
        self._continuous = self.continuous.astype(np.int64)
        self._reference: list[list[float]] | None = None     # each block's values at rest
        self._sq_max = 0.0                      # max |p_continuous|^2, for the margin
        self._groups: dict[bytes, _Group] = {}
        self._order: list[_Group] = []
        # compiled (by default where the kernels are): a query is one kernel call, whose
        # filter has twice the margin for its other order of the float32 sums
        self._compiled_exact = compiled_in_use(__name__) if compiled is None else bool(compiled)
        self._values = np.empty((0, dim))      # per group: its values at its fixed coordinates, else 0
        self._fixed = np.empty((0, dim))       # per group: 1 at its fixed coordinates, else 0
        # the flat arrays: group g's float32 rows at store[rows_at[g]:] ((scanned + 1) x
        # its capacity), its ids at ids[slots_at[g]:] (its capacity)
        self._scan = np.empty(0, dtype=np.int64)          # the groups' scanned coordinates, in turn
        self._scan_at = np.zeros(1, dtype=np.int64)
        self._capacity = np.empty(0, dtype=np.int64)
        self._count = np.empty(0, dtype=np.int64)
        self._rows_at = np.empty(0, dtype=np.int64)
        self._slots_at = np.empty(0, dtype=np.int64)
        self._store = np.empty(0, dtype=np.float32)
        self._ids = np.empty(0, dtype=np.int64)
        self._out = np.empty(64, dtype=np.int64)         # the tied ids (grown when more tie)
        self._cand = np.empty(1024, dtype=np.int64)      # the filter's candidates (grown when more)
        self._cand_est = np.empty(1024)
        self._tile = np.empty(SCAN_TILE, dtype=np.float32)
        self._result = np.empty(2)             # the least distance, how many points were scanned

    def add(self, x) -> int:
        x, n = self._append(x)
        if self._reference is None:          # as lists: a list's == is cheaper than numpy's here
            self._reference = [(x[block] + 0.0).tolist() for block in self.blocks]
            self._block_lists = [block.tolist() for block in self.blocks]
        x0 = x + 0.0                            # + 0.0: -0.0 and 0.0 are one pattern
        values = x0.tolist()
        key = x0[self.discrete].tobytes() + bytes([[values[j] for j in block] == ref
                                                   for block, ref in zip(self._block_lists, self._reference)])
        group = self._groups.get(key)
        if group is None:
            group = self._new_group(key, x0)
        g = group.number
        i = int(self._count[g])
        if i == self._capacity[g]:
            self._grow(g)
        r, at, cap = len(group.scanned), int(self._rows_at[g]), int(self._capacity[g])
        x32 = x[group.scanned].astype(np.float32)
        self._store[at + i: at + r * cap: cap] = x32
        self._store[at + r * cap + i] = x32 @ x32
        self._ids[self._slots_at[g] + i] = n
        self._count[g] = i + 1
        xc = x[self.continuous]
        sq = float(xc @ xc)
        if sq > self._sq_max:
            self._sq_max = sq
        return n

    def _new_group(self, key: bytes, x0: np.ndarray) -> _Group:
        at_rest = key[len(self.discrete) * 8:]
        fixed = np.concatenate([self.discrete, *(b for b, rest in zip(self.blocks, at_rest) if rest)])
        scanned = np.setdiff1d(np.arange(self.dim), fixed).astype(np.intp)
        group = self._groups[key] = _Group(self, len(self._order), scanned)
        self._order.append(group)
        mask = np.zeros((1, self.dim))
        mask[0, fixed] = 1.0
        self._fixed = np.concatenate([self._fixed, mask])
        self._values = np.concatenate([self._values, x0 * mask])
        self._scan = np.concatenate([self._scan, scanned])
        self._scan_at = np.append(self._scan_at, len(self._scan))
        self._capacity = np.append(self._capacity, 0)
        self._count = np.append(self._count, 0)
        return group

    def _grow(self, g: int) -> None:
        """Room for twice group g's points (at least 64): the flat arrays laid out again,
        every group's points copied to its new place, one array at a time (the old one
        freed before the next is made)."""
        capacity = self._capacity.copy()
        capacity[g] = max(64, 2 * capacity[g])
        rows = np.diff(self._scan_at) + 1
        rows_at = np.concatenate([[0], np.cumsum(rows * capacity)[:-1]]).astype(np.int64)
        slots_at = np.concatenate([[0], np.cumsum(capacity)[:-1]]).astype(np.int64)
        store = np.empty(int((rows * capacity).sum()), dtype=np.float32)
        for h in range(len(self._rows_at)):                   # the new group: nothing yet
            n, old, new = int(self._count[h]), int(self._capacity[h]), int(capacity[h])
            block = self._store[self._rows_at[h]: self._rows_at[h] + rows[h] * old].reshape(rows[h], old)
            store[rows_at[h]: rows_at[h] + rows[h] * new].reshape(rows[h], new)[:, :n] = block[:, :n]
        self._store = store
        ids = np.empty(int(capacity.sum()), dtype=np.int64)
        for h in range(len(self._slots_at)):
            n = int(self._count[h])
            ids[slots_at[h]: slots_at[h] + n] = self._ids[self._slots_at[h]: self._slots_at[h] + n]
        self._ids = ids
        self._capacity, self._rows_at, self._slots_at = capacity, rows_at, slots_at

    def _block(self, g: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Group g's scanned coordinates (rows x capacity, float32), |p|^2 and ids: views."""
        r, cap, at, slot = len(self._order[g].scanned), int(self._capacity[g]), int(self._rows_at[g]), int(self._slots_at[g])
        return (self._store[at: at + r * cap].reshape(r, cap), self._store[at + r * cap: at + (r + 1) * cap],
                self._ids[slot: slot + cap])

    def nearest(self, x) -> tuple[np.ndarray, float]:
        if not self._compiled_exact or self._n == 0:
            return super().nearest(x)
        x = np.ascontiguousarray(x, dtype=float)           # what the kernel reads, unchecked
        if x.shape != (self.dim,):
            raise ValueError(f"query must have shape ({self.dim},); got {x.shape}")
        while True:
            count = kernels(__name__)._grouped_nearest(
                x, self._p, self._continuous, self._fixed, self._values, self._store, self._rows_at,
                self._slots_at, self._count, self._capacity, self._scan, self._scan_at, self._ids, self._sq_max,
                self._tile, self._cand, self._cand_est, self._out, self._result)
            if count >= 0:
                return self._out[:count].astype(np.intp), float(self._result[0])
            if count == -1:
                self._out = np.empty(2 * len(self._out), dtype=np.int64)
            else:
                self._cand = np.empty(2 * len(self._cand), dtype=np.int64)
                self._cand_est = np.empty(len(self._cand))

    def _candidates(self, x: np.ndarray, k: int = 1) -> np.ndarray:
        """Ids whose approximate squared distance is within a safe margin of the minimum
        (``nearest``'s candidates: only k = 1), by numpy: where nothing is compiled."""
        if k != 1:
            raise ValueError("the grouped index answers only the nearest (k = 1)")
        xc = x[self.continuous]
        # the float32 error of any group's scan, as in ExactIndex._filter (a group scans
        # some of the continuous coordinates); 8x that as margin
        bound = 8.0 * (len(self.continuous) + 7) * _EPS32 * (np.sqrt(self._sq_max) + np.sqrt(float(xc @ xc))) ** 2
        diff = (x - self._values) * self._fixed
        lower = np.add.reduce(diff * diff, axis=1)          # c_g: no point of g is nearer
        best = np.inf                                        # the least full distance, estimated
        scanned = []
        for g in np.argsort(lower, kind="stable"):
            c = float(lower[g])
            if c > best + 2.0 * bound + _REL * best:
                break                                        # this group and the rest are farther
            group = self._order[g]
            pt, sq, ids = self._block(g)
            xs = x[group.scanned]
            approx = np.einsum("j,ji->i", xs.astype(np.float32), pt[:, :group.n])   # |p|^2 - 2 p.x
            approx *= -2.0
            approx += sq[:group.n]
            low = approx.min()
            offset = float(xs @ xs) + c
            m = float(low) + offset
            if m < best:
                best = m
            scanned.append((ids[:group.n], approx, offset, low))
        limit = best + 2.0 * bound + _REL * max(best, 0.0)
        # a group whose least value is above its limit has no candidate (the same float32
        # comparison as the array's): no pass over it
        return np.concatenate([ids[approx <= limit - offset] for ids, approx, offset, low in scanned
                               if low <= limit - offset])


@kernel("i8(f8[::1], f8[:, ::1], i8[::1], f8[:, ::1], f8[:, ::1], f4[::1], i8[::1], i8[::1], i8[::1], i8[::1], "
        "i8[::1], i8[::1], i8[::1], f8, f4[::1], i8[::1], f8[::1], i8[::1], f8[::1])")
def _grouped_nearest(x, p, continuous, fixed, values, store, rows_at, slots_at, count, capacity, scan, scan_at,
                     ids, sq_max, tile, cand, est, out, result) -> int:
    """``GroupedIndex.nearest`` in one call: every id at the exact minimum of ``sqdist`` to
    x, ascending, into out; that minimum into result[0], how many points the groups scanned
    held into result[1]. Returns how many ids; -1 when more tie than out holds, -2 when
    the filter keeps more than cand holds.

    The groups in increasing bound c_g until c_g passes the least distance estimated so
    far; each group's float32 values a tile at a time (``nn_index._scan_tile``), those within the
    margin of that least estimate kept as candidates with their estimates, the estimate
    lowered as they come; then the candidates within the margin of the last estimate,
    offered by exact distance."""
    G, dim = count.shape[0], x.shape[0]
    coef = np.empty(dim, dtype=np.float32)       # a group's coefficients -2 x, float32
    xx = 0.0
    for j in continuous:
        xx += x[j] * x[j]
    bound = 16.0 * (continuous.shape[0] + 7) * _EPS32 * (np.sqrt(sq_max) + np.sqrt(xx)) ** 2
    lower = np.empty(G)
    for g in range(G):
        s = 0.0
        for j in range(dim):
            d = (x[j] - values[g, j]) * fixed[g, j]
            s += d * d
        lower[g] = s
    order = np.empty(G, dtype=np.int64)          # by lower, stably (insertion: a few groups)
    for g in range(G):
        at = g
        while at > 0 and lower[order[at - 1]] > lower[g]:
            order[at] = order[at - 1]
            at -= 1
        order[at] = g
    best, limit, kept, held = np.inf, np.inf, 0, 0
    for t in range(G):
        g = order[t]
        c = lower[g]
        if c > best + 2.0 * bound + _REL * best:
            break                                        # this group and the rest are farther
        a, r = scan_at[g], scan_at[g + 1] - scan_at[g]
        offset = c
        for u in range(r):
            coef[u] = np.float32(-2.0) * np.float32(x[scan[a + u]])
            offset += x[scan[a + u]] * x[scan[a + u]]
        n, cap, at, slot = count[g], capacity[g], rows_at[g], slots_at[g]
        pt, sq = store[at: at + r * cap].reshape((r, cap)), store[at + r * cap: at + (r + 1) * cap]
        held += n
        for t0 in range(0, n, SCAN_TILE):
            m = min(SCAN_TILE, n - t0)
            if not _scan_tile(pt, sq, t0, m, coef[:r], limit - offset, tile):
                continue
            for i in range(m):
                v = np.float64(tile[i])
                if v > limit - offset:
                    continue
                if kept == cand.shape[0]:
                    return -2
                cand[kept], est[kept] = ids[slot + t0 + i], v + offset
                kept += 1
                if v + offset < best:
                    best = v + offset
                    limit = best + 2.0 * bound + _REL * max(best, 0.0)
    nearest, found = np.inf, 0
    for e in range(kept):
        if est[e] <= limit:
            d = _sqdist_one(p, cand[e], x)
            if d == nearest and found == out.shape[0]:
                return -1
            nearest, found = _keep_least(d, cand[e], nearest, found, out)
    out[:found].sort()
    result[0], result[1] = nearest, held
    return found
