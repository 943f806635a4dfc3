"""The sensorimotor inverse: nearest stored output, every exact tie equally likely."""
import numpy as np
import pytest
from scipy import stats

from hacob_mj.agent.sensorimotor import SensorimotorModel

LOW, HIGH = -np.ones(4), np.ones(4)


def model(noise=None, tie_rule="random", out_dim=2, clip=False):
    return SensorimotorModel(LOW, HIGH, out_dim, noise, tie_rule, clip=clip)


def test_empty_model_answers_uniformly_in_bounds():
    sm = model()
    rng = np.random.default_rng(0)
    xs = np.array([sm.inverse([0.3, 0.3], rng) for _ in range(2000)])
    assert xs.min() >= -1 and xs.max() <= 1
    assert np.allclose(xs.mean(0), 0, atol=0.05) and np.allclose(xs.var(0), 1 / 3, atol=0.03)


def test_single_point_is_always_the_answer():
    # from the first point on, always a stored input (no random answers until 2 distinct s)
    sm = model()
    sm.add([0.1, 0.2, 0.3, 0.4], [0.0, 1.2])
    rng = np.random.default_rng(0)
    for goal in ([0.0, 1.2], [2.0, -2.0]):
        assert np.array_equal(sm.inverse(goal, rng), [0.1, 0.2, 0.3, 0.4])


def test_all_identical_outputs_every_point_returned_uniformly():
    sm = model()
    rng = np.random.default_rng(12)
    xs = rng.uniform(-1, 1, (60, 4))
    for x in xs:
        sm.add(x, [0.0, 1.2])
    assert sm.n_distinct == 1
    draws = 30000
    rows = [np.flatnonzero((xs == sm.inverse([1.5, -0.5], rng)).all(1))[0] for _ in range(draws)]
    counts = np.bincount(rows, minlength=60)
    assert (counts > 0).all()
    chi2 = ((counts - draws / 60) ** 2 / (draws / 60)).sum()
    assert chi2 < stats.chi2.ppf(0.999, 59)
    assert np.array_equal(sm.nearest_rows([1.5, -0.5]), np.arange(60))


def test_tie_across_distinct_outputs_weights_every_stored_pair():
    # goal (0, 0) is exactly 1 away from (1, 0) (stored 3 times) and from (0, -1) (once)
    sm = model()
    sm.add([0.1] * 4, [1.0, 0.0])
    sm.add([0.2] * 4, [0.0, -1.0])
    sm.add([0.3] * 4, [1.0, 0.0])
    sm.add([0.4] * 4, [1.0, 0.0])
    sm.add([0.5] * 4, [3.0, 3.0])
    rng = np.random.default_rng(3)
    firsts = np.array([sm.inverse([0.0, 0.0], rng)[0] for _ in range(8000)])
    values, counts = np.unique(firsts, return_counts=True)
    assert np.allclose(values, [0.1, 0.2, 0.3, 0.4])
    assert stats.chisquare(counts).pvalue > 0.001
    assert sm.nearest_rows([0.0, 0.0]) == [0, 1, 2, 3]


def test_first_tie_rule_takes_the_earliest_stored():
    sm = model(tie_rule="first")
    sm.add([0.9] * 4, [5.0, 5.0])
    for v in (0.1, 0.2, 0.3):
        sm.add([v] * 4, [0.0, 1.2])
    rng = np.random.default_rng(0)
    assert all(sm.inverse([0.5, 0.5], rng)[0] == 0.1 for _ in range(50))


def test_nearest_matches_brute_force():
    rng = np.random.default_rng(5)
    sm = SensorimotorModel(LOW, HIGH, 9)
    X = rng.uniform(-1, 1, (800, 4))
    Y = np.round(rng.normal(size=(800, 9)), 1)       # rounded: duplicates and ties
    Y[::3] = 0.0
    for x, y in zip(X, Y):
        sm.add(x, y)
    for _ in range(200):
        g = np.round(rng.normal(size=9), 1)
        d = ((Y - g) ** 2).sum(1)
        assert sm.nearest_rows(g) == list(np.flatnonzero(d == d.min()))
        assert sm.nearest_sqdist(g) == pytest.approx(d.min())
        assert any((X[np.flatnonzero(d == d.min())] == sm.inverse(g, rng)).all(1))


def test_exploration_noise_sent_as_is_or_clipped():
    sigma = 0.01 * (HIGH - LOW)
    sm = model(noise=sigma)
    sm.add([0.0, 0.5, -0.5, 0.999], [0.0, 0.0])
    rng = np.random.default_rng(1)
    xs = np.array([sm.inverse([0.0, 0.0], rng) for _ in range(4000)])
    assert np.std(xs[:, 0]) == pytest.approx(0.02, rel=0.05)
    assert np.mean(xs[:, 1]) == pytest.approx(0.5, abs=0.002)
    # the 2016 model: the noisy vector as it is, past the bound about half the time
    assert np.std(xs[:, 3]) == pytest.approx(0.02, rel=0.05) and 0.45 < (xs[:, 3] > 1.0).mean() < 0.55
    clipped = model(noise=sigma, clip=True)
    clipped.add([0.0, 0.5, -0.5, 0.999], [0.0, 0.0])
    xs = np.array([clipped.inverse([0.0, 0.0], rng) for _ in range(4000)])
    assert xs.max() <= 1.0 and (xs[:, 3] == 1.0).mean() > 0.4   # clipped at the bound
    exact = model()
    exact.add([0.0, 0.5, -0.5, 0.999], [0.0, 0.0])
    assert np.array_equal(exact.inverse([1.0, 1.0], rng), [0.0, 0.5, -0.5, 0.999])


def test_exploration_noise_is_rng_normal_to_the_bit():
    # the 2016 learner drew the noise as normal(0, sigma); the draws, their bits and the
    # generator's state after them must stay those of numpy's normal
    sigma = np.array([0.02, 0.013, 1e-3, 0.02])
    sm = model(noise=sigma)
    sm.add([0.3, -0.0, -0.5, 0.999], [0.0, 0.0])
    a, b = np.random.default_rng(7), np.random.default_rng(7)
    for _ in range(2000):
        got = sm.inverse([0.0, 0.0], a)
        want = np.array([0.3, -0.0, -0.5, 0.999]) + b.normal(0.0, sigma)
        assert got.tobytes() == want.tobytes()
    assert a.random() == b.random()


def test_bad_shapes_and_tie_rule():
    sm = model()
    with pytest.raises(ValueError, match="shapes"):
        sm.add([0.0] * 3, [0.0, 0.0])
    with pytest.raises(ValueError, match="tie_rule"):
        model(tie_rule="last")
