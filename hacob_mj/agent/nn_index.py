"""Exact incremental nearest neighbours for data that grow one point at a time.

The 2016 code rebuilt a KD-tree after every insert (most of its 30 minutes per trial).
Here points go into a growable array; queries are exact (the same answer as brute force
over every stored point with ``sqdist``) and cheap at 100 000 points:

- low dimensions: a ``cKDTree`` over the bulk plus a brute-force buffer of the newest
  points, the tree rebuilt when the buffer outgrows a fraction of it (amortised cost);
- higher dimensions, where goals far from the data defeat a tree's pruning: one BLAS
  matrix-vector product (``|p|^2 - 2 p.x``) as a filter with a rigorous error margin,
  then the exact distance of the few candidates it keeps.

Ties are part of the answer: ``nearest`` returns *every* point at the exact minimum
distance, ``knn`` orders by (exact distance, insertion order). The candidate margins are
far wider than the rounding of the fast paths, so the final choice is always made on
distances computed one way (``sqdist``) for every point.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

# above this dimension the BLAS filter beats a KD-tree on the goals the learner asks
# (uniform in the bounds, often far from the data); measured in hacob_mj.bench.learner
TREE_MAX_DIM = 6
MIN_BUFFER = 256          # brute-force buffer size before the first tree
BUFFER_FRACTION = 16      # rebuild when the buffer exceeds tree size / BUFFER_FRACTION
_REL = 1e-9               # relative margin around the fast paths' minimum
_EPS = np.finfo(float).eps


def sqdist(points: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Squared Euclidean distances of each row of ``points`` to ``x``: THE definition
    every query is exact with respect to (row by row, independent of the other rows)."""
    d = points - x
    return np.add.reduce(d * d, axis=1)


class ExactIndex:
    """Points in ``dim`` dimensions, ids 0, 1, ... in insertion order."""

    def __init__(self, dim: int, use_tree: bool | None = None, capacity: int = 1024):
        if dim < 1:
            raise ValueError(f"index dimension must be >= 1; got {dim}")
        self.dim = int(dim)
        self.use_tree = dim <= TREE_MAX_DIM if use_tree is None else bool(use_tree)
        self._p = np.empty((capacity, self.dim))
        self._sq = np.empty(capacity)            # |p|^2, for the BLAS filter
        self._sq_max = 0.0
        self._n = 0
        self._tree = None
        self._nt = 0                              # points [0, _nt) are in the tree

    def __len__(self) -> int:
        return self._n

    @property
    def points(self) -> np.ndarray:
        """A read-only view of the stored points (n, dim)."""
        view = self._p[: self._n]
        view.flags.writeable = False
        return view

    def add(self, x) -> int:
        x = np.asarray(x, dtype=float)
        if x.shape != (self.dim,):
            raise ValueError(f"index point must have shape ({self.dim},); got {x.shape}")
        if self._n == self._p.shape[0]:
            cap = 2 * self._p.shape[0]
            p = np.empty((cap, self.dim))
            p[: self._n] = self._p[: self._n]
            sq = np.empty(cap)
            sq[: self._n] = self._sq[: self._n]
            self._p, self._sq = p, sq
        i = self._n
        self._p[i] = x
        sq = float(x @ x)
        self._sq[i] = sq
        if sq > self._sq_max:
            self._sq_max = sq
        self._n += 1
        if self.use_tree and self._n - self._nt > max(MIN_BUFFER, self._nt // BUFFER_FRACTION):
            self._tree = cKDTree(self._p[: self._n].copy(), balanced_tree=False, compact_nodes=False)
            self._nt = self._n
        return i

    # -- candidates: a superset of the answer, never missing a point of it ----------------

    def _filter_blas(self, x: np.ndarray, k: int) -> np.ndarray:
        """Ids whose approximate squared distance is within a safe margin of the k-th."""
        n = self._n
        approx = self._sq[:n] - 2.0 * (self._p[:n] @ x)
        xx = float(x @ x)
        # rounding of |p|^2 - 2 p.x + |x|^2 is below (dim + 3) eps (|p| + |x|)^2
        bound = (self.dim + 3) * _EPS * (np.sqrt(self._sq_max) + np.sqrt(xx)) ** 2
        if k == 1:
            ref = approx.min()
        else:
            ref = np.partition(approx, k - 1)[k - 1]
        return np.flatnonzero(approx <= ref + 4.0 * bound + _REL * max(ref + xx, 0.0))

    def _candidates(self, x: np.ndarray, k: int) -> np.ndarray:
        if not self.use_tree:
            return self._filter_blas(x, k)
        parts = [np.arange(self._nt, self._n)]    # the buffer: all of it, exact below
        if self._nt:
            kk = min(k + 1, self._nt)
            d, ids = self._tree.query(x, k=kk)
            d, ids = np.atleast_1d(d), np.atleast_1d(ids)
            kth = d[min(k, kk) - 1]
            if kk <= k:
                parts.append(ids)                # the tree holds k or fewer points
            elif d[k] > kth * (1 + _REL) + 1e-300:
                parts.append(ids[:k])            # the (k+1)-th is clearly farther
            else:                                # a (near-)tie at the k-th: take them all
                parts.append(np.asarray(self._tree.query_ball_point(x, kth * (1 + _REL) + 1e-300),
                                        dtype=np.intp))
        return np.concatenate(parts)

    # -- exact answers ---------------------------------------------------------------------

    def nearest(self, x) -> tuple[np.ndarray, float]:
        """(ids of every point at the exact minimum distance, ascending; that squared
        distance). Empty ids and inf when nothing is stored."""
        if self._n == 0:
            return np.empty(0, dtype=np.intp), float("inf")
        x = np.asarray(x, dtype=float)
        cand = self._candidates(x, 1)
        d = sqdist(self._p[cand], x)
        dmin = d.min()
        ids = cand[d == dmin]
        if ids.shape[0] > 1:
            ids = np.unique(ids)
        return ids, float(dmin)

    def knn(self, x, k: int) -> np.ndarray:
        """Ids of the k nearest points (all if fewer), by (exact distance, id)."""
        if self._n == 0:
            return np.empty(0, dtype=np.intp)
        x = np.asarray(x, dtype=float)
        k = min(int(k), self._n)
        cand = np.unique(self._candidates(x, k))
        d = sqdist(self._p[cand], x)
        order = np.lexsort((cand, d))[:k]
        return cand[order]
