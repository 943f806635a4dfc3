"""Competence, goal interest and module interest against hand-computed values."""
import numpy as np
import pytest

from hacob_mj.agent.interest import InterestModel


def square(**kw):
    return InterestModel([0.0, 0.0], [10.0, 10.0], **kw)   # diagonal sqrt(200)


def test_competence_formula_and_floor():
    im = square()
    D = np.sqrt(200.0)
    assert im.competence([0, 0], [3, 4]) == pytest.approx(-5 / D)
    assert im.competence([1, 1], [1.05, 1.0]) == pytest.approx(-0.1 / D)   # floor 0.1
    assert square(floor=0.0).competence([1, 1], [1.05, 1.0]) == pytest.approx(-0.05 / D)


def test_first_goal_and_module_interest_rate():
    im = square()
    D = np.sqrt(200.0)
    c, i = im.update([0, 0], [3, 4])
    assert c == pytest.approx(-5 / D) and i == pytest.approx(5 / D)   # nothing stored: mean 0
    assert im.interest == pytest.approx(5 / D / 200)
    c2, i2 = im.update([9, 9], [9, 9])                                # c = -0.1 / D
    assert i2 == pytest.approx(abs(-0.1 / D - (-5 / D)))              # mean of the one stored
    assert im.interest == pytest.approx(5 / D / 200 + (i2 - 5 / D / 200) / 200)
    assert len(im) == 2 and np.allclose(im.competences, [c, c2])


def test_window_rule_with_k_or_fewer_goals():
    im = square(k=20, window=3)
    dists = [1.0, 2.0, 3.0, 4.0, 5.0]
    for j, d in enumerate(dists):
        im.update([0, 0], [d, 0])
    D = np.sqrt(200.0)
    # 5 goals stored (<= 20): expected = mean of the last 3 competences
    assert im.expected([7, 7]) == pytest.approx(np.mean([-3 / D, -4 / D, -5 / D]))
    for _ in range(15):
        im.update([0, 0], [1, 0])
    assert len(im) == 20
    assert im.expected([7, 7]) == pytest.approx(-1 / D)               # still the window


def test_knn_rule_with_more_than_k_goals():
    im = square(k=20)
    D = np.sqrt(200.0)
    # 20 goals near (1, 1) reached at distance 1, one far goal at (9, 9) reached exactly
    for j in range(20):
        im.update([1 + 0.01 * j, 1], [1 + 0.01 * j, 2])
    im.update([9, 9], [9, 9])
    assert len(im) == 21
    # the 20 nearest to (2, 1) are the 20 near goals: mean competence -1 / D
    assert im.expected([2, 1]) == pytest.approx(-1 / D)
    # near (9, 8.5): the far goal (-0.1 / D) and the 19 nearest of the near group
    assert im.expected([9, 8.5]) == pytest.approx((19 * -1 / D + -0.1 / D) / 20)
    c, i = im.update([9, 8.5], [9, 8.5])
    assert i == pytest.approx(abs(-0.1 / D - (19 * -1 / D + -0.1 / D) / 20))


def test_goals_are_uniform_in_the_bounds():
    im = InterestModel([-2.0, 0.0], [2.0, 0.3])
    rng = np.random.default_rng(0)
    g = np.array([im.sample(rng) for _ in range(5000)])
    assert g[:, 0].min() >= -2 and g[:, 0].max() <= 2 and g[:, 1].min() >= 0 and g[:, 1].max() <= 0.3
    assert g.mean(0) == pytest.approx([0.0, 0.15], abs=0.05)


def test_zero_extent_space_is_refused():
    with pytest.raises(ValueError, match="zero extent"):
        InterestModel([1.0], [1.0])


@pytest.mark.parametrize("dim", [2, 15])
def test_deferred_scoring_gives_the_online_interests_bit_for_bit(dim):
    # the same goals scored online and late (prefix_knn over all goals stored before
    # each), the window rule of the first k goals included; a read in the middle catches up
    low, high = -np.ones(dim), np.ones(dim)
    online, late = InterestModel(low, high), InterestModel(low, high)
    late.defer()
    rng = np.random.default_rng(dim)
    after = [online.interest]
    for t in range(900):
        goal, reached = online.sample(rng), rng.uniform(-1, 1, dim)
        online.update(goal, reached)
        assert late.update(goal, reached)[1] is None       # not known yet
        after.append(online.interest)
        if t == 400 or t > 800:                             # a read catches up, one goal too
            assert late.interest == online.interest and not late._pending
    assert late.trajectory().tobytes() == np.array(after).tobytes()
    assert late.interest == online.interest and late.competences.tobytes() == online.competences.tobytes()
    with pytest.raises(RuntimeError, match="defer"):
        online.trajectory()
