"""Exact k nearest neighbours, for a batch of stored points, among the points stored
before each: what ``ExactIndex.knn(points[j], k)`` answers just before point j is added.

An interest model whose interest no rule reads (``Learner.defers_interest``) may score its
goals late, many at a time: goal j's expected competence is the mean over its k nearest
earlier goals. One query at a time, a scan of 100 000 stored points is a matrix-vector
product, bound by memory. A block of queries against a chunk of points is a matrix
product (BLAS), bound by arithmetic: about 4x less time per (query, point) pair.

Faster still, for goals of up to 15 dimensions where the kernels are compiled: one
compiled pass (``_fused_block``) computes the same float32 values tile by tile, 256 points
at a time kept in the processor's first cache across a block's queries, 16 lanes each
(the coordinates, zeros, then |p|^2) in vector instructions, and keeps only the values
below each row's limit, tightening the limit as it goes: neither the (queries x points)
products nor their masks are ever written out. About half the time per pair again
(docs/speed.md).

The answers are exact and have ``knn``'s tie order. The float32 values are only a filter
with a rigorous error margin (as in ``ExactIndex._filter``): a row's k-th smallest value
over some earlier points bounds the k-th distance from above, so every point within that
bound plus twice the margin is kept; the k-th smallest of those values bounds it again,
tighter; and the final choice is by (exact distance, id), the distances computed
row by row as ``sqdist`` computes them. Which filter ran changes no answer.
"""
from __future__ import annotations

import numpy as np

from ..compiled import compiled_in_use, kernel, kernels
from .nn_index import _EPS32, _REL, _offer, _sqdist_one, _worst, sqdist

BLOCK = 64           # queries per matrix product
CHUNK = 4096         # stored points per matrix product
SAMPLE = 4096        # the points just before a block, for the first bound on the k-th
LANES = 16           # the fused filter's values: up to 15 coordinates, then |p|^2
TILE = 256           # its points per tile: 16 x 256 float32, 16 KB
SUB = 64             # the values of a tile looked at one by one only where one is kept
ROOM = 16            # its first room for kept values: per query row, this many times k
FUSED = True         # the fused filter where it applies (tests compare the two)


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
    p_max = float(np.sqrt(np.einsum("ij,ij->i", points[:n], points[:n]).max()))
    if FUSED and d < LANES and compiled_in_use(__name__):
        points = np.ascontiguousarray(points)
        tiles, buffers = _tiles(points, n), _Buffers(k)
        for r0 in range(0, len(queries), BLOCK):
            yield _fused(points, tiles, queries[r0:r0 + BLOCK], k, p_max, buffers)
        return
    # (points, |p|^2) in float32, so that one product gives |p|^2 - 2 p.x
    stored = np.empty((n, d + 1), dtype=np.float32)
    stored[:, :d] = points[:n]
    stored[:, d] = np.einsum("ij,ij->i", stored[:, :d], stored[:, :d])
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
    bound = _margin(d, p_max, xx)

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
    return _exact_order(points, x, rows[near], cols[near], k)


def _margin(d: int, p_max: float, xx: np.ndarray) -> np.ndarray:
    """|float32 (|p|^2 - 2 p.x) - exact| < (d + 8) eps32 (|p| + |x|)^2: the rounding of the
    points and x, of |p|^2 and of the (d + 1)-term sums, in any order, fused or not; 8x
    that as margin."""
    return 8.0 * (d + 8) * _EPS32 * (p_max + np.sqrt(xx)) ** 2


def _exact_order(points, x, rows, cols, k) -> np.ndarray:
    """Each row's k first candidates by (exact squared distance, id): the rows' answers."""
    dist = sqdist(points[cols], x[rows])                  # each row against its own query
    order = np.lexsort((cols, dist, rows))
    rows, cols = rows[order], cols[order]
    counts = np.bincount(rows, minlength=len(x))
    starts = np.cumsum(counts) - counts
    return cols[starts[:, None] + np.arange(k)]


# -- the fused filter ----------------------------------------------------------------------

def _tiles(points: np.ndarray, n: int) -> np.ndarray:
    """points[:n] in float32 as tiles of TILE points, each LANES rows of TILE values (the
    coordinates, zero rows, |p|^2 last), flat: the layout the compiled pass reads."""
    d = points.shape[1]
    count = -(-n // TILE)
    tiles = np.zeros((count, LANES, TILE), dtype=np.float32)
    column = np.zeros(count * TILE, dtype=np.float32)
    sq = np.zeros(count * TILE, dtype=np.float32)
    for j in range(d):
        column[:n] = points[:n, j]
        sq += column * column
        tiles[:, j, :] = column.reshape(count, TILE)
    tiles[:, LANES - 1, :] = sq.reshape(count, TILE)
    return tiles.reshape(-1)


class _Buffers:
    """The compiled pass's output (each kept value's row, point and value), grown when a
    block keeps more than they hold, and a tile's values and bits for each row."""

    def __init__(self, k: int):
        self.grow(BLOCK * ROOM * k)
        self.values = np.empty(BLOCK * TILE, dtype=np.float32)
        self.bits = np.empty(BLOCK, dtype=np.int64)

    def grow(self, size: int) -> None:
        self.rows = np.empty(size, dtype=np.int32)
        self.cols = np.empty(size, dtype=np.int64)
        self.vals = np.empty(size, dtype=np.float32)


def _fused(points, tiles, js, k, p_max, buffers) -> np.ndarray:
    B, d = len(js), points.shape[1]
    x = points[js]
    xx = np.einsum("ij,ij->i", x, x)
    q = np.zeros((B, LANES), dtype=np.float32)
    q[:, :d] = x
    q[:, :d] *= -2.0
    q[:, LANES - 1] = 1.0
    slack = 2.0 * _margin(d, p_max, xx)
    fused = kernels(__name__)._fused_block
    out, dist = np.empty((B, k), dtype=np.int64), np.empty((B, k))
    while True:
        top = np.full((B, k), np.inf, dtype=np.float32)
        lim = np.full(B, np.inf, dtype=np.float32)
        if fused(tiles, q, js, int(js[0]), int(js[-1]), top, lim, slack, xx, buffers.rows, buffers.cols,
                 buffers.vals, buffers.values, buffers.bits, points, x, dist, out) >= 0:
            return out.astype(np.intp, copy=False)
        buffers.grow(2 * len(buffers.rows))


# the offsets of a tile's rows, as unsigned constants: one base address, no index checks
(_R1, _R2, _R3, _R4, _R5, _R6, _R7, _R8, _R9, _R10, _R11, _R12, _R13, _R14,
 _R15) = (np.uint64(i * TILE) for i in range(1, LANES))
_SUB = np.uint64(SUB)


@kernel(fastmath=frozenset({"contract"}))
def _tile_values(tiles, base, c0, c1, a, js, q, lim, values, bits) -> None:
    """For each query row r, values[r TILE + i] = the float32 value |p|^2 - 2 p.x of the
    tile's point c0 + i (the points row r sees: before js[r], all of [0, a)); bit s of
    bits[r] set where one of its values s SUB .. (s + 1) SUB is at most lim[r]. Loops the
    compiler vectorises; it may fuse a multiply and an add (less rounding than the
    margin allows for)."""
    for r in range(q.shape[0]):
        hi = c1 if c1 <= a else min(c1, js[r])
        m = np.uint64(max(hi - c0, 0))
        x0, x1, x2, x3, x4, x5, x6, x7 = q[r, 0], q[r, 1], q[r, 2], q[r, 3], q[r, 4], q[r, 5], q[r, 6], q[r, 7]
        x8, x9, x10, x11, x12, x13, x14 = q[r, 8], q[r, 9], q[r, 10], q[r, 11], q[r, 12], q[r, 13], q[r, 14]
        x15, limit, out = q[r, 15], lim[r], np.uint64(r * TILE)
        found = 0
        for s in range(TILE // SUB):
            lo = np.uint64(s * SUB)
            if lo >= m:
                break
            hit = False
            for i in range(lo, min(lo + _SUB, m)):
                j = base + i
                v = (x0 * tiles[j] + x1 * tiles[j + _R1] + x2 * tiles[j + _R2] + x3 * tiles[j + _R3]
                     + x4 * tiles[j + _R4] + x5 * tiles[j + _R5] + x6 * tiles[j + _R6] + x7 * tiles[j + _R7]
                     + x8 * tiles[j + _R8] + x9 * tiles[j + _R9] + x10 * tiles[j + _R10] + x11 * tiles[j + _R11]
                     + x12 * tiles[j + _R12] + x13 * tiles[j + _R13] + x14 * tiles[j + _R14]
                     + x15 * tiles[j + _R15])
                values[out + i] = v
                hit |= v <= limit
            if hit:
                found |= 1 << s
        bits[r] = found


@kernel(inline=True)
def _insert(top, k, v) -> None:
    """v into the ascending k least values ``top`` (v below the last)."""
    i = k - 1
    while i > 0 and top[i - 1] > v:
        top[i] = top[i - 1]
        i -= 1
    top[i] = v


@kernel(inline=True)
def _limit(ref, slack, xx) -> np.float32:
    """The filter's float32 limit above the k-th value ``ref``, never below the float64
    limit ``ref + slack + REL max(ref + |x|^2, 0)``."""
    exact = ref + slack + _REL * max(ref + xx, 0.0)
    f = np.float32(exact)
    if f < exact:                            # up by at least one float32 step
        f = np.float32(f + abs(f) * 2.0 ** -22 + 1e-37)
    return f


@kernel("i8(f4[::1], f4[:, ::1], i8[::1], i8, i8, f4[:, ::1], f4[::1], f8[::1], f8[::1], i4[::1], i8[::1], f4[::1], f4[::1], i8[::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], i8[:, ::1])")
def _fused_block(tiles, q, js, a, b, top, lim, slack, xx, rows, cols, vals, values, bits, points, x,
                 dist, out) -> int:
    """out[r] = the k nearest of points[:js[r]] to x[r] = points[js[r]] by (exact distance,
    id), k = out.shape[1]. The filter keeps every point of tiles[:b] whose value for row r
    (it sees the points before js[r]; all of [0, a)) is at most that row's limit, as
    (row, point, value) in rows, cols, vals; the limit starts at lim[r] and follows the k
    least values kept (top[r], ascending). Then the kept points within each row's last
    limit are offered by exact distance (``dist``: scratch). Returns how many the filter
    kept, or -1 when they did not fit (rows is full: nothing in out is answered).
    ``values``: (rows x TILE) float32, ``bits``: one per row."""
    k = out.shape[1]
    count = 0
    for c0 in range(0, b, TILE):
        c1 = min(c0 + TILE, b)
        _tile_values(tiles, np.uint64((c0 // TILE) * LANES * TILE), c0, c1, a, js, q, lim, values, bits)
        for r in range(q.shape[0]):
            found = bits[r]
            if found == 0:
                continue
            hi = c1 if c1 <= a else min(c1, js[r])
            limit, best, at = lim[r], top[r], r * TILE
            for s in range(TILE // SUB):
                if not (found >> s) & 1:
                    continue
                for i in range(s * SUB, min((s + 1) * SUB, hi - c0)):
                    v = values[at + i]
                    if v > limit:
                        continue
                    if count == rows.shape[0]:
                        return -1
                    rows[count], cols[count], vals[count] = r, c0 + i, v
                    count += 1
                    if v < best[k - 1]:
                        _insert(best, k, v)
                        if best[k - 1] < np.inf:
                            limit = _limit(np.float64(best[k - 1]), slack[r], xx[r])
            lim[r] = limit
    starts = np.zeros(q.shape[0] + 1, dtype=np.int64)     # the kept entries row by row
    for e in range(count):
        starts[rows[e] + 1] += 1
    for r in range(q.shape[0]):
        starts[r + 1] += starts[r]
    order, fill = np.empty(count, dtype=np.int64), starts[:-1].copy()
    for e in range(count):
        order[fill[rows[e]]] = e
        fill[rows[e]] += 1
    for r in range(q.shape[0]):
        xr, dr, ids, limit, kept = x[r], dist[r], out[r], lim[r], 0
        for e in order[starts[r]:starts[r + 1]]:
            if vals[e] <= limit:
                d = _sqdist_one(points, cols[e], xr)
                if d <= _worst(dr, kept, k):
                    kept = _offer(dr, ids, kept, k, d, cols[e])
    return count
