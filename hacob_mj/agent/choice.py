"""The random choices of the learner, each with its tie rule, on the trial's generator.

Each function draws from ``rng`` in a fixed order (the epsilon test first, then the
choice), so a rule built from them is a pure function of the generator's state."""
from __future__ import annotations

import math

import numpy as np


def break_tie(candidates, rule: str, rng: np.random.Generator):
    """One of ``candidates`` (a non-empty sequence): uniform ('random') or the first."""
    if len(candidates) == 1 or rule == "first":
        return candidates[0]
    return candidates[int(rng.integers(len(candidates)))]


def weighted(weights, rng: np.random.Generator) -> int:
    """Index with probability proportional to the (non-negative) weights; uniform while
    every weight is 0."""
    n = len(weights)
    weights = [float(w) for w in weights]
    total = sum(weights)
    if not total > 0.0:
        return int(rng.integers(n))
    r = rng.random() * total
    acc = 0.0
    for i, w in enumerate(weights):
        acc += w
        if r < acc:
            return i
    return max(i for i, w in enumerate(weights) if w > 0)   # r rounded up to the total


def proportional(weights, epsilon: float, rng: np.random.Generator) -> int:
    """Index: uniform with probability epsilon (or while every weight is 0), otherwise
    proportional to the (non-negative) weights."""
    if rng.random() < epsilon:
        return int(rng.integers(len(weights)))
    return weighted(weights, rng)


def best(weights, rule: str, rng: np.random.Generator) -> int:
    """Index of the largest weight, ties by rule."""
    weights = np.asarray(weights, dtype=float)
    return int(break_tie(np.flatnonzero(weights == np.max(weights)), rule, rng))


def greedy(weights, epsilon: float, rule: str, rng: np.random.Generator) -> int:
    """Index: uniform with probability epsilon, otherwise the largest weight (ties by rule)."""
    if rng.random() < epsilon:
        return int(rng.integers(len(weights)))
    return best(weights, rule, rng)


def softmax(weights, temperature: float, rng: np.random.Generator) -> int:
    """Index with probability proportional to exp(w / temperature); uniform while the
    weights sum to 0 (explauto's ``softmax_choice``, which the 2016 supervisor called)."""
    weights = [float(w) for w in weights]
    if sum(weights) == 0.0:
        return int(rng.integers(len(weights)))
    top = max(weights)
    return weighted([math.exp((w - top) / temperature) for w in weights], rng)


def closest(sqdists, rule: str, rng: np.random.Generator) -> int:
    """Index of the smallest distance, exact ties by rule (e.g. two tools whose nearest
    stored outcome is the same ball at rest)."""
    d = np.asarray(sqdists, dtype=float)
    return int(break_tie(np.flatnonzero(d == d.min()), rule, rng))
