"""Exact k nearest neighbours, for a batch of stored points, among the points stored
before each: what ``ExactIndex.knn(points[j], k)`` answers just before point j is added.

An interest model whose interest no rule reads (``Learner.defers_interest``) may score its
goals late, many at a time: goal j's expected competence is the mean over its k nearest
earlier goals. One query at a time, a scan of 100 000 stored points is a matrix-vector
product, bound by memory. A block of queries against a chunk of points is a matrix
product (BLAS), bound by arithmetic: about 4x less time per (query, point) pair.

The answers are exact and have ``knn``'s tie order. The float32 product is only a filter
with a rigorous error margin (as in ``ExactIndex._filter``): a row's k-th smallest value
over some earlier points bounds the k-th distance from above, so every point within that
bound plus twice the margin is kept; the k-th smallest of those values bounds it again,
tighter; and the final choice is by (exact distance, id), the distances computed
row by row as ``sqdist`` computes them.
"""
from __future__ import annotations

import numpy as np

from .nn_index import _EPS32, _REL, sqdist

BLOCK = 64           # queries per matrix product
CHUNK = 4096         # stored points per matrix product
SAMPLE = 4096        # the points just before a block, for the first bound on the k-th


def _hits(mask: np.ndarray) -> np.ndarray:
    """``np.flatnonzero`` of a sparse boolean array whose size is a multiple of 8: the
    nonzero 8-byte words first, then the bytes of those only."""
    words = np.flatnonzero(mask.view(np.uint64))
    inside = np.flatnonzero(mask.reshape(-1, 8)[words])
    return words[inside // 8] * 8 + inside % 8


def prefix_knn(points: np.ndarray, queries, k: int) -> np.ndarray:
    """(len(queries), k) ids: row r holds the k nearest of ``points[:j]`` to ``points[j]``,
    j = ``queries[r]``, ordered by (exact squared distance, id).

    ``points``: (n, d) float64; ``queries``: ascending indices with k < j < n.
    """
    out = np.empty((len(queries), int(k)), dtype=np.intp)
    r = 0
    for block in prefix_knn_blocks(points, queries, k):
        out[r:r + len(block)] = block
        r += len(block)
    return out


def prefix_knn_blocks(points: np.ndarray, queries, k: int):
    """``prefix_knn``, a block of rows at a time (the memory of one block, not of all)."""
    points = np.asarray(points, dtype=float)
    queries = np.asarray(queries, dtype=np.intp)
    k = int(k)
    if len(queries) == 0:
        return
    if k < 1 or queries[0] <= k or queries[-1] >= len(points) or (np.diff(queries) <= 0).any():
        raise ValueError(f"prefix_knn: queries must ascend strictly within ({k}, {len(points)}) for k = {k}")
    if len(queries) < BLOCK:           # a few (a reader every iteration): no float32 copy
        for j in queries.tolist():
            yield _one(points, j, k)[None]
        return
    n, d = queries[-1], points.shape[1]
    # (points, |p|^2) in float32, so that one product gives |p|^2 - 2 p.x
    stored = np.empty((n, d + 1), dtype=np.float32)
    stored[:, :d] = points[:n]
    stored[:, d] = np.einsum("ij,ij->i", stored[:, :d], stored[:, :d])
    p_max = float(np.sqrt(np.einsum("ij,ij->i", points[:n], points[:n]).max()))
    products = np.empty(BLOCK * max(CHUNK, SAMPLE), dtype=np.float32)
    masks = np.empty(BLOCK * CHUNK + 8, dtype=bool)         # + 8: whole words for _hits
    for r0 in range(0, len(queries), BLOCK):
        yield _block(points, stored, queries[r0:r0 + BLOCK], k, p_max, products, masks)


def _one(points: np.ndarray, j: int, k: int) -> np.ndarray:
    """The k nearest of points[:j] to points[j] by (sqdist, id), from every distance."""
    dist = sqdist(points[:j], points[j])
    cand = np.flatnonzero(dist <= np.partition(dist, k - 1)[k - 1])
    return cand[np.lexsort((cand, dist[cand]))][:k]


def _block(points, stored, js, k, p_max, products, masks) -> np.ndarray:
    B, d = len(js), points.shape[1]
    a, b = int(js[0]), int(js[-1])       # every row sees [0, a); row r sees [a, js[r]) too
    x = points[js]
    xx = np.einsum("ij,ij->i", x, x)
    q = np.empty((B, d + 1), dtype=np.float32)
    q[:, :d] = x
    q[:, :d] *= -2.0
    q[:, d] = 1.0
    # |float32 (|p|^2 - 2 p.x) - exact| < (d + 8) eps32 (|p| + |x|)^2: the rounding of the
    # points and x, of |p|^2 and of the (d + 1)-term sums; 8x that as margin
    bound = 8.0 * (d + 8) * _EPS32 * (p_max + np.sqrt(xx)) ** 2

    def limit(ref):                      # float32, never below the float64 limit
        lim = ref + 2.0 * bound + _REL * np.maximum(ref + xx, 0.0)
        return np.nextafter(lim.astype(np.float32), np.float32(np.inf))

    def product(c0, c1):
        w = c1 - c0
        return np.matmul(q, stored[c0:c1].T, out=products[:B * w].reshape(B, w))

    s0 = max(0, a - SAMPLE)                               # a > k: at least k points
    lim = limit(np.partition(product(s0, a), k - 1, axis=1)[:, k - 1].astype(float))
    rows, cols, approx = [], [], []

    def keep(c0, c1):
        A = product(c0, c1)
        size = A.size + (-A.size) % 8
        mask = masks[:size]
        mask[A.size:] = False
        hit = np.less_equal(A, lim[:, None], out=mask[:A.size].reshape(A.shape))
        if c1 > a:                        # row r sees the block's points before js[r] only
            hit &= np.arange(c0, c1)[None, :] < js[:, None]
        flat = _hits(mask)
        w = c1 - c0
        rows.append(flat // w)
        cols.append(flat % w + c0)
        approx.append(A.reshape(-1)[flat])

    for c0 in range(0, b, CHUNK):
        keep(c0, min(b, c0 + CHUNK))
    rows, cols, approx = np.concatenate(rows), np.concatenate(cols), np.concatenate(approx)
    # the k-th smallest value among each row's candidates: a tighter bound, same margin
    order = np.argsort(rows.astype(np.int16), kind="stable")
    rows, cols, approx = rows[order], cols[order], approx[order]
    counts = np.bincount(rows, minlength=B)
    starts = np.cumsum(counts) - counts
    padded = np.full((B, int(counts.max())), np.inf, dtype=np.float32)
    padded[rows, np.arange(len(rows)) - starts[rows]] = approx
    lim2 = limit(np.partition(padded, k - 1, axis=1)[:, k - 1].astype(float))
    near = approx <= lim2[rows]
    rows, cols = rows[near], cols[near]
    dist = sqdist(points[cols], x[rows])                  # each row against its own query
    order = np.lexsort((cols, dist, rows))
    rows, cols = rows[order], cols[order]
    counts = np.bincount(rows, minlength=B)
    starts = np.cumsum(counts) - counts
    return cols[starts[:, None] + np.arange(k)]
