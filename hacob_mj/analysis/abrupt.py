"""Abrupt changes of behaviour curves, exactly as docs/model.md#measures (Table 1)."""
from __future__ import annotations

import numpy as np

ABRUPT_WINDOW = 10    # bins of the running mean (10 x 100 = 1000 iterations)
ABRUPT_STEP = 10.0    # a change of this many percentage points or more is abrupt


def abrupt_changes(curve: np.ndarray, window: int = ABRUPT_WINDOW, step: float = ABRUPT_STEP) -> int:
    """Running mean over ``window`` bins, keep every ``window``-th value, count the steps
    between consecutive kept values of ``step`` points or more."""
    curve = np.asarray(curve, dtype=float)
    if curve.ndim != 1:
        raise ValueError(f"abrupt_changes: a curve is 1-D, got shape {curve.shape}")
    if curve.shape[0] < window:
        return 0
    mean = np.convolve(curve, np.ones(window) / window, mode="valid")[::window]
    # bins are whole percentages, so a step of exactly `step` is common: rounding keeps
    # the convolution's last-bit error from turning 10.0 into 9.999...
    return int((np.round(np.abs(np.diff(mean)), 9) >= step).sum())


def trial_abrupt_changes(pct: np.ndarray, window: int = ABRUPT_WINDOW, step: float = ABRUPT_STEP) -> int:
    """A trial's count: the sum over its behaviour curves (rows of ``pct``)."""
    return int(sum(abrupt_changes(row, window, step) for row in np.asarray(pct)))
