"""The overlapping-waves rule: input checks, each part of the rule on known curves, and
its agreement with the authors' own verdicts on 300 of their trials (tests/data, a copy
of the reference data with percentages rounded to 0.1), in and out of sample."""
from pathlib import Path

import numpy as np
import pytest

from hacob_mj.analysis import behaviour_curves, overlapping_waves, waves_criteria
from hacob_mj.analysis import calibration, waves
from hacob_mj.analysis.calibration import BEFORE, agreement, load_reference
from hacob_mj.analysis.synthetic import waves_codes
from hacob_mj.analysis.waves import fill_hidden, running_median, window_levels

DATA = Path(__file__).parent / "data" / "waves_calibration.npz"


def curves(codes):
    x, pct = behaviour_curves(codes)
    return x, pct[0], pct[1], pct[2]


def test_input_validation():
    x = np.arange(10.0) * 100
    ok = np.full(10, 30.0)
    with pytest.raises(ValueError, match="equal lengths"):
        overlapping_waves(x, ok, ok, ok[:-1])
    with pytest.raises(ValueError, match="NaN"):
        overlapping_waves(x, ok, np.r_[ok[:-1], np.nan], ok)
    with pytest.raises(ValueError, match="1-D"):
        overlapping_waves(x, ok, ok.reshape(2, 5), ok)
    with pytest.raises(ValueError, match="increasing"):
        overlapping_waves(x[::-1], ok, ok, ok)
    with pytest.raises(ValueError, match=r"percentages in \[0, 100\]"):
        overlapping_waves(x, ok, ok, ok / 100 - 1)
    with pytest.raises(ValueError, match="at least 2"):
        overlapping_waves(x[:1], ok[:1], ok[:1], ok[:1])


def test_idealised_waves_are_accepted_at_any_resolution():
    x, h, s, o = curves(waves_codes(20_100, stick_start=2000, object_start=6000))
    assert overlapping_waves(x, h, s, o)
    c = waves_criteria(x, h, s, o)
    assert c["stick_rise"] < c["object_rise"] and c["levels"] and c["smooth"]
    # the same trial read at a coarser resolution (every 5th bin) gets the same verdict
    assert overlapping_waves(x[::5], h[::5], s[::5], o[::5])


def test_each_criterion_can_reject():
    n = 20_100
    # object at the same time as stick: no successive waves
    assert not overlapping_waves(*curves(waves_codes(n, 2000, 2000)))
    # object never above 10 %
    low = waves_codes(n, 2000, 6000, object_pct=6.0)
    assert not waves_criteria(*curves(low))["levels"]
    # a jump of 40 points of the object curve late in the trial: an abrupt change
    jump = waves_codes(n, 2000, 6000)
    rng = np.random.default_rng(1)
    late = (np.arange(n) >= 14_000) & (rng.uniform(size=n) < 0.5)
    jump[late] = 2
    c = waves_criteria(*curves(jump))
    assert c["levels"] and c["order"] and not c["smooth"] and not c["valid"]
    # too short to judge
    assert not overlapping_waves(*curves(waves_codes(2100, 200, 1000)))


def test_fill_hidden_uses_the_sum_then_interpolates():
    x = np.arange(5.0)
    h = np.array([80, np.nan, 60, np.nan, 50.0])
    s = np.array([15, 20, np.nan, np.nan, 30.0])
    o = np.array([5, 10, 10, 20, 20.0])
    fh, fs, fo = fill_hidden(h, s, o, x)
    assert fh[1] == 70 and fs[2] == 30           # one hidden: 100 minus the two others
    assert fs[3] == 30 and fh[3] == 50           # two hidden: stick interpolated, hand the rest
    assert not np.isnan(np.r_[fh, fs, fo]).any()


def plateau(x, start, level, ramp=0.0):
    """A curve at 0 until ``start``, then at ``level`` (reached linearly over ``ramp``)."""
    return level * np.clip((x - start) / max(ramp, 1.0), 0.0, 1.0)


def test_a_steep_rise_is_a_rise_not_an_abrupt_change():
    x = np.arange(0.0, 40_000, 100) + 50
    stick = plateau(x, 2050, 36.0, ramp=2000)      # window levels 0, 18, 36: the rise is steep
    obj = plateau(x, 8050, 25.0, ramp=2000)
    hand = 100 - stick - obj
    c = waves_criteria(x, hand, stick, obj)
    assert c["valid"] and c["stick_rise"] < c["object_rise"]
    # the rule before the cross-validation counted the rise itself as abrupt
    assert not waves_criteria(x, hand, stick, obj, **BEFORE)["smooth"]
    # a second jump once the curve has settled is abrupt (windows start at x[0] = 50)
    jump = obj + np.where(x > 26_050, 20.0, 0.0)
    c = waves_criteria(x, 100 - stick - jump, stick, jump)
    assert c["levels"] and c["order"] and not c["smooth"] and c["largest_step"] == 20.0
    # inside a window, the window's median takes the side of most of its points: the
    # jump stays whole, unless it splits the window exactly in half (two steps of 10)
    inside = obj + np.where(x > 25_250, 20.0, 0.0)
    assert waves_criteria(x, 100 - stick - inside, stick, inside)["largest_step"] == 20.0
    half = obj + np.where(x > 25_000, 20.0, 0.0)
    assert waves_criteria(x, 100 - stick - half, stick, half)["largest_step"] == 10.0
    # ... and so is a curve that sits at 12 % for 10 000 iterations before jumping to 40 %
    steps = np.where(x > 8000, 12.0, 0.0) + np.where(x > 18_000, 28.0, 0.0)
    assert not waves_criteria(x, 100 - stick - steps, stick, steps)["smooth"]


def test_a_spike_shorter_than_two_windows_does_not_count():
    x = np.arange(0.0, 40_000, 100) + 50
    stick = plateau(x, 2000, 30.0)
    obj = plateau(x, 8000, 25.0)
    spike = obj + np.where((x > 20_000) & (x < 22_000), 30.0, 0.0)    # one window
    assert waves_criteria(x, 100 - stick - spike, stick, spike)["valid"]
    lasting = obj + np.where((x > 20_000) & (x < 26_000), 30.0, 0.0)  # three windows
    assert not waves_criteria(x, 100 - stick - lasting, stick, lasting)["smooth"]


def test_running_median_and_window_levels():
    m = np.array([0, 0, 30, 0, 0, 20, 20, 20, 5.0])
    assert running_median(m, 3).tolist() == [0, 0, 0, 0, 0, 20, 20, 20, 5]   # spikes go, steps stay
    assert running_median(m, 1).tolist() == m.tolist()
    with pytest.raises(ValueError, match="odd"):
        running_median(m, 2)
    x = np.arange(0.0, 4000, 100)
    y = np.r_[np.zeros(19), 100.0, np.full(20, 10.0)]
    t, med = window_levels(x, y, 2000)
    assert med.tolist() == [0.0, 10.0] and window_levels(x, y, 2000, "mean")[1][0] == pytest.approx(5.0)
    with pytest.raises(ValueError, match="statistic"):
        window_levels(x, y, 2000, "mode")


@pytest.fixture(scope="module")
def ref():
    return load_reference(DATA)


@pytest.fixture(scope="module")
def held_out(ref):
    return calibration.cross_validate(ref)


def test_agreement_with_the_authors(ref):
    result = agreement(ref)
    assert result["trials"] == 300
    assert result["agreement"] >= 0.90
    for name, c in result["conditions"].items():
        assert abs(c["accepted"] - c["authors"]) <= 2, name
    # the flat conditions never show the pattern; H-GR-AMB's abrupt switches rarely pass
    assert result["conditions"]["F-RmB"]["accepted"] == result["conditions"]["F-RGB"]["accepted"] == 0
    assert result["conditions"]["H-GR-AMB"]["accepted"] < result["conditions"]["H-RMB"]["accepted"]


def test_held_out_counts_leave_one_condition_out(held_out):
    """Window, step and half level chosen on five conditions' trials: the sixth's count
    stays within 3 of the authors' (docs/waves-calibration.md)."""
    folds = held_out["leave one condition out"]
    assert len(folds) == 6
    for f in folds:
        c = f["conditions"][f["fold"]]
        assert c["trials"] == 50 and abs(c["accepted"] - c["authors"]) <= 3, f
    assert np.mean([f["agreement"] for f in folds]) >= 0.90


def test_held_out_counts_stratified_folds(held_out):
    """5-fold (10 trials of each condition held out, 20 shuffles): within 3 in all but a
    few folds, never off by more than 4; halves (25 of each, chosen on the other 150):
    within 5. Regressions widen these (the rule before: 5-fold 6, leave-one-out 7)."""
    five = held_out["5-fold"]
    assert len(five) == 100
    within = [all(abs(c["accepted"] - c["authors"]) <= 3 for c in f["conditions"].values()) for f in five]
    assert np.mean(within) >= 0.98
    assert max(calibration.worst(five).values()) <= 4
    assert np.mean([f["agreement"] for f in five]) >= 0.90
    assert max(calibration.worst(held_out["halves"]).values()) <= 5


def test_bias_file_is_what_the_calibration_gives(ref, held_out):
    """waves_bias.json (Table 1's bias column) is regenerated with the rule it describes."""
    assert calibration.bias(held_out) == calibration.load_bias()
    data = calibration.load_bias()
    assert data["rule"]["window"] == calibration.DEFAULT["window"]
    b, sd = calibration.expected_bias("H-GR-AMB", 50, data)
    c = data["conditions"]["H-GR-AMB"]
    assert b == pytest.approx(c["bias_per_100"] / 2) and sd == pytest.approx(c["sd_per_100"] / np.sqrt(2))
    assert calibration.expected_bias("H-P-AMB-other-world", 50, data) is None


def test_counts_hold_under_digitisation_noise(ref):
    """Noise of 5 points on every digitised point (a second digitisation of the same
    plots) moves no condition's count by more than 4, and none by more than 1.5 on
    average; the rule before lost 6 H-P-AMB trials on average (up to 9)."""
    after = calibration.noise_shift(ref)
    for name, s in after.items():
        assert abs(s["mean"]) <= 1.5 and s["largest"] <= 4, (name, s)
    before = calibration.noise_shift(ref, BEFORE)
    assert before["H-P-AMB"]["mean"] <= -4


def test_the_rule_in_words_and_its_recorded_parameters_follow_its_constants(monkeypatch):
    """The report's prose and a summary's record of the rule are made from waves.py's
    constants, not restated beside them."""
    monkeypatch.setattr(waves, "WAVES_WINDOW", 3000.0)
    monkeypatch.setattr(waves, "WAVES_STEP", 20.0)
    monkeypatch.setattr(waves, "SPIKE", 5)
    text = waves.rule_text()
    assert "consecutive 3000-iteration windows" in text and "changes by 20 points or more" in text
    assert "running median of five windows, so that a spike shorter than three windows" in text
    assert waves.rule_parameters()["window"] == 3000.0 and waves.rule_parameters()["step"] == 20.0
