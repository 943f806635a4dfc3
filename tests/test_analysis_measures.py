"""The measures of docs/model.md#measures on hand-built outcomes with known answers."""
from dataclasses import replace

import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.analysis import (abrupt_changes, behaviour, behaviour_curves, exploration,
                               exploration_curves, grid_cells, interests_over_time, late_percentages,
                               mann_whitney, stars, tool_choice_map, trial_abrupt_changes)
from hacob_mj.analysis.synthetic import synthetic_log

SPEC = envs.spec("planar_tools_kinematic")


def rest_outcome(n):
    s = np.zeros((n, SPEC.sensory_dim))
    s[:, 11], s[:, 17], s[:, 21] = -1.17, 0.96, 0.0
    return s


def test_behaviour_categories_follow_the_rule():
    s = rest_outcome(6)
    s[1, 21] = 0.02            # ball moved -> object
    s[2, 11] = -1.17 + 0.02    # stick 1 moved -> stick
    s[3, 17] = 0.96 - 0.05     # stick 2 moved -> stick
    s[4, 11] = -1.17 + 0.005   # within tolerance -> hand
    s[5, 21], s[5, 17] = -0.5, 0.5   # ball and stick moved -> object
    assert behaviour(s, SPEC.behaviour).tolist() == [0, 2, 1, 1, 0, 2]


def test_behaviour_reads_indices_from_the_spec():
    """A world with another layout (columns permuted) is measured by the same code."""
    rng = np.random.default_rng(3)
    s = rest_outcome(200)
    s[rng.uniform(size=200) < 0.3, 11] = 0.4
    s[rng.uniform(size=200) < 0.2, 21] = 1.0
    perm = rng.permutation(SPEC.sensory_dim)
    inv = np.argsort(perm)
    rule = SPEC.behaviour
    moved = replace(rule, object=tuple((int(inv[i]), v) for i, v in rule.object),
                    stick=tuple((int(inv[i]), v) for i, v in rule.stick))
    assert np.array_equal(behaviour(s[:, perm], moved), behaviour(s, rule))
    other = replace(SPEC, exploration={k: (int(inv[x]), int(inv[y])) for k, (x, y) in SPEC.exploration.items()},
                    box_index=int(inv[SPEC.box_index]))
    s[:, [2, 5, 22]] = rng.uniform(-2, 2, (200, 3))
    assert exploration(s[:, perm], other) == exploration(s, SPEC)


def test_behaviour_curves_bins_and_late_share():
    codes = np.array([0] * 100 + [1] * 50 + [2] * 50 + [2] * 30)   # last bin incomplete
    centres, pct = behaviour_curves(codes)
    assert centres.tolist() == [50.0, 150.0]
    assert pct[:, 0].tolist() == [100.0, 0.0, 0.0] and pct[:, 1].tolist() == [0.0, 50.0, 50.0]
    assert late_percentages(codes[:200], 100, fraction=1.0) == {"hand": 0.0, "stick": 50.0, "object": 50.0}
    assert late_percentages(codes[:200], 100, fraction=0.5) == {"hand": 0.0, "stick": 0.0, "object": 100.0}
    with pytest.raises(ValueError, match="fewer than one bin"):
        behaviour_curves(codes[:99])


def test_abrupt_changes_known_counts():
    curve = np.r_[np.zeros(30), np.full(40, 20.0), np.full(30, 5.0)]   # block means 0 0 0 20 20 20 20 5 5 5
    assert abrupt_changes(curve) == 2
    # a step inside a block: means 0 0 0 10 20 .. -> two steps of exactly 10, both counted
    assert abrupt_changes(np.r_[np.zeros(35), np.full(65, 20.0)]) == 2
    assert abrupt_changes(np.r_[np.zeros(35), np.full(65, 19.0)]) == 0   # two steps of 9.5
    assert abrupt_changes(np.linspace(0, 80, 100)) == 0                  # a slow ramp: 8 per block
    rng = np.random.default_rng(0)
    noisy = 30 + rng.normal(0, 4, 1000)                                  # binomial-like noise only
    assert abrupt_changes(noisy) == 0
    pct = np.stack([100 - curve, curve, np.zeros(100)])
    assert trial_abrupt_changes(pct) == 4
    assert abrupt_changes(np.zeros(5)) == 0


def test_grid_counts_known_cells():
    bounds = SPEC.exploration_bounds
    x = np.array([-2.0, -1.99, 2.0, 1.999, 0.0, 0.01, 0.05])
    y = np.array([-2.0, -1.99, 2.0, 1.999, 0.0, 0.01, 0.0])
    cells = grid_cells(x, y, bounds, 100)
    # cell width 0.04: the first two share cell (0, 0), the next two cell (99, 99),
    # (0, 0) and (0.01, 0.01) share cell (50, 50), (0.05, 0) is in (51, 50)
    assert cells.tolist() == [0, 0, 9999, 9999, 5050, 5050, 5150]
    n = len(x)
    log = synthetic_log(np.zeros(n, int), bootstrap=0,
                        positions={"hand": np.c_[x, y], "object": np.c_[x * 0, y * 0 + 1.2]},
                        boxes=np.array([0, 3, 3, 10, 0, 1, 0]))
    out = exploration(log.s, SPEC)
    assert out["hand"] == 4 and out["box"] == 3
    assert out["object"] == 1            # the ball did not move in these episodes: at rest
    curve = exploration_curves(log.s, SPEC, np.array([0, 1, 2, 3, 7]))
    assert curve["hand"].tolist() == [0, 1, 1, 2, 4]
    assert curve["box"].tolist() == [0, 0, 1, 1, 3]
    with pytest.raises(ValueError, match="bounds"):
        grid_cells(x, y, (1, 1, 0, 1), 100)


def test_tool_choice_map_and_interests():
    goals = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]])
    log = synthetic_log(np.zeros(300, int), tool_choices=(np.array([110, 150, 220]), goals, np.array([3, 6, 3])))
    tools = tool_choice_map(log, SPEC)
    assert tools["options"] == (3, 6) and tools["tool"].tolist() == [0, 1, 0]
    assert np.allclose(tools["goal"], goals)
    inter = interests_over_time(log, SPEC)
    assert inter["iteration"].tolist() == [100, 200, 300] and inter["interests"].shape == (3, 6)
    assert inter["names"][3] == "4: object-boxes"
    flat = synthetic_log(np.zeros(300, int), condition="F-RGB")
    assert interests_over_time(flat, SPEC)["interests"].shape == (3, 1)
    log.tool_choice = np.array([3, 5, 3])
    with pytest.raises(ValueError, match=r"\[5\]"):
        tool_choice_map(log, SPEC)


def test_stars_and_mann_whitney():
    assert [stars(p) for p in (0.2, 0.04, 0.009, 0.0009, 0.00009, 0.05)] == ["", "*", "**", "***", "****", ""]
    u, p = mann_whitney([1, 2, 3, 4, 5], [6, 7, 8, 9, 10])
    assert u == 0.0 and p == pytest.approx(2 / 252)     # exact: 2 of C(10, 5) orderings
    assert mann_whitney([3, 3, 3], [3, 3, 3])[1] == 1.0
    with pytest.raises(ValueError):
        mann_whitney([], [1])


def test_holm_adjusts_step_down_in_the_given_order():
    from hacob_mj.analysis.stats import holm
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04 -> monotone 0.06
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == [1.0, 1.0] and holm([0.2]) == [0.2] and holm([]) == []
    assert holm([0.01, 0.01]) == [0.02, 0.02]          # ties: the same adjusted p
    for bad in ([float("nan")], [1.5], [[0.1]]):
        with pytest.raises(ValueError, match="holm"):
            holm(bad)


def test_abrupt_change_of_exactly_ten_points_counts():
    # whole-percentage bins whose 10-bin mean rises by exactly 10: the convolution can give
    # 9.999..., which must still count (docs/model.md#abrupt-changes: steps of 10 points or more)
    from hacob_mj.analysis.abrupt import abrupt_changes
    rng = np.random.default_rng(0)
    missed = 0
    for _ in range(300):
        first = rng.integers(0, 60, 10)
        second = rng.permutation(first + 10)
        curve = np.concatenate([first, second]).astype(float)
        missed += abrupt_changes(curve) != 1
    assert missed == 0


def test_bad_trial_files_are_named(tmp_path):
    from hacob_mj.analysis.synthetic import synthetic_log
    from hacob_mj.analysis.trial_measures import load_summaries
    log = synthetic_log(np.zeros(300, dtype=int))
    log.meta["env"] = "no-such-world"
    path = log.save(tmp_path / "trial-0.npz")
    summaries, bad = load_summaries([path], skip_bad=True)
    assert not summaries and len(bad) == 1 and str(path) in bad[0] and "no-such-world" in bad[0]
