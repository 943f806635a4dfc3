"""The interest models of one module (docs/model.md#the-learner): goals, competence, progress.

Goals are drawn uniformly in the module's output bounds and scored by a competence.
``InterestModel`` is the specification's measure (docs/model.md#interest-model), the one the paper ran: the interest of a goal is how
much its competence differs from what was expected there (the mean competence of the k
nearest earlier goals), and the module's interest follows it with rate 1 / interest_rate.
``GlobalProgress`` is the other progress mode of the 2016 code's interest model (explauto's
``MiscRandomInterest``, ``progress_mode='global'``), which the paper did not use: the
change of competence over the module's recent goals, wherever they were.
"""
from __future__ import annotations

import math
from array import array

import numpy as np

from .nn_index import ExactIndex
from .prefix_knn import prefix_knn_blocks


def _mean(values: np.ndarray) -> float:
    """``np.mean`` of a non-empty 1-D float64 array, to the bit (its sum over the count),
    without its wrappers: once per scored goal."""
    return float(values.sum() / values.shape[0])


class ScoredGoals:
    """Goal sampling, competence and the scored goals' competences, shared by the measures
    (the base of an interest measure: docs/extending.md, "Adding a curiosity rule")."""

    def __init__(self, low, high, floor: float = 0.1):
        self.low = np.asarray(low, dtype=float)
        self.high = np.asarray(high, dtype=float)
        self.dim = int(self.low.shape[0])
        self.span = self.high - self.low
        self.diagonal = float(np.linalg.norm(self.span))
        if not self.diagonal > 0:
            raise ValueError("interest model: the goal space has zero extent")
        self.floor = float(floor)
        self._c = np.empty(1024)
        self._n = 0

    def __len__(self) -> int:
        return self._n

    @property
    def competences(self) -> np.ndarray:
        return self._c[: self._n]

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return self.low + self.span * rng.random(self.dim)

    def competence(self, goal, reached) -> float:
        """c = -max(|goal - reached|, floor) / diagonal of the goal bounds."""
        diff = np.asarray(goal, float) - np.asarray(reached, float)
        d = math.sqrt(float(diff @ diff))
        return -max(d, self.floor) / self.diagonal

    def record(self, c: float) -> None:
        """Add the competence ``c`` of a scored goal."""
        n = self._n
        if n == self._c.shape[0]:
            self._c = np.concatenate([self._c, np.empty(n)])
        self._c[n] = c
        self._n = n + 1


class InterestModel(ScoredGoals):
    """Local progress (docs/model.md#interest-model): the interest of a goal is |c - mean c of the k stored
    goals nearest to it|; the module interest moves towards it at rate 1 / rate.

    ``defer()``: when no rule reads the interest until the end (``Learner.defers_interest``),
    goals are stored as they are scored and their interests computed at the next read of
    ``interest`` or ``trajectory()``, many at a time (``prefix_knn``: the same numbers)."""

    def __init__(self, low, high, k: int = 20, window: int = 200, rate: int = 200,
                 floor: float = 0.1):
        super().__init__(low, high, floor)
        self.k, self.window, self.rate = int(k), int(window), int(rate)
        self._interest = 0.0
        self._goals = ExactIndex(self.dim)
        self._deferred = False
        self._pending = array("q")                 # stored goals scored, interest not yet
        self._trajectory: array | None = None

    @property
    def interest(self) -> float:
        if self._pending:
            self._catch_up()
        return self._interest

    @interest.setter
    def interest(self, value: float) -> None:
        if self._pending:
            self._catch_up()
        self._interest = float(value)

    def defer(self) -> None:
        """Score goals lazily from now on, and keep the module interest after each update
        (``trajectory``)."""
        self._deferred = True
        if self._trajectory is None:
            self._trajectory = array("d", [self.interest])

    def trajectory(self) -> np.ndarray:
        """The module interest when ``defer`` was called, then after each update since."""
        if self._trajectory is None:
            raise RuntimeError("the interest trajectory is kept only after defer()")
        if self._pending:
            self._catch_up()
        return np.array(self._trajectory)

    def expected(self, goal) -> float:
        """Mean competence of the k stored goals nearest to ``goal``; with k or fewer
        stored, of the last ``window`` ones; 0 with none."""
        n = len(self)
        if n > self.k:
            return _mean(self._c[self._goals.knn(goal, self.k)])
        return self._expected_few(n)

    def _expected_few(self, n: int) -> float:
        if n == 0:
            return 0.0
        return float(np.mean(self._c[max(0, n - self.window): n]))

    def update(self, goal, reached) -> tuple[float, float | None]:
        """Score a goal: returns (competence, interest of the goal); updates the module
        interest, then stores the goal. Deferred, the goal's interest is not known yet
        (None)."""
        goal = np.asarray(goal, dtype=float)
        c = self.competence(goal, reached)
        if self._deferred:
            self._pending.append(len(self))
            self.add(goal, c)
            return c, None
        i = abs(c - self.expected(goal))
        self._interest += (i - self._interest) / self.rate
        self.add(goal, c)
        return c, i

    def _catch_up(self) -> None:
        """The pending updates, in order: each goal against the goals stored before it."""
        pending, self._pending = np.frombuffer(self._pending, dtype=np.int64), array("q")
        blocks = prefix_knn_blocks(self._goals.points, pending[pending > self.k], self.k)
        near = (row for block in blocks for row in block)
        interest, c = self._interest, self._c
        for j in pending.tolist():
            expected = _mean(c[next(near)]) if j > self.k else self._expected_few(j)
            interest += (abs(float(c[j]) - expected) - interest) / self.rate
            self._trajectory.append(interest)
        self._interest = interest

    def add(self, goal, c: float) -> None:
        """Store a scored goal (without touching the module interest)."""
        self._goals.add(goal)
        self.record(c)


class GlobalProgress(ScoredGoals):
    """Global progress: the module interest is |mean of the second half - mean of the first
    half| of the last ``window`` competences (0 with fewer than 2), where the goals were
    does not matter. The 2016 code's interest model had this mode beside the local one."""

    def __init__(self, low, high, window: int = 200, floor: float = 0.1):
        super().__init__(low, high, floor)
        self.window = int(window)

    @property
    def interest(self) -> float:
        n = self._n
        if n < 2:
            return 0.0
        recent = self._c[max(0, n - self.window): n]
        half = len(recent) // 2
        return abs(float(np.mean(recent[half:])) - float(np.mean(recent[:half])))

    def update(self, goal, reached) -> tuple[float, float]:
        """Score and store a goal: returns (competence, the module interest after it)."""
        c = self.competence(goal, reached)
        self.record(c)
        return c, self.interest
