"""The episode interface the learner uses, the same for every world.

A world turns motor parameters into a sensory outcome: ``execute(m)`` for one episode,
``execute_batch(M)`` for many. Subclasses implement ``_execute_batch`` on validated,
clipped input; this class checks shapes and values and clips the outcome to its bounds.
"""
from __future__ import annotations

import numpy as np

from ..dmp import check_motor
from .spec import WorldSpec


class SimulationError(RuntimeError):
    """The simulator reported an instability during an episode: its outcome is refused."""


class World:
    spec: WorldSpec

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def spaces(self):
        return self.spec.spaces

    @property
    def motor_dim(self) -> int:
        return self.spec.motor_dim

    @property
    def sensory_dim(self) -> int:
        return self.spec.sensory_dim

    def execute(self, m) -> np.ndarray:
        """One episode from rest: m (motor_dim,) -> s (sensory_dim,)."""
        x = np.asarray(m, dtype=float)
        if x.shape != (self.motor_dim,) or not np.isfinite(x).all():
            if x.ndim != 1:
                raise ValueError(f"execute takes one motor vector of shape ({self.motor_dim},); "
                                 f"got shape {np.shape(m)} (use execute_batch for several)")
            check_motor(x, self.motor_dim)                 # says what else is wrong
        raw = self._execute_one(np.clip(x, self.spec.motor_low, self.spec.motor_high))
        return self.spec.clip(raw)

    def _execute_one(self, m: np.ndarray) -> np.ndarray:
        """``_execute_batch`` of one validated, clipped vector (a world may do it cheaper:
        the learner runs one episode per iteration)."""
        return self._execute_batch(m[None])[0]

    def execute_batch(self, M) -> np.ndarray:
        """Independent episodes, each from rest: M (n, motor_dim) -> S (n, sensory_dim)."""
        if np.ndim(M) != 2:
            raise ValueError(f"execute_batch takes shape (n, {self.motor_dim}); got {np.shape(M)}")
        params = np.clip(check_motor(M, self.motor_dim), self.spec.motor_low, self.spec.motor_high)
        raw = self._execute_batch(params)
        return self.spec.clip(raw)

    def _execute_batch(self, M: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError
