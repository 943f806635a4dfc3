"""Exact incremental nearest neighbours for data that grow one point at a time.

The 2016 code rebuilt a KD-tree after every insert (most of its 30 minutes per trial).
Here points go into a growable array; queries are exact (the same answer as brute force
over every stored point with ``sqdist``) and cheap at 100 000 points. Two methods, chosen
per index (``use_tree``; by default by dimension):

- a tree, for data and queries spread alike in few dimensions (the interest models' 20-NN
  over uniform goals): a ``cKDTree`` over the bulk, a second one over the recent points and a
  small brute-force buffer of the newest; the recent tree is rebuilt whenever the buffer
  fills, the bulk one when the recent one outgrows a fraction of it (amortised cost, and
  queries never scan more than a small buffer);
- the scan, for more dimensions and wherever queries are mostly far from degenerate data
  (the sensorimotor models: uniform goals against outcomes on curves and clusters, where a
  tree visits most of its leaves): one pass of
  ``|p|^2 - 2 p.x`` in float32 over a transposed copy of the points, as a filter with a
  rigorous error margin, then the exact float64 distance of the few candidates it keeps.
  It uses numpy's own loops (``einsum``), not BLAS: a multi-threaded BLAS matrix-vector
  product on a busy machine (parallel trials) was measured 10-20x slower than one thread.

Ties are part of the answer: ``nearest`` returns *every* point at the exact minimum
distance, ``knn`` orders by (exact distance, insertion order). The candidate margins are
far wider than the rounding of the fast paths, so the final choice is always made on
distances computed one way (``sqdist``) for every point.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

# default method by dimension, for data and queries spread alike (the interest models'
# goals): a KD-tree up to this dimension, the scan above (measured at 20k-100k points)
TREE_MAX_DIM = 6
BUFFER = 256              # newest points scanned by brute force in tree mode
RECENT_FRACTION = 8       # rebuild the bulk tree when the recent one exceeds bulk / this
_REL = 1e-9               # relative margin around the fast paths' minimum
_EPS32 = float(np.finfo(np.float32).eps)


def sqdist(points: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Squared Euclidean distances of each row of ``points`` to ``x``: THE definition
    every query is exact with respect to (row by row, independent of the other rows)."""
    d = points - x
    return np.add.reduce(d * d, axis=1)


class StoredPoints:
    """Points in ``dim`` dimensions in a growable array, ids 0, 1, ... in insertion order:
    what every index here stores, whatever it builds on top."""

    def __init__(self, dim: int, capacity: int = 1024):
        if dim < 1:
            raise ValueError(f"index dimension must be >= 1; got {dim}")
        self.dim = int(dim)
        self._p = np.empty((capacity, self.dim))
        self._n = 0

    def __len__(self) -> int:
        return self._n

    @property
    def points(self) -> np.ndarray:
        """A read-only view of the stored points (n, dim)."""
        view = self._p[: self._n]
        view.flags.writeable = False
        return view

    def _append(self, x) -> tuple[np.ndarray, int]:
        """Store x (validated) and return it as float64 with its id."""
        x = np.asarray(x, dtype=float)
        if x.shape != (self.dim,):
            raise ValueError(f"index point must have shape ({self.dim},); got {x.shape}")
        n = self._n
        if n == self._p.shape[0]:
            self._p = np.concatenate([self._p, np.empty_like(self._p)])
        self._p[n] = x
        self._n = n + 1
        return x, n

    def _candidates(self, x: np.ndarray, k: int) -> np.ndarray:  # pragma: no cover - abstract
        """Distinct ids, a superset of the k nearest (ties at the k-th included)."""
        raise NotImplementedError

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


class ExactIndex(StoredPoints):
    """Points in ``dim`` dimensions, ids 0, 1, ... in insertion order."""

    def __init__(self, dim: int, use_tree: bool | None = None, capacity: int = 1024):
        super().__init__(dim, capacity)
        self.use_tree = dim <= TREE_MAX_DIM if use_tree is None else bool(use_tree)
        # the filter's copy: float32, one row per dimension, and |p|^2; made at the first
        # query (an index that is only filled, a deferred interest model's, needs none)
        self._pt: np.ndarray | None = None
        self._sq: np.ndarray | None = None
        self._sq_max = 0.0
        # tree mode: [0, _nb) in the bulk tree, [_nb, _nr) in the recent tree, then the buffer
        self._trees: list[tuple[cKDTree, int]] = []     # (tree, id of its first point)
        self._nb = 0
        self._nr = 0

    def add(self, x) -> int:
        x, n = self._append(x)
        if self._pt is not None:
            if n == self._pt.shape[1]:
                self._pt = np.concatenate([self._pt, np.empty_like(self._pt)], axis=1)
                self._sq = np.concatenate([self._sq, np.empty_like(self._sq)])
            x32 = x.astype(np.float32)
            self._pt[:, n] = x32
            self._sq[n] = x32 @ x32
            sq = float(x @ x)
            if sq > self._sq_max:
                self._sq_max = sq
        if self.use_tree and self._n - self._nr >= BUFFER:
            self._rebuild()
        return n

    def _rebuild(self) -> None:
        n = self._n
        build = lambda a, b: (cKDTree(self._p[a:b].copy(), balanced_tree=False, compact_nodes=False), a)
        if n - self._nb > self._nb // RECENT_FRACTION:
            self._nb = self._nr = n       # everything into the bulk tree
            self._trees = [build(0, n)]
        else:                             # keep the bulk tree, rebuild the recent one
            self._nr = n
            self._trees = [self._trees[0], build(self._nb, n)]

    # -- candidates: a superset of the answer, never missing a point of it ----------------

    def _scan_copy(self) -> None:
        """The filter's float32 copy of the points stored so far (``add`` keeps it up)."""
        n, p = self._n, self._p[: self._n]
        self._pt = np.empty((self.dim, self._p.shape[0]), dtype=np.float32)
        self._pt[:, :n] = p.T
        self._sq = np.empty(self._p.shape[0], dtype=np.float32)
        self._sq[:n] = np.einsum("ji,ji->i", self._pt[:, :n], self._pt[:, :n])
        self._sq_max = float(np.einsum("ij,ij->i", p, p).max()) if n else 0.0

    def _filter(self, x: np.ndarray, k: int) -> np.ndarray:
        """Ids whose approximate squared distance is within a safe margin of the k-th."""
        if self._pt is None:
            self._scan_copy()
        n = self._n
        x32 = x.astype(np.float32)
        approx = np.einsum("j,ji->i", x32, self._pt[:, :n])   # numpy loops, not BLAS
        approx *= -2.0
        approx += self._sq[:n]
        xx = float(x @ x)
        # |approx + |x|^2 - exact| < (dim + 7) eps32 (|p| + |x|)^2: the rounding of the
        # points and x to float32 and of the dim-term float32 sums; 8x that as margin
        bound = 8.0 * (self.dim + 7) * _EPS32 * (np.sqrt(self._sq_max) + np.sqrt(xx)) ** 2
        if k == 1:
            ref = float(approx.min())
        else:
            ref = float(np.partition(approx, k - 1)[k - 1])
        return np.flatnonzero(approx <= ref + 2.0 * bound + _REL * max(ref + xx, 0.0))

    def _candidates(self, x: np.ndarray, k: int) -> np.ndarray:
        if not self.use_tree:
            return self._filter(x, k)
        parts = [np.arange(self._nr, self._n)]    # the buffer: all of it, exact below
        for tree, first in self._trees:
            kk = min(k + 1, tree.n)
            d, ids = tree.query(x, k=kk)
            d, ids = np.atleast_1d(d), np.atleast_1d(ids)
            kth = d[min(k, kk) - 1]
            if kk <= k:
                pass                             # the tree holds k or fewer points
            elif d[k] > kth * (1 + _REL) + 1e-300:
                ids = ids[:k]                    # the (k+1)-th is clearly farther
            else:                                # a (near-)tie at the k-th: take them all
                ids = np.asarray(tree.query_ball_point(x, kth * (1 + _REL) + 1e-300), dtype=np.intp)
            parts.append(ids + first)
        return np.concatenate(parts)

    # -- exact answers ---------------------------------------------------------------------

    def knn(self, x, k: int) -> np.ndarray:
        """Ids of the k nearest points (all if fewer), by (exact distance, id)."""
        if self._n == 0:
            return np.empty(0, dtype=np.intp)
        x = np.asarray(x, dtype=float)
        k = min(int(k), self._n)
        cand = self._candidates(x, k)            # distinct ids (disjoint parts)
        d = sqdist(self._p[cand], x)
        order = np.lexsort((cand, d))[:k]
        return cand[order]
