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

from ..compiled import compiled_in_use, kernel, kernels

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
        if getattr(self, "_compiled_exact", False):
            cand = np.ascontiguousarray(cand, dtype=np.int64)
            ids, dmin = np.empty(cand.shape[0], dtype=np.int64), np.empty(1)
            count = kernels(__name__)._exact_nearest(self._p, cand, x, ids, dmin)
            return ids[:count], float(dmin[0])
        d = sqdist(self._p[cand], x)
        dmin = d.min()
        ids = cand[d == dmin]
        if ids.shape[0] > 1:
            ids = np.unique(ids)
        return ids, float(dmin)


class ExactIndex(StoredPoints):
    """Points in ``dim`` dimensions, ids 0, 1, ... in insertion order."""

    def __init__(self, dim: int, use_tree: bool | None = None, capacity: int = 1024,
                 compiled: bool | None = None):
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
        # tree mode, compiled (``compiled``: by default where the kernels are): (perm,
        # nodes, boxes) of the bulk and the recent tree, instead of scipy's
        use = compiled_in_use(__name__) if compiled is None else bool(compiled)
        self._compiled = self.use_tree and use
        self._compiled_scan = not self.use_tree and use
        self._compiled_exact = use
        self._approx: np.ndarray | None = None       # the compiled scan's float32 scratch
        self._ktrees = [_empty_tree(self.dim), _empty_tree(self.dim)]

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

    @property
    def n_trees(self) -> int:
        """How many trees tree mode holds now (0 before the first rebuild)."""
        if self._compiled:
            return sum(1 for perm, _, _ in self._ktrees if perm.shape[0])
        return len(self._trees)

    def _rebuild(self) -> None:
        n = self._n
        if self._compiled:
            if n - self._nb > self._nb // RECENT_FRACTION:
                self._nb = self._nr = n
                self._ktrees = [_build_tree(self._p, 0, n), _empty_tree(self.dim)]
            else:
                self._nr = n
                self._ktrees[1] = _build_tree(self._p, self._nb, n)
            return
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
        if self._compiled:                        # (``nearest`` in tree mode: not on a hot path)
            return np.arange(self._n)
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

    def _scan_ready(self) -> np.ndarray:
        """The compiled scan's inputs kept up (the float32 copy, a scratch as long)."""
        if self._pt is None:
            self._scan_copy()
        if self._approx is None or self._approx.shape[0] < self._pt.shape[1]:
            self._approx = np.empty(self._pt.shape[1], dtype=np.float32)
            self._tied_ids = np.empty(self._pt.shape[1], dtype=np.int64)
        return self._approx

    def nearest(self, x) -> tuple[np.ndarray, float]:
        if not self._compiled_scan or self._n == 0:
            return super().nearest(x)
        x = np.ascontiguousarray(x, dtype=float)
        approx, dmin = self._scan_ready(), np.empty(1)
        count = kernels(__name__)._scan_nearest(self._pt, self._sq, self._p, self._n, x, self._sq_max,
                                                approx, self._tied_ids, dmin)
        return self._tied_ids[:count].copy(), float(dmin[0])

    def knn(self, x, k: int) -> np.ndarray:
        """Ids of the k nearest points (all if fewer), by (exact distance, id)."""
        if self._n == 0:
            return np.empty(0, dtype=np.intp)
        x = np.asarray(x, dtype=float)
        k = min(int(k), self._n)
        if self._compiled_scan:
            x = np.ascontiguousarray(x)
            out, approx = np.empty(k, dtype=np.int64), self._scan_ready()
            kernels(__name__)._scan_knn(self._pt, self._sq, self._p, self._n, x, self._sq_max, k, approx, out)
            return out
        if self._compiled:
            out = np.empty(k, dtype=np.int64)
            (p0, n0, b0), (p1, n1, b1) = self._ktrees
            kernels(__name__)._knn(self._p, x, k, p0, n0, b0, p1, n1, b1, self._nr, self._n, out)
            return out
        cand = self._candidates(x, k)            # distinct ids (disjoint parts)
        d = sqdist(self._p[cand], x)
        order = np.lexsort((cand, d))[:k]
        return cand[order]


# -- compiled tree mode -------------------------------------------------------------------
# The same answers as the scipy trees above (every query is exact), without Python around
# each query: a KD-tree per part (median splits on the widest coordinate, leaves of LEAF
# points, a bounding box per node), searched for the k best by (exact distance, id) with a
# box test that can only visit more nodes than needed, never fewer.

LEAF = 16
SCAN_TILE = 64       # points per vectorised pass of a compiled nearest scan
_PRUNE = 1e-9        # a node is skipped only when its box is this much farther than the k-th


@kernel(inline=True)
def _sqdist_one(p: np.ndarray, i: int, x: np.ndarray) -> float:
    """``sqdist``'s number for row i of p: numpy's sum of the d squared differences (one
    sum for d < 8, eight interleaved ones then the rest from d = 8 on), in scalars."""
    d = x.shape[0]
    if d < 8:
        s = 0.0
        for j in range(d):
            v = p[i, j] - x[j]
            s += v * v
        return s
    v0, v1, v2, v3 = p[i, 0] - x[0], p[i, 1] - x[1], p[i, 2] - x[2], p[i, 3] - x[3]
    v4, v5, v6, v7 = p[i, 4] - x[4], p[i, 5] - x[5], p[i, 6] - x[6], p[i, 7] - x[7]
    r0, r1, r2, r3, r4, r5, r6, r7 = v0 * v0, v1 * v1, v2 * v2, v3 * v3, v4 * v4, v5 * v5, v6 * v6, v7 * v7
    j = 8
    while j < d - d % 8:
        v0, v1, v2, v3 = p[i, j] - x[j], p[i, j + 1] - x[j + 1], p[i, j + 2] - x[j + 2], p[i, j + 3] - x[j + 3]
        v4, v5, v6, v7 = p[i, j + 4] - x[j + 4], p[i, j + 5] - x[j + 5], p[i, j + 6] - x[j + 6], p[i, j + 7] - x[j + 7]
        r0, r1, r2, r3 = r0 + v0 * v0, r1 + v1 * v1, r2 + v2 * v2, r3 + v3 * v3
        r4, r5, r6, r7 = r4 + v4 * v4, r5 + v5 * v5, r6 + v6 * v6, r7 + v7 * v7
        j += 8
    s = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while j < d:
        v = p[i, j] - x[j]
        s += v * v
        j += 1
    return s


@kernel("i8(f8[:, :], i8, i8, i8[:], i8[:, :], f8[:, :, :])")
def _tree_build(p, first, stop, perm, nodes, boxes) -> int:
    """A KD-tree over rows [first, stop) of p: ``perm`` (stop - first) holds the rows in
    leaf order; node i is ``nodes[i] = (start, end, left, right)`` into perm (left = -1
    at a leaf) and ``boxes[i] = (low, high)`` of its points. Returns the node count."""
    for i in range(stop - first):
        perm[i] = first + i
    d = p.shape[1]
    stack = np.empty((128, 2), dtype=np.int64)
    stack[0, 0], stack[0, 1] = 0, 0          # (node, unused)
    nodes[0, 0], nodes[0, 1] = 0, stop - first
    n_nodes, top = 1, 1
    while top > 0:
        top -= 1
        node = stack[top, 0]
        s, e = nodes[node, 0], nodes[node, 1]
        for j in range(d):
            lo, hi = np.inf, -np.inf
            for t in range(s, e):
                v = p[perm[t], j]
                lo = min(lo, v)
                hi = max(hi, v)
            boxes[node, 0, j], boxes[node, 1, j] = lo, hi
        nodes[node, 2] = nodes[node, 3] = -1
        if e - s <= LEAF:
            continue
        widest, span = 0, -1.0
        for j in range(d):
            w = boxes[node, 1, j] - boxes[node, 0, j]
            if w > span:
                widest, span = j, w
        if span <= 0.0:
            continue                          # identical points: one leaf
        keys = np.empty(e - s)
        for t in range(s, e):
            keys[t - s] = p[perm[t], widest]
        order = np.argsort(keys, kind="mergesort")
        part = perm[s:e].copy()
        for t in range(e - s):
            perm[s + t] = part[order[t]]
        mid = s + (e - s) // 2
        for child, (cs, ce) in enumerate(((s, mid), (mid, e))):
            nodes[n_nodes, 0], nodes[n_nodes, 1] = cs, ce
            nodes[node, 2 + child] = n_nodes
            stack[top, 0] = n_nodes
            top += 1
            n_nodes += 1
    return n_nodes


@kernel(inline=True)
def _offer(dist, ids, count, k, d, i) -> int:
    """Insert (d, i) among the ``count`` best kept in (dist, ids), sorted by (distance, id),
    keeping at most k. Returns the new count. Callers first drop a d above ``_worst``
    themselves: the same test, much cheaper in their loop than a call that makes it."""
    if count == k and (d > dist[k - 1] or (d == dist[k - 1] and i > ids[k - 1])):
        return count
    at = count if count < k else k - 1
    while at > 0 and (dist[at - 1] > d or (dist[at - 1] == d and ids[at - 1] > i)):
        if at < k:
            dist[at], ids[at] = dist[at - 1], ids[at - 1]
        at -= 1
    dist[at], ids[at] = d, i
    return min(count + 1, k)


@kernel(inline=True)
def _worst(dist, count, k) -> float:
    """The distance above which ``_offer`` keeps nothing: the k-th kept, inf before k."""
    return dist[k - 1] if count == k else np.inf


@kernel(inline=True)
def _box_gap(boxes, node, x) -> float:
    """Squared distance from x to node's bounding box (0 inside)."""
    gap = 0.0
    for j in range(x.shape[0]):
        g = boxes[node, 0, j] - x[j]
        if g < 0.0:
            g = x[j] - boxes[node, 1, j]
        if g > 0.0:
            gap += g * g
    return gap


@kernel
def _tree_search(p, x, perm, nodes, boxes, dist, ids, count, k) -> int:
    """Offer every point of the tree that can be among the k best to (dist, ids): depth
    first, the child whose box is nearer x first, a node skipped when its box is farther
    than the k-th best by more than ``_PRUNE`` (each box's gap computed once, when its
    parent is opened)."""
    stack = np.empty(128, dtype=np.int64)
    gaps = np.empty(128)
    stack[0], gaps[0] = 0, _box_gap(boxes, 0, x)
    top = 1
    worst = _worst(dist, count, k)
    while top > 0:
        top -= 1
        node = stack[top]
        if gaps[top] > worst * (1.0 + _PRUNE):
            continue
        left = nodes[node, 2]
        if left < 0:
            for t in range(nodes[node, 0], nodes[node, 1]):
                i = perm[t]
                di = _sqdist_one(p, i, x)
                if di <= worst:
                    count = _offer(dist, ids, count, k, di, i)
                    worst = _worst(dist, count, k)
            continue
        right = nodes[node, 3]
        gl, gr = _box_gap(boxes, left, x), _box_gap(boxes, right, x)
        if gr < gl:                       # the nearer child last on the stack: searched first
            stack[top], gaps[top], stack[top + 1], gaps[top + 1] = left, gl, right, gr
        else:
            stack[top], gaps[top], stack[top + 1], gaps[top + 1] = right, gr, left, gl
        top += 2
    return count


@kernel("i8(f8[:, :], f8[:], i8, i8[:], i8[:, :], f8[:, :, :], i8[:], i8[:, :], f8[:, :, :], i8, i8, i8[:])")
def _knn(p, x, k, perm0, nodes0, boxes0, perm1, nodes1, boxes1, buffer_start, n, out) -> int:
    """The k nearest rows of p[:n] to x by (exact distance, id) into ``out``: the bulk tree
    (perm0, nodes0, boxes0), the recent one (perm1...; an empty perm1 when there is none)
    and the rows [buffer_start, n) scanned. Returns how many (min(k, n))."""
    dist = np.empty(k)
    ids = np.empty(k, dtype=np.int64)
    count, worst = 0, np.inf
    for i in range(buffer_start, n):
        di = _sqdist_one(p, i, x)
        if di <= worst:
            count = _offer(dist, ids, count, k, di, i)
            worst = _worst(dist, count, k)
    if perm0.shape[0]:
        count = _tree_search(p, x, perm0, nodes0, boxes0, dist, ids, count, k)
    if perm1.shape[0]:
        count = _tree_search(p, x, perm1, nodes1, boxes1, dist, ids, count, k)
    for j in range(count):
        out[j] = ids[j]
    return count


def _empty_tree(dim: int):
    return (np.empty(0, dtype=np.int64), np.zeros((1, 4), dtype=np.int64), np.zeros((1, 2, dim)))


def _build_tree(p: np.ndarray, first: int, stop: int):
    """The compiled tree over rows [first, stop) of p: (perm, nodes, boxes)."""
    m = stop - first
    size = 4 * (m // LEAF) + 8
    perm = np.empty(m, dtype=np.int64)
    nodes = np.empty((size, 4), dtype=np.int64)
    boxes = np.empty((size, 2, p.shape[1]))
    used = kernels(__name__)._tree_build(p, first, stop, perm, nodes, boxes)
    return perm, nodes[:used], boxes[:used]


# -- compiled scan mode ---------------------------------------------------------------------
# ``_filter`` and the exact choice after it in one pass each: the float32 filter summed
# coordinate by coordinate from |p|^2 (another order of the same float32 terms than the
# einsum's; the margin is doubled for it), then the exact ``sqdist`` of the candidates.
# Their arrays are C-contiguous (``::1``), which lets the compiler vectorise the filter's
# loop; the compiled functions do not check it: the callers pass such arrays.

@kernel
def _scan_filter(pt, sq, n, x, approx) -> None:
    """approx[:n] = |p|^2 - 2 p.x in float32, from the transposed float32 copy pt."""
    for i in range(n):
        approx[i] = sq[i]
    for j in range(x.shape[0]):
        c = np.float32(-2.0) * np.float32(x[j])
        for i in range(n):
            approx[i] += c * pt[j, i]


@kernel
def _scan_margin(ref, x, sq_max) -> float:
    """The filter's limit above its reference value ref (the least or the k-th approx)."""
    xx = 0.0
    for j in range(x.shape[0]):
        xx += x[j] * x[j]
    bound = 16.0 * (x.shape[0] + 7) * _EPS32 * (np.sqrt(sq_max) + np.sqrt(xx)) ** 2
    return ref + 2.0 * bound + _REL * max(ref + xx, 0.0)


@kernel(inline=True)
def _keep_least(d, i, best, count, ids):
    """Row i at exact distance d, offered to the rows kept at the least distance ``best``
    (``count`` of them in ids): returns the new (best, count)."""
    if d < best:
        best, count = d, 0
    if d == best:
        ids[count] = i
        count += 1
    return best, count


@kernel("i8(f4[:, ::1], f4[::1], f8[:, ::1], i8, f8[::1], f8, f4[::1], i8[::1], f8[::1])")
def _scan_nearest(pt, sq, p, n, x, sq_max, approx, ids, dmin) -> int:
    """Every row of p[:n] at the exact minimum of ``sqdist`` to x, ascending, into ids;
    that minimum into dmin[0]. Returns how many. The filter a tile at a time
    (``_scan_tile``): the values within the margin of the least so far are kept (ids,
    approx: scratch as long as p) and the limit lowered as they come; then the kept ones
    within the last limit, by exact distance."""
    c = np.empty(x.shape[0], dtype=np.float32)
    for j in range(x.shape[0]):
        c[j] = np.float32(-2.0) * np.float32(x[j])
    tile = np.empty(SCAN_TILE, dtype=np.float32)
    best, limit, kept = np.inf, np.inf, 0
    for t0 in range(0, n, SCAN_TILE):
        m = min(SCAN_TILE, n - t0)
        if not _scan_tile(pt, sq, t0, m, c, limit, tile):
            continue
        for i in range(m):
            v = np.float64(tile[i])
            if v <= limit:
                ids[kept], approx[kept] = t0 + i, tile[i]
                kept += 1
                if v < best:
                    best = v
                    limit = _scan_margin(best, x, sq_max)
    nearest, count = np.inf, 0
    for e in range(kept):                    # ids[e] is read before ids[count <= e] is written
        if np.float64(approx[e]) <= limit:
            i = ids[e]
            nearest, count = _keep_least(_sqdist_one(p, i, x), i, nearest, count, ids)
    dmin[0] = nearest
    return count


@kernel
def _scan_tile(pt, sq, t0, m, c, limit, tile) -> bool:
    """tile[:m] = ``_scan_filter``'s values of the points t0 .. t0 + m of (pt, sq), summed
    in its order (c: its float32 coefficients -2 x); whether any is at most ``limit``.
    Unsigned indices: loops the compiler vectorises."""
    base, width = np.uint64(t0), np.uint64(m)
    for i in range(width):
        tile[i] = sq[base + i]
    for j in range(c.shape[0]):
        cj = c[j]
        for i in range(width):
            tile[i] += cj * pt[j, base + i]
    hit = False
    for i in range(width):
        hit |= np.float64(tile[i]) <= limit
    return hit


@kernel("i8(f4[:, ::1], f4[::1], f8[:, ::1], i8, f8[::1], f8, i8, f4[::1], i8[::1])")
def _scan_knn(pt, sq, p, n, x, sq_max, k, approx, out) -> int:
    """The k nearest rows of p[:n] to x by (exact distance, id) into out. Returns
    min(k, n)."""
    _scan_filter(pt, sq, n, x, approx)
    top = np.empty(k)
    ids = np.empty(k, dtype=np.int64)
    count, worst = 0, np.inf
    for i in range(n):                       # the k least approx values: the k-th
        a = np.float64(approx[i])
        if a <= worst:
            count = _offer(top, ids, count, k, a, i)
            worst = _worst(top, count, k)
    limit = _scan_margin(top[count - 1], x, sq_max)
    dist = np.empty(k)
    count, worst = 0, np.inf
    for i in range(n):
        if approx[i] <= limit:
            di = _sqdist_one(p, i, x)
            if di <= worst:
                count = _offer(dist, ids, count, k, di, i)
                worst = _worst(dist, count, k)
    for j in range(count):
        out[j] = ids[j]
    return count


@kernel("i8(f8[:, :], i8[:], f8[:], i8[:], f8[:])")
def _exact_nearest(p, cand, x, ids, dmin) -> int:
    """Among the rows ``cand`` of p, those at the exact minimum of ``sqdist`` to x, ascending
    and distinct, into ids; that minimum into dmin[0]. Returns how many."""
    best, count = np.inf, 0
    for c in range(cand.shape[0]):
        best, count = _keep_least(_sqdist_one(p, cand[c], x), cand[c], best, count, ids)
    if count > 1:
        distinct = np.unique(ids[:count])
        count = distinct.shape[0]
        ids[:count] = distinct
    dmin[0] = best
    return count
