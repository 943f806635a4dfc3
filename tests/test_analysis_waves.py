"""The overlapping-waves rule: input checks, known curves, and agreement with the
authors' own verdicts on 300 of their trials (tests/data, a copy of the reference data
with percentages rounded to 0.1)."""
from pathlib import Path

import numpy as np
import pytest

from hacob_mj.analysis import behaviour_curves, overlapping_waves, waves_criteria
from hacob_mj.analysis.calibration import agreement, load_reference
from hacob_mj.analysis.synthetic import waves_codes
from hacob_mj.analysis.waves import fill_hidden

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


def test_agreement_with_the_authors():
    ref = load_reference(DATA)
    result = agreement(ref)
    assert result["trials"] == 300
    assert result["agreement"] >= 0.85
    for name, c in result["conditions"].items():
        assert abs(c["accepted"] - c["accepted_by_authors"]) <= 6, name
    # the flat conditions never show the pattern; H-GR-AMB's abrupt switches rarely pass
    assert result["conditions"]["F-RmB"]["accepted"] == result["conditions"]["F-RGB"]["accepted"] == 0
    assert result["conditions"]["H-GR-AMB"]["accepted"] < result["conditions"]["H-RMB"]["accepted"]


def test_rule_is_not_fitted_to_the_sample():
    """Window, step and half level chosen on one half of the trials (or on five
    conditions) still agree with the authors on the other part."""
    from hacob_mj.analysis.calibration import robustness

    r = robustness(load_reference(DATA))
    for split in r["splits"].values():
        assert split["agreement"] >= 0.83
    for name, c in r["leave_one_condition_out"].items():
        assert abs(c["accepted"] - c["accepted_by_authors"]) <= 6, name
    assert min(n["agreement"] for n in r["neighbours"] if n["step"] != 10.0) >= 0.83
