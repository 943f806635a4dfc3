"""Behaviour categories of episodes and their curves (docs/model.md#measures).

An episode is 'object' when the ball moved, else 'stick' when a magnet moved, else
'hand'. The indices and rest values come from the world's ``BehaviourRule``, so a world
with another outcome layout is measured by the same code.
"""
from __future__ import annotations

import numpy as np

from ..envs.spec import BehaviourRule

CATEGORIES = ("hand", "stick", "object")
HAND, STICK, OBJECT = 0, 1, 2
BIN = 100  # iterations per point of a behaviour curve (the paper's bins)


def _moved(s: np.ndarray, entries, tolerance: float) -> np.ndarray:
    moved = np.zeros(s.shape[0], dtype=bool)
    for index, rest in entries:
        moved |= np.abs(s[:, index] - rest) > tolerance
    return moved


def behaviour(s: np.ndarray, rule: BehaviourRule) -> np.ndarray:
    """Category code per episode (0 hand, 1 stick, 2 object) for outcomes ``s`` (n, d)."""
    s = np.asarray(s, dtype=float)
    if s.ndim != 2:
        raise ValueError(f"behaviour: outcomes must be 2-D (episodes, dims), got shape {s.shape}")
    codes = np.full(s.shape[0], HAND, dtype=np.int8)
    codes[_moved(s, rule.stick, rule.tolerance)] = STICK
    codes[_moved(s, rule.object, rule.tolerance)] = OBJECT
    return codes


def behaviour_curves(codes: np.ndarray, bin_size: int = BIN) -> tuple[np.ndarray, np.ndarray]:
    """Percentage of each category in consecutive bins of ``bin_size`` episodes.

    Returns (centres, pct) with centres the bins' middle iteration (0-based episodes,
    bootstrap included: with a 100-episode bootstrap the first bin is exactly it) and pct
    of shape (3, n_bins) in CATEGORIES order. An incomplete last bin is left out, so every
    point is a percentage of the same number of episodes.
    """
    codes = np.asarray(codes)
    if bin_size < 1:
        raise ValueError(f"behaviour_curves: bin_size must be >= 1, got {bin_size}")
    n_bins = codes.shape[0] // bin_size
    if n_bins == 0:
        raise ValueError(f"behaviour_curves: {codes.shape[0]} episodes, fewer than one bin of {bin_size}")
    binned = codes[: n_bins * bin_size].reshape(n_bins, bin_size)
    pct = np.stack([(binned == c).mean(axis=1) * 100.0 for c in range(len(CATEGORIES))])
    centres = (np.arange(n_bins) + 0.5) * bin_size
    return centres, pct


def late_percentages(codes: np.ndarray, iterations: int, fraction: float = 0.2) -> dict[str, float]:
    """Share (%) of each category over the last ``fraction`` of the iterations."""
    k = max(1, int(round(iterations * fraction)))
    tail = np.asarray(codes)[-k:]
    return {name: float((tail == c).mean() * 100.0) for c, name in enumerate(CATEGORIES)}
