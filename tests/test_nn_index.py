"""The incremental index gives exactly the brute-force answers, ties included."""
import numpy as np
import pytest

from hacob_mj.agent import nn_index
from hacob_mj.agent.nn_index import ExactIndex, sqdist


def brute_nearest(points, x):
    d = sqdist(points, x)
    return np.flatnonzero(d == d.min()), d.min()


def brute_knn(points, x, k):
    d = sqdist(points, x)
    return np.lexsort((np.arange(len(points)), d))[:k]


def grid_data(rng, n, dim):
    # integer coordinates: many exact duplicates, and queries at half-integers are
    # exactly equidistant from several distinct points
    return rng.integers(0, 4, size=(n, dim)).astype(float)


# tree mode runs compiled trees where the kernels are built (hacob_mj.compiled), scipy's
# otherwise: both must give the brute-force answers
TREES = [True, False]


@pytest.mark.parametrize("dim", [2, 6, 9, 25])
@pytest.mark.parametrize("use_tree", [True, False])
@pytest.mark.parametrize("compiled", TREES)
def test_nearest_matches_brute_force_while_growing(dim, use_tree, compiled):
    rng = np.random.default_rng(dim)
    index = ExactIndex(dim, use_tree=use_tree, capacity=4, compiled=compiled)
    cont = rng.normal(size=(1500, dim))
    grid = grid_data(rng, 1500, dim)
    data = np.where(rng.random(1500)[:, None] < 0.5, cont, grid)
    checked_ties = 0
    for i, p in enumerate(data):
        index.add(p)
        if i % 37 == 0 or i > 1400:
            for q in (rng.normal(size=dim) * 3, rng.integers(0, 4, dim) + 0.5,
                      data[rng.integers(i + 1)], rng.uniform(-50, 50, dim)):
                ids, d = index.nearest(q)
                want, dmin = brute_nearest(data[: i + 1], q)
                assert np.array_equal(ids, want)
                assert d == dmin
                checked_ties += len(want) > 1
    assert checked_ties > 20                      # the exact-tie path was exercised
    assert not use_tree or index.n_trees >= 1       # the tree path was used
    assert index._compiled == (use_tree and compiled) and index._compiled_scan == (not use_tree and compiled)


@pytest.mark.parametrize("compiled", TREES)
def test_bulk_recent_and_buffer_together(compiled):
    rng = np.random.default_rng(9)
    data = np.vstack([grid_data(rng, 2500, 2), rng.normal(size=(2500, 2))])[rng.permutation(5000)]
    index = ExactIndex(2, use_tree=True, compiled=compiled)
    seen = set()
    for i, p in enumerate(data):
        index.add(p)
        seen.add((index.n_trees, index._n > index._nr))
        if i % 97 == 0:
            for q in (rng.integers(0, 4, 2) + 0.5, rng.normal(size=2) * 5, data[rng.integers(i + 1)]):
                want, dmin = brute_nearest(data[: i + 1], q)
                ids, d = index.nearest(q)
                assert np.array_equal(ids, want) and d == dmin
                assert np.array_equal(index.knn(q, 20), brute_knn(data[: i + 1], q, 20))
    assert (2, True) in seen      # both trees and a non-empty buffer were queried together


@pytest.mark.parametrize("dim", [2, 6, 9])
@pytest.mark.parametrize("use_tree", [True, False])
@pytest.mark.parametrize("compiled", TREES)
def test_knn_matches_brute_force(dim, use_tree, compiled):
    rng = np.random.default_rng(1)
    data = np.vstack([rng.uniform(-1, 1, (1200, dim)), grid_data(rng, 600, dim)])
    rng.shuffle(data)
    index = ExactIndex(dim, use_tree=use_tree, compiled=compiled)
    for i, p in enumerate(data):
        index.add(p)
        if i in (0, 5, 19, 20, 21, 300, 1000, 1799):
            for _ in range(5):
                q = rng.uniform(-1.5, 3.5, dim)
                for k in (1, 20):
                    assert np.array_equal(index.knn(q, k), brute_knn(data[: i + 1], q, k))
            q = rng.integers(0, 4, dim) + 0.5       # ties at the k-th neighbour
            assert np.array_equal(index.knn(q, 20), brute_knn(data[: i + 1], q, 20))


@pytest.mark.parametrize("compiled", TREES)
def test_all_identical_points_are_all_returned(compiled):
    index = ExactIndex(3, compiled=compiled)
    for _ in range(700):
        index.add(np.array([0.0, 1.2, -0.0]))
    ids, d = index.nearest(np.array([5.0, 5.0, 5.0]))
    assert np.array_equal(ids, np.arange(700))
    assert d == pytest.approx(25 + 3.8**2 + 25)


def test_empty_index_and_bad_shapes():
    index = ExactIndex(2)
    ids, d = index.nearest([0.0, 0.0])
    assert ids.size == 0 and d == float("inf")
    assert index.knn([0.0, 0.0], 20).size == 0
    with pytest.raises(ValueError, match="shape"):
        index.add([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="dimension"):
        ExactIndex(0)


def test_default_method_by_dimension():
    assert ExactIndex(nn_index.TREE_MAX_DIM).use_tree and nn_index.BUFFER < 1500
    assert not ExactIndex(nn_index.TREE_MAX_DIM + 1).use_tree


@pytest.mark.parametrize("dim", [9, 25])
def test_float32_filter_keeps_differences_below_its_resolution(dim):
    # points that differ by ~1e-10 (far below float32 resolution) at a large offset: the
    # float32 pass cannot order them, the exact check must
    rng = np.random.default_rng(dim)
    base = rng.uniform(5, 10, dim)
    data = base + rng.integers(-3, 4, (400, dim)) * 1e-10
    index = ExactIndex(dim, use_tree=False)
    for p in data:
        index.add(p)
    for _ in range(50):
        q = base + rng.normal(size=dim) * rng.choice([1e-9, 1e-3, 1.0])
        ids, d = index.nearest(q)
        want, dmin = brute_nearest(data, q)
        assert np.array_equal(ids, want) and d == dmin
        assert np.array_equal(index.knn(q, 20), brute_knn(data, q, 20))


def test_the_scan_copy_made_at_the_first_query_then_kept_up():
    # an index only filled (a deferred interest model's) holds no float32 copy; the first
    # query makes it from what is stored, later points are added to it as they come
    rng = np.random.default_rng(21)
    data = rng.normal(size=(3000, 9))
    index = ExactIndex(9, use_tree=False, capacity=4)
    for p in data[:1500]:
        index.add(p)
    assert index._pt is None
    for i, p in enumerate(data[1500:], start=1500):
        if i % 100 == 0:
            q = rng.normal(size=9)
            want, dmin = brute_nearest(data[:i], q)
            ids, d = index.nearest(q)
            assert np.array_equal(ids, want) and d == dmin
            assert np.array_equal(index.knn(q, 20), brute_knn(data[:i], q, 20))
        index.add(p)
    assert index._pt.shape[1] >= 3000
