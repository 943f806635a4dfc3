"""The random choices of the learner, each with its tie rule, on the trial's generator."""
from __future__ import annotations

import numpy as np


def break_tie(candidates, rule: str, rng: np.random.Generator):
    """One of ``candidates`` (a non-empty sequence): uniform ('random') or the first."""
    if len(candidates) == 1 or rule == "first":
        return candidates[0]
    return candidates[int(rng.integers(len(candidates)))]


def proportional(weights: np.ndarray, epsilon: float, rng: np.random.Generator) -> int:
    """Index: uniform with probability epsilon (or while every weight is 0), otherwise
    proportional to the (non-negative) weights."""
    n = len(weights)
    if rng.random() < epsilon:
        return int(rng.integers(n))
    total = float(np.sum(weights))
    if not total > 0.0:
        return int(rng.integers(n))
    cum = np.cumsum(weights)
    i = int(np.searchsorted(cum, rng.random() * cum[-1], side="right"))
    return min(i, n - 1)


def greedy(weights: np.ndarray, epsilon: float, rule: str, rng: np.random.Generator) -> int:
    """Index: uniform with probability epsilon, otherwise the largest weight (ties by rule)."""
    n = len(weights)
    if rng.random() < epsilon:
        return int(rng.integers(n))
    best = np.flatnonzero(weights == np.max(weights))
    return int(break_tie(best, rule, rng))


def closest(sqdists, rule: str, rng: np.random.Generator) -> int:
    """Index of the smallest distance, exact ties by rule (e.g. two tools whose nearest
    stored outcome is the same ball at rest)."""
    d = np.asarray(sqdists, dtype=float)
    return int(break_tie(np.flatnonzero(d == d.min()), rule, rng))
