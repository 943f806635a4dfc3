"""The sensorimotor model of one module: stored (input, output) pairs and the
nearest-neighbour inverse of docs/model.md#the-learner.

Outputs are kept once per distinct value with the list of rows that produced it: most
episodes leave the sticks and the ball at rest, so thousands of stored outputs are
identical, and which of them the inverse answers decides the dynamics. Three tie rules:

- "buffered": what explauto's ``BufferedDataset`` (models/dataset.py, the dataset of the
  2016 ``NearestNeighbor`` model) answered. It kept a scipy ``cKDTree`` over all but the
  newest points and a separate one over a buffer of up to 200 newest points; the buffer
  was merged into the bulk (and the bulk tree rebuilt) when a point arrived at a full
  buffer. A query took the nearest point of each and kept the bulk's on equal distances
  (a stable sort). A KD-tree returns one fixed point of many identical ones until it is
  rebuilt. Here the exact index finds the tied rows; when more than one ties in the part
  that wins, a ``cKDTree`` built as explauto built it (``compact_nodes=False,
  balanced_tree=False``) over that part says which one.
- "random": uniform among every tied row, with the trial's generator.
- "first": the earliest stored.
"""
from __future__ import annotations

from bisect import bisect_left

import numpy as np
from scipy.spatial import cKDTree

from .grouped_index import GroupedIndex
from .nn_index import ExactIndex

TIE_RULES = ("buffered", "random", "first")


def _key(y: np.ndarray) -> bytes:
    return (y + 0.0).tobytes()     # + 0.0: -0.0 and 0.0 are the same point


def _tree(points: np.ndarray) -> cKDTree:
    """A KD-tree as explauto's Dataset built it (the options its code comment says it needs
    with scipy >= 0.16)."""
    return cKDTree(points, compact_nodes=False, balanced_tree=False)


class SensorimotorModel:
    """Inputs in a box [low, high] (the motor space or a sensory space), outputs of ``out_dim``.

    ``noise_sigma`` (per input dimension) makes the inverse explore: Gaussian noise, and
    with ``clip`` clipping to the input bounds (without, the answer may leave them: the 2016
    learner sent and stored it so, the world clipping what it executes). ``tie_rule``: see
    the module docstring; ``buffer``: the buffer size of "buffered". ``discrete``: output
    coordinates with a few exact values (the gripper's), and ``blocks``: sets of output
    coordinates often exactly at rest (a stick's), which the index groups by (only faster:
    the same answers; ``GroupedIndex``).
    """

    def __init__(self, in_low, in_high, out_dim: int, noise_sigma=None, tie_rule: str = "buffered",
                 buffer: int = 200, clip: bool = False, discrete=(), blocks=()):
        self.in_low = np.asarray(in_low, dtype=float)
        self.in_high = np.asarray(in_high, dtype=float)
        self.in_dim = int(self.in_low.shape[0])
        self.out_dim = int(out_dim)
        self.noise_sigma = None if noise_sigma is None else np.asarray(noise_sigma, dtype=float)
        if tie_rule not in TIE_RULES:
            raise ValueError(f"tie_rule must be one of {', '.join(TIE_RULES)}; got {tie_rule!r}")
        if int(buffer) < 1:
            raise ValueError(f"buffer must be >= 1; got {buffer!r}")
        self.tie_rule = tie_rule
        self.buffer = int(buffer)
        self.clip = bool(clip)
        self._x = np.empty((1024, self.in_dim))
        self._uid = np.empty(1024, dtype=np.int64)  # row -> distinct id ("buffered" trees)
        self._n = 0
        self._nb = 0                   # "buffered": rows [0, _nb) are the bulk, the rest the buffer
        self._bulk_tree: cKDTree | None = None
        self._bulk_answers: dict[int, int] = {}    # distinct id -> the bulk tree's row for it
        self._buffer_tree: tuple[int, cKDTree] | None = None    # (rows it covers, tree)
        # distinct outputs; always the scan, never a tree: goals are uniform in the bounds,
        # mostly far from the (degenerate: curves, clusters) outcomes, where a KD-tree
        # visits most of its leaves (measured slower than the scan at 8k-30k distinct
        # outcomes of a real trial, 2-D to 9-D; see hacob_mj.agent.nn_index)
        self._index = GroupedIndex(self.out_dim, discrete, blocks=blocks) if len(discrete) or len(blocks) \
            else ExactIndex(self.out_dim, use_tree=False)
        self._ids: dict[bytes, int] = {}           # output value -> distinct id
        self._members: list[list[int]] = []        # distinct id -> rows, in insertion order

    def __len__(self) -> int:
        return self._n

    @property
    def n_distinct(self) -> int:
        return len(self._members)

    @property
    def inputs(self) -> np.ndarray:
        return self._x[: self._n]

    def add(self, x, y) -> None:
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.shape != (self.in_dim,) or y.shape != (self.out_dim,):
            raise ValueError(f"sensorimotor pair must have shapes ({self.in_dim},), ({self.out_dim},); "
                             f"got {x.shape}, {y.shape}")
        if self._n == self._x.shape[0]:
            grown = np.empty((2 * self._n, self.in_dim))
            grown[: self._n] = self._x[: self._n]
            self._x = grown
            self._uid = np.concatenate([self._uid, np.empty_like(self._uid)])
        if self._n - self._nb >= self.buffer:      # a full buffer is merged into the bulk
            self._nb = self._n
            self._bulk_tree = None
        row = self._n
        self._x[row] = x
        self._n += 1
        key = _key(y)
        uid = self._ids.get(key)
        if uid is None:
            uid = self._ids[key] = self._index.add(y)
            self._members.append([row])
        else:
            self._members[uid].append(row)
        self._uid[row] = uid

    def _tied(self, y: np.ndarray) -> tuple[np.ndarray | list[int], float]:
        """Distinct ids at the minimum distance to y and that squared distance."""
        uid = self._ids.get(_key(y))
        if uid is not None:
            return [uid], 0.0
        return self._index.nearest(y)

    def nearest_rows(self, y) -> list[int]:
        """Every stored row whose output is at the minimum distance to y (ascending)."""
        uids, _ = self._tied(np.asarray(y, dtype=float))
        return sorted(r for u in uids for r in self._members[u])

    def nearest_sqdist(self, y) -> float:
        """Squared distance from y to the nearest stored output (inf when empty)."""
        if self._n == 0:
            return float("inf")
        return self._tied(np.asarray(y, dtype=float))[1]

    def _pick(self, uids, y: np.ndarray, rng: np.random.Generator) -> int:
        members = self._members
        if self.tie_rule == "buffered":
            return self._pick_buffered(uids, y)
        if self.tie_rule == "first":
            return min(members[u][0] for u in uids)
        if len(uids) == 1:
            rows = members[uids[0]]
            return rows[0] if len(rows) == 1 else rows[int(rng.integers(len(rows)))]
        sizes = [len(members[u]) for u in uids]
        r = int(rng.integers(sum(sizes)))
        for u, size in zip(uids, sizes):
            if r < size:
                return members[u][r]
            r -= size
        raise AssertionError("unreachable")

    def _pick_buffered(self, uids, y: np.ndarray) -> int:
        """The row explauto's BufferedDataset answered among the tied distinct values:
        the bulk's if any tied row is in the bulk, else the buffer's; among several tied
        rows of that part, the one its KD-tree returns."""
        nb, members = self._nb, self._members
        if len(uids) == 1 and len(members[uids[0]]) == 1:
            return members[uids[0]][0]             # one tied row, in whichever part
        in_bulk = [(u, bisect_left(members[u], nb)) for u in uids]
        n_bulk = sum(c for _, c in in_bulk)
        if n_bulk == 1:
            return next(members[u][0] for u, c in in_bulk if c)
        if n_bulk > 1:
            if self._bulk_tree is None:
                self._bulk_tree = _tree(self._index.points[self._uid[:nb]])
                self._bulk_answers = {}
            tied = [u for u, c in in_bulk if c]
            if len(tied) > 1:
                return int(self._bulk_tree.query(y, k=1)[1])
            # one value at the minimum: its rows are identical points, which no split
            # separates, so they share a leaf; the tree answers the first of them in
            # that leaf's order, whatever y: one query per value and tree is enough.
            # (Only where the tree's own rounding would put another stored value within
            # a last bit of the same distance could it have answered otherwise.)
            row = self._bulk_answers.get(tied[0])
            if row is None:
                row = self._bulk_answers[tied[0]] = int(self._bulk_tree.query(y, k=1)[1])
            return row
        rows = [r for u, c in in_bulk for r in members[u][c:]]
        if len(rows) == 1:
            return rows[0]
        if self._buffer_tree is None or self._buffer_tree[0] != self._n:
            self._buffer_tree = (self._n, _tree(self._index.points[self._uid[nb:self._n]]))
        return nb + int(self._buffer_tree[1].query(y, k=1)[1])

    def inverse(self, y, rng: np.random.Generator) -> np.ndarray:
        """The input to reach output y: a stored input (ties by the tie rule), plus the
        exploration noise if this model has some; uniform in the bounds when empty."""
        if self._n == 0:
            x = rng.uniform(self.in_low, self.in_high)
        else:
            y = np.asarray(y, dtype=float)
            x = self._x[self._pick(self._tied(y)[0], y, rng)].copy()
        if self.noise_sigma is not None:
            # rng.normal(0.0, sigma) to the bit (numpy computes loc + scale * z from the same
            # standard normals), without its broadcasting: 5x cheaper
            x = x + (0.0 + self.noise_sigma * rng.standard_normal(self.in_dim))
            if self.clip:
                x = np.clip(x, self.in_low, self.in_high)
        return x
