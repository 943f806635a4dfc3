"""An automated rule for the paper's overlapping-waves criteria (Table 1).

The authors judged by eye whether stick and object behaviours "increase from 0 to more
than 10 % (potentially after an initial phase with a steady low value), are followed by a
curve with small slope and no abrupt changes, and object starts to rise at least 1000
iterations after stick". The rule, in three sentences:

    Each curve is read as its median over consecutive windows of 2000 iterations, then
    as the running median of three windows, so that a spike shorter than two windows
    does not count. A curve has risen at the first window above 10 % or above half its
    final level (its median over the second half of the trial), whichever is lower; the
    step out of that window still belongs to the rise, which may be steep. A trial meets
    the criteria when the stick and object final levels both exceed 10 %, the object
    rises at least 1000 iterations after the stick, and after its rise neither curve
    changes by 15 points or more between consecutive windows.

Why each part: the paper asks for no abrupt change in what *follows* the rise, and the
authors accepted trials whose curves rose by 20-30 points in 2000 iterations; counting the
rise as an abrupt change made the rule reject them (its largest error, in H-P-AMB). The
medians keep short spikes and the noise of digitised curves from counting as abrupt
changes. Window, step and half level were cross-validated against the authors' verdicts
on 300 of their trials (``docs/waves-calibration.md``); 10 % and 1000 iterations are the
paper's. The hand curve is not judged (its fall when tools are first used is abrupt in
trials the authors accepted). Trials shorter than two windows cannot show the pattern and
are rejected. Two consequences of the windows: the 1000-iteration gap amounts to "the
object rises in a later window than the stick", and the paper's "from 0" is not checked
(a curve already above its rise level in the first window rises there).
"""
from __future__ import annotations

import numpy as np

WAVES_WINDOW = 2000.0   # iterations per judging window
WAVES_STEP = 15.0       # percentage points: a change of this many or more between windows is abrupt
RISE = 10.0         # the paper's "more than 10 %"
GAP = 1000.0        # the paper's "at least 1000 iterations after"
HALF = 0.5          # a curve has risen when above this fraction of its final level (or 10 %)
SPIKE = 3           # windows in the running median (1: none)
RISE_STEPS = 1      # steps out of the rise window that belong to the rise (0: none)
STATISTIC = "median"   # of the points in a window ("mean": the rule before the cross-validation)
GRAIN = 100.0       # resampling step for coarse curves (the paper's bin)


_COUNTS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def _count(n: int) -> str:
    return _COUNTS[n] if 0 <= n < len(_COUNTS) else str(n)


def rule_parameters() -> dict:
    """The rule's parameters, recorded beside a verdict (a trial summary's ``waves``)."""
    return {"window": WAVES_WINDOW, "step": WAVES_STEP, "rise": RISE, "gap": GAP, "half_level": HALF,
            "spike": SPIKE, "rise_steps": RISE_STEPS, "statistic": STATISTIC}


def rule_text() -> str:
    """The rule in three sentences, as a report prints it (``waves_rule``), its numbers
    taken from the constants above so that the report cannot describe another rule."""
    half = "half" if HALF == 0.5 else f"{HALF:g} of"
    return (f"Each curve is read as its {STATISTIC} over consecutive {WAVES_WINDOW:.0f}-iteration windows, then "
            f"as the running median of {_count(SPIKE)} windows, so that a spike shorter than "
            f"{_count(SPIKE // 2 + 1)} windows does not count. A curve has risen at the first window above "
            f"{RISE:g} % or above {half} its final level (median over the second half), whichever is lower; "
            "the step out of that window still belongs to the rise, which may be steep. A trial meets the "
            f"criteria when stick and object final levels exceed {RISE:g} %, the object rises at least "
            f"{GAP:.0f} iterations after the stick, and after its rise neither curve changes by {WAVES_STEP:g} "
            "points or more between consecutive windows.")


def _validate(iterations, hand, stick, obj) -> tuple[np.ndarray, ...]:
    arrays = []
    for name, a in (("iterations", iterations), ("hand", hand), ("stick", stick), ("object", obj)):
        a = np.asarray(a, dtype=float)
        if a.ndim != 1:
            raise ValueError(f"overlapping_waves: {name} must be 1-D, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"overlapping_waves: {name} contains NaN or infinite values")
        arrays.append(a)
    x = arrays[0]
    if len({a.shape[0] for a in arrays}) != 1:
        raise ValueError("overlapping_waves: iterations, hand, stick and object must have equal "
                         f"lengths, got {[a.shape[0] for a in arrays]}")
    if x.shape[0] < 2:
        raise ValueError("overlapping_waves: need at least 2 points")
    if np.any(np.diff(x) <= 0):
        raise ValueError("overlapping_waves: iterations must be strictly increasing")
    for name, a in zip(("hand", "stick", "object"), arrays[1:]):
        if a.min() < 0.0 or a.max() > 100.0:
            raise ValueError(f"overlapping_waves: {name} must be percentages in [0, 100], "
                             f"got range [{a.min():g}, {a.max():g}]")
    return tuple(arrays)


def window_levels(iterations: np.ndarray, curve: np.ndarray, window: float = WAVES_WINDOW,
                  statistic: str = STATISTIC) -> tuple[np.ndarray, np.ndarray]:
    """Medians (or means) of a curve over consecutive windows of ``window`` iterations
    from its first point, whatever its resolution: coarse curves are first interpolated
    to 100-iteration steps, fine ones are read as they are. Returns (window centres,
    levels)."""
    if statistic not in ("median", "mean"):
        raise ValueError(f"window_levels: statistic must be 'median' or 'mean', got {statistic!r}")
    x = np.asarray(iterations, dtype=float)
    y = np.asarray(curve, dtype=float)
    grain = min(GRAIN, float(np.median(np.diff(x))))
    grid = np.arange(x[0], x[-1] + grain * 1e-6, grain)
    values = np.interp(grid, x, y)
    per = max(1, int(round(window / grain)))
    k = grid.shape[0] // per
    if k == 0:
        return np.zeros(0), np.zeros(0)
    centres = grid[: k * per].reshape(k, per).mean(axis=1)
    blocks = values[: k * per].reshape(k, per)
    return centres, (np.median(blocks, axis=1) if statistic == "median" else blocks.mean(axis=1))


def running_median(levels: np.ndarray, width: int = SPIKE) -> np.ndarray:
    """Running median over ``width`` (odd) consecutive values, the end values repeated at
    the edges: removes excursions of up to width // 2 values and keeps steps sharp."""
    if width < 1 or width % 2 == 0:
        raise ValueError(f"running_median: width must be odd and >= 1, got {width}")
    m = np.asarray(levels, dtype=float)
    if width == 1 or m.size == 0:
        return m.copy()
    padded = np.pad(m, width // 2, mode="edge")
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, width), axis=1)


def judged_curves(iterations, stick, obj, *, window: float = WAVES_WINDOW, spike: int = SPIKE,
                  statistic: str = STATISTIC) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stick and object curves as the rule reads them: (window centres, stick, object)."""
    t, ms = window_levels(iterations, stick, window, statistic)
    _, mo = window_levels(iterations, obj, window, statistic)
    return t, running_median(ms, spike), running_median(mo, spike)


def criteria(iterations, hand, stick, object, *, window: float = WAVES_WINDOW, step: float = WAVES_STEP,
             half_level: float = HALF, spike: int = SPIKE, rise_steps: int = RISE_STEPS,
             statistic: str = STATISTIC) -> dict:
    """Each criterion of the rule and what it was computed from (for reports and checks).
    The keyword parameters exist for the calibration only (its cross-validation, and the
    rule before it, ``calibration.BEFORE``)."""
    x, _, s, o = _validate(iterations, hand, stick, object)
    t, ms, mo = judged_curves(x, s, o, window=window, spike=spike, statistic=statistic)
    return judge(t, ms, mo, step=step, half_level=half_level, rise_steps=rise_steps)


def judge(t: np.ndarray, ms: np.ndarray, mo: np.ndarray, *, step: float = WAVES_STEP,
          half_level: float = HALF, rise_steps: int = RISE_STEPS) -> dict:
    """The criteria on curves already read as the rule reads them (``judged_curves``)."""
    n = t.shape[0]
    out = {"windows": int(n), "long_enough": n >= 2}
    if n < 2:
        out.update(levels=False, order=False, smooth=False, valid=False)
        return out
    half = n // 2
    level_s, level_o = float(np.median(ms[half:])), float(np.median(mo[half:]))

    def rise(m, level):
        above = np.flatnonzero(m > min(RISE, half_level * level))
        return int(above[0]) if above.size else None

    def after_rise(m, k):
        return np.abs(np.diff(m[min(k + rise_steps, n - 1):])) if k is not None else np.zeros(0)

    ks, ko = rise(ms, level_s), rise(mo, level_o)
    out["stick_level"], out["object_level"] = level_s, level_o
    out["stick_rise"] = None if ks is None else float(t[ks])
    out["object_rise"] = None if ko is None else float(t[ko])
    out["levels"] = bool(level_s > RISE and level_o > RISE)
    out["order"] = bool(ks is not None and ko is not None and t[ko] - t[ks] >= GAP)
    steps = [after_rise(ms, ks), after_rise(mo, ko)]
    out["largest_step"] = float(max((st.max() for st in steps if st.size), default=0.0))
    out["smooth"] = bool(round(out["largest_step"], 9) < step)   # see abrupt.py on rounding
    out["valid"] = bool(out["levels"] and out["order"] and out["smooth"])
    return out


def overlapping_waves(iterations, hand, stick, object) -> bool:
    """Whether behaviour curves (percentages, any resolution) meet the paper's
    overlapping-waves criteria; see the module docstring for the rule."""
    return bool(criteria(iterations, hand, stick, object)["valid"])


def fill_hidden(hand: np.ndarray, stick: np.ndarray, obj: np.ndarray,
                iterations: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Complete digitised curves whose hidden parts are NaN (the reference data).

    Where one curve is hidden it is 100 minus the other two. Where two are hidden (under
    the legend, or near 0 under the axis), stick and object are interpolated in time
    from their own visible points and hand is their complement. Values are clipped to
    [0, 100] (the digitised curves do not sum to exactly 100).
    """
    X = np.stack([np.asarray(c, dtype=float).copy() for c in (hand, stick, obj)])
    x = np.asarray(iterations, dtype=float)
    hidden = np.isnan(X)
    one = hidden.sum(axis=0) == 1
    for k in range(3):
        where = hidden[k] & one
        X[k, where] = 100.0 - np.nansum(np.delete(X, k, axis=0)[:, where], axis=0)
    for k in (1, 2):
        where = np.isnan(X[k])
        if where.all():
            X[k] = 0.0
        elif where.any():
            X[k, where] = np.interp(x[where], x[~where], X[k, ~where])
    where = np.isnan(X[0])
    X[0, where] = 100.0 - X[1, where] - X[2, where]
    X = np.clip(X, 0.0, 100.0)
    return X[0], X[1], X[2]
