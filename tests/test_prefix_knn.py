"""The batched k nearest earlier points (``prefix_knn``) answer what ``ExactIndex.knn``
answered one query at a time, ties and their order included."""
from types import SimpleNamespace

import numpy as np
import pytest

from hacob_mj.agent import prefix_knn as pk
from hacob_mj.agent.nn_index import ExactIndex
from hacob_mj.compiled import compiled_in_use


def one_at_a_time(points, queries, k):
    """ExactIndex.knn(points[j], k) just before point j is added, for each j of queries."""
    index, wanted, out = ExactIndex(points.shape[1]), set(int(j) for j in queries), {}
    for j, p in enumerate(points):
        if j in wanted:
            out[j] = index.knn(p, k)
        index.add(p)
    return np.array([out[int(j)] for j in queries])


@pytest.fixture
def small_blocks(monkeypatch):
    # several blocks, chunks and sample windows on small data: every seam is crossed
    monkeypatch.setattr(pk, "BLOCK", 32)
    monkeypatch.setattr(pk, "CHUNK", 104)
    monkeypatch.setattr(pk, "SAMPLE", 64)


@pytest.fixture(params=["fused", "products"])
def both_filters(request, monkeypatch):
    # the compiled fused filter (goals of up to 15 dimensions) and the matrix products
    monkeypatch.setattr(pk, "FUSED", request.param == "fused")
    if request.param == "fused":
        assert compiled_in_use(pk.__name__)


@pytest.mark.parametrize("dim", [2, 6, 15])
def test_every_query_answered_as_by_the_index(dim, small_blocks, both_filters):
    points = np.random.default_rng(dim).uniform(-1, 1, (1500, dim))
    queries = np.arange(21, 1500)
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), one_at_a_time(points, queries, 20))


def test_exact_ties_in_insertion_order(small_blocks, both_filters):
    # 3 values per coordinate in 3-D: 27 distinct points, each stored dozens of times
    points = np.random.default_rng(1).integers(-1, 2, (1200, 3)).astype(float) / 3
    queries = np.arange(30, 1200)
    got = pk.prefix_knn(points, queries, 20)
    np.testing.assert_array_equal(got, one_at_a_time(points, queries, 20))
    dist = ((points[got] - points[queries][:, None]) ** 2).sum(axis=2)
    same = dist[:, 1:] == dist[:, :-1]
    assert same.mean() > 0.5 and (got[:, 1:] > got[:, :-1])[same].all()   # equal: the earliest first


def test_sparse_queries_far_values_and_the_default_sizes(both_filters):
    rng = np.random.default_rng(2)
    points = rng.uniform(-1, 1, (3000, 9)) * 40 + 100           # far from the origin
    queries = np.sort(rng.choice(np.arange(21, 3000), 400, replace=False))
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), one_at_a_time(points, queries, 20))
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 1), one_at_a_time(points, queries, 1))


def test_candidates_differing_below_float32_resolution(small_blocks, both_filters):
    # points whose distances to the query differ by less than float32 can tell apart
    rng = np.random.default_rng(3)
    base = rng.uniform(-1, 1, 15)
    points = base + rng.uniform(-1, 1, (600, 15)) * 1e-9
    queries = np.arange(21, 600)
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), one_at_a_time(points, queries, 20))


def test_a_few_queries_answered_from_every_distance(small_blocks):
    # fewer queries than a block (a reader every iteration) take the float64 path
    points = np.random.default_rng(4).integers(-2, 3, (900, 4)).astype(float)    # ties
    for queries in ([21], [400, 899], list(range(500, 531))):
        assert len(queries) < pk.BLOCK
        np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), one_at_a_time(points, queries, 20))


def test_bad_queries_are_refused():
    points = np.zeros((100, 2))
    assert pk.prefix_knn(points, [], 20).shape == (0, 20)
    for queries in ([20, 30], [50, 40], [30, 30], [30, 100]):
        with pytest.raises(ValueError, match="ascend strictly"):
            pk.prefix_knn(points, queries, 20)


def test_the_fused_filter_beyond_its_first_room_and_as_plain_python(small_blocks, monkeypatch):
    # a block that keeps more values than the buffers hold grows them and starts again;
    # the kernel's plain source (what runs where nothing is compiled) answers the same
    points = np.random.default_rng(6).uniform(-1, 1, (700, 15))
    queries = np.arange(21, 700)
    want = one_at_a_time(points, queries, 20)
    monkeypatch.setattr(pk, "ROOM", 1)
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), want)
    plain = SimpleNamespace(_fused_block=pk._fused_block)
    monkeypatch.setattr(pk, "kernels", lambda name: plain)
    np.testing.assert_array_equal(pk.prefix_knn(points, queries[-40:], 20), want[-40:])


def test_goals_of_more_than_15_dimensions_take_the_products(monkeypatch):
    calls = []
    monkeypatch.setattr(pk, "_fused", lambda *a: calls.append(a))
    points = np.random.default_rng(7).uniform(-1, 1, (300, 16))
    queries = np.arange(21, 300)
    np.testing.assert_array_equal(pk.prefix_knn(points, queries, 20), one_at_a_time(points, queries, 20))
    assert calls == []
