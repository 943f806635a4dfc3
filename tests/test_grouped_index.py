"""The grouped index gives exactly the brute-force nearest answers, ties included, and
scans fewer points when the query's discrete values are near one pattern."""
import numpy as np
import pytest

from hacob_mj.agent.grouped_index import GroupedIndex
from hacob_mj.agent.sensorimotor import SensorimotorModel
from test_nn_index import brute_nearest, grid_data


def gripper_like(rng, n, dim, discrete):
    """Continuous coordinates, some on an integer grid (exact duplicates and equidistant
    queries), and the discrete ones +-1 (or, for a few points, other values)."""
    data = np.where(rng.random(n)[:, None] < 0.5, rng.normal(size=(n, dim)), grid_data(rng, n, dim))
    data[:, discrete] = rng.choice([-1.0, 1.0], size=(n, len(discrete)))
    odd = rng.random(n) < 0.05
    data[odd, discrete[0]] = rng.integers(-3, 4, odd.sum()) * 0.5
    return data


@pytest.mark.parametrize("dim,discrete", [(9, [6, 7, 8]), (15, [6, 7, 8]), (4, [0]), (3, [0, 1, 2])])
@pytest.mark.parametrize("compiled", [True, False])     # the compiled filter and exact choice, or numpy's
def test_nearest_matches_brute_force_while_growing(dim, discrete, compiled):
    rng = np.random.default_rng(dim + len(discrete))
    data = gripper_like(rng, 2000, dim, discrete)
    index = GroupedIndex(dim, discrete, capacity=4, compiled=compiled)
    assert index._compiled_exact == compiled
    ties = 0
    for i, p in enumerate(data):
        index.add(p)
        if i % 41 == 0 or i > 1900:
            exact_pattern = data[rng.integers(i + 1)] + 0.01 * rng.normal(size=dim)
            exact_pattern[discrete] = data[rng.integers(i + 1)][discrete]
            for q in (rng.uniform(-1, 1, dim), rng.integers(0, 4, dim) + 0.5, data[rng.integers(i + 1)],
                      exact_pattern, rng.uniform(-50, 50, dim)):
                ids, d = index.nearest(q)
                want, dmin = brute_nearest(data[: i + 1], q)
                assert np.array_equal(ids, want) and d == dmin
                ties += len(want) > 1
    assert ties > 20                                   # the exact-tie path was exercised
    assert np.array_equal(index.points, data)


def test_ties_across_groups_are_all_returned():
    # two points that differ only in the discrete coordinate, a query halfway: both tie
    index = GroupedIndex(3, [2])
    for p in ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [5.0, 5.0, 1.0], [0.0, 0.0, 1.0]):
        index.add(p)
    ids, d = index.nearest([0.0, 0.0, 0.0])
    assert ids.tolist() == [0, 1, 3] and d == 1.0


@pytest.mark.parametrize("compiled", [True, False])
def test_far_groups_are_skipped(compiled, monkeypatch):
    rng = np.random.default_rng(0)
    index = GroupedIndex(4, [3], compiled=compiled)
    for g in (-1.0, 1.0):
        for p in rng.uniform(-1, 1, (500, 3)):
            index.add([*p, g])
    scanned = []
    if not compiled:                                   # numpy's scan
        original = np.einsum

        def counting(spec, a, b):
            scanned.append(b.shape[1])
            return original(spec, a, b)
        monkeypatch.setattr(np, "einsum", counting)
    index.nearest([0.0, 0.0, 0.0, 1.0])
    if compiled:                                       # the kernel says how many it scanned
        scanned = [int(index._result[1])]
    assert scanned == [500]                            # the -1 group (c = 4) was not scanned


def test_bad_discrete_coordinates_are_refused():
    for bad in ([], [3], [-1]):
        with pytest.raises(ValueError, match="discrete coordinates"):
            GroupedIndex(3, bad)
    with pytest.raises(ValueError, match="disjoint"):
        GroupedIndex(4, [0], blocks=[(0, 1)])


def flat_like(rng, n):
    """A flat learner's outcomes: hand (6 values), gripper (3, +-1), a stick (6) exactly at
    its rest values in most episodes, else anywhere; a few exact duplicates."""
    data = gripper_like(rng, n, 15, [6, 7, 8])
    rest = rng.normal(size=6)
    data[rng.random(n) < 0.7, 9:] = rest
    data[0, 9:] = rest                                     # the first point: at rest
    data[rng.random(n) < 0.05] = data[0]
    return data


@pytest.mark.parametrize("compiled", [True, False])
def test_objects_at_rest_grouped_apart_with_the_brute_force_answers(compiled):
    rng = np.random.default_rng(11)
    data = flat_like(rng, 2500)
    index = GroupedIndex(15, [6, 7, 8], capacity=4, blocks=[range(6), range(9, 15)], compiled=compiled)
    for i, p in enumerate(data):
        index.add(p)
        if i % 37 == 0 or i > 2400:
            at_rest_goal = rng.uniform(-1, 1, 15)
            at_rest_goal[9:] = data[0, 9:]
            for q in (rng.uniform(-1, 1, 15), data[rng.integers(i + 1)], at_rest_goal,
                      data[rng.integers(i + 1)] + 1e-9 * rng.normal(size=15), rng.uniform(-50, 50, 15)):
                ids, d = index.nearest(q)
                want, dmin = brute_nearest(data[: i + 1], q)
                assert np.array_equal(ids, want) and d == dmin
    # the stick at rest is a pattern of its own: those groups scan the hand's 6 values only
    # (and the copies of the first point, hand at its reference too, none)
    scans = sorted({len(g.scanned) for g in index._order})
    assert scans == [0, 6, 12] and sum(g.n for g in index._order if len(g.scanned) == 6) > 1500


def test_sensorimotor_answers_do_not_depend_on_the_grouping():
    # the same pairs, the same queries and generator: the same inputs back, every tie rule
    rng = np.random.default_rng(3)
    Y = gripper_like(rng, 1500, 9, [6, 7, 8])
    Y[rng.random(1500) < 0.3] = Y[0]                  # many rows of one output
    X = rng.uniform(-1, 1, (1500, 12))
    Q = np.vstack([rng.uniform(-1, 1, (60, 9)), Y[rng.integers(0, 1500, 20)]])
    for rule in ("buffered", "random", "first"):
        models = [SensorimotorModel(-np.ones(12), np.ones(12), 9, 0.05 * np.ones(12), rule, discrete=d,
                                    blocks=b) for d, b in (((), ()), ((6, 7, 8), ()), ((6, 7, 8), ((0, 1, 2), (3, 4, 5))))]
        answers = []
        for model in models:
            g = np.random.default_rng(5)
            out = []
            for i, (x, y) in enumerate(zip(X, Y)):
                model.add(x, y)
                if i % 50 == 0:
                    out += [model.inverse(q, g) for q in Q[:10]]
            out += [model.inverse(q, g) for q in Q]
            answers.append(np.array(out))
        assert answers[0].tobytes() == answers[1].tobytes() == answers[2].tobytes(), rule


def test_groups_keep_differences_below_float32_resolution():
    # flat-like points a hair apart (1e-10) at an offset, half with the stick at rest: the
    # float32 scans cannot order them, the margins and the exact check must
    rng = np.random.default_rng(12)
    base = rng.uniform(5, 10, 15)
    data = base + rng.integers(-3, 4, (600, 15)) * 1e-10
    data[:, 6:9] = rng.choice([-1.0, 1.0], (600, 3))
    data[rng.random(600) < 0.5, 9:] = base[9:]
    data[0, 9:] = base[9:]
    index = GroupedIndex(15, [6, 7, 8], blocks=[range(6), range(9, 15)])
    for p in data:
        index.add(p)
    for _ in range(60):
        q = base + rng.normal(size=15) * rng.choice([1e-9, 1e-3, 1.0])
        q[6:9] = rng.choice([-1.0, 1.0], 3)
        ids, d = index.nearest(q)
        want, dmin = brute_nearest(data, q)
        assert np.array_equal(ids, want) and d == dmin


@pytest.mark.parametrize("compiled", [True, False])
def test_more_ties_than_the_answer_buffer_holds(compiled):
    # 1 300 copies of one point among others: every copy is returned, in order (the
    # compiled query's buffers for candidates, 1 024 at first, and answers, 64, grown)
    rng = np.random.default_rng(13)
    index = GroupedIndex(5, [4], compiled=compiled)
    data = np.column_stack([rng.uniform(-1, 1, (3000, 4)), rng.choice([-1.0, 1.0], 3000)])
    data[rng.choice(3000, 1300, replace=False)] = [0.5, 0.5, 0.5, 0.5, 1.0]
    for p in data:
        index.add(p)
    ids, d = index.nearest([0.5, 0.5, 0.5, 0.52, 1.0])
    want, dmin = brute_nearest(data, np.array([0.5, 0.5, 0.5, 0.52, 1.0]))
    assert len(ids) == 1300 and np.array_equal(ids, want) and d == dmin
    if compiled:
        assert len(index._out) >= 1300 and len(index._cand) >= 1300


def test_the_compiled_query_is_its_plain_python_source():
    # the kernel's plain source (what runs where nothing is compiled, here called directly)
    # answers as the compiled one
    from hacob_mj.agent import grouped_index as G
    from hacob_mj.compiled import kernels
    rng = np.random.default_rng(14)
    data = flat_like(rng, 700)
    index = GroupedIndex(15, [6, 7, 8], capacity=4, blocks=[range(6), range(9, 15)])
    for p in data:
        index.add(p)
    for q in (rng.uniform(-1, 1, 15), data[5], data[0] + 1e-3):
        outs = []
        for f in (kernels(G.__name__)._grouped_nearest, G._grouped_nearest):
            out, result = np.empty(800, dtype=np.int64), np.empty(2)
            count = f(q, index._p, index._continuous, index._fixed, index._values, index._store, index._rows_at,
                      index._slots_at, index._count, index._capacity, index._scan, index._scan_at, index._ids,
                      index._sq_max, index._tile, np.empty(800, dtype=np.int64), np.empty(800), out, result)
            outs.append((out[:count].tolist(), result.tolist()))
        assert outs[0] == outs[1] and outs[0][0] == brute_nearest(data, q)[0].tolist()


def test_a_query_of_another_shape_is_refused_and_a_strided_one_answered():
    index = GroupedIndex(3, [2])
    for p in ([0.0, 0.0, 1.0], [1.0, 1.0, -1.0]):
        index.add(p)
    with pytest.raises(ValueError, match=r"query must have shape \(3,\); got \(2,\)"):
        index.nearest([0.0, 0.0])
    strided = np.array([[1.0, 9.0], [1.0, 9.0], [-1.0, 9.0]])[:, 0]     # a column: not contiguous
    assert index.nearest(strided)[0].tolist() == [1]
