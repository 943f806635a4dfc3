"""The sensorimotor model of one module: stored (input, output) pairs and the
nearest-neighbour inverse of DESIGN.md section 5.

Outputs are kept once per distinct value with the list of rows that produced it: most
episodes leave the sticks and the ball at rest, so thousands of stored outputs are
identical, and the inverse must pick uniformly among *all* of them (the 2016 KD-tree,
rebuilt at every insert, returned a different one as the data grew; always taking the
first changes the dynamics). With distinct values indexed once, a tie costs one draw.
"""
from __future__ import annotations

import numpy as np

from .nn_index import ExactIndex


def _key(y: np.ndarray) -> bytes:
    return (y + 0.0).tobytes()     # + 0.0: -0.0 and 0.0 are the same point


class SensorimotorModel:
    """Inputs in a box [low, high] (the motor space or a sensory space), outputs of ``out_dim``.

    ``noise_sigma`` (per input dimension) makes the inverse explore: Gaussian noise, then
    clipping to the input bounds. ``tie_rule`` "random" draws uniformly among every stored
    pair whose output is at the minimum distance; "first" takes the earliest stored.
    """

    def __init__(self, in_low, in_high, out_dim: int, noise_sigma=None, tie_rule: str = "random"):
        self.in_low = np.asarray(in_low, dtype=float)
        self.in_high = np.asarray(in_high, dtype=float)
        self.in_dim = int(self.in_low.shape[0])
        self.out_dim = int(out_dim)
        self.noise_sigma = None if noise_sigma is None else np.asarray(noise_sigma, dtype=float)
        if tie_rule not in ("random", "first"):
            raise ValueError(f"tie_rule must be 'random' or 'first'; got {tie_rule!r}")
        self.tie_rule = tie_rule
        self._x = np.empty((1024, self.in_dim))
        self._n = 0
        # distinct outputs; always the scan, never a tree: goals are uniform in the bounds,
        # mostly far from the (degenerate: curves, clusters) outcomes, where a KD-tree
        # visits most of its leaves (measured slower than the scan at 8k-30k distinct
        # outcomes of a real trial, 2-D to 9-D; see hacob_mj.agent.nn_index)
        self._index = ExactIndex(self.out_dim, use_tree=False)
        self._ids: dict[bytes, int] = {}           # output value -> distinct id
        self._members: list[list[int]] = []        # distinct id -> rows, in insertion order

    def __len__(self) -> int:
        return self._n

    @property
    def n_distinct(self) -> int:
        return len(self._members)

    @property
    def inputs(self) -> np.ndarray:
        return self._x[: self._n]

    def add(self, x, y) -> None:
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.shape != (self.in_dim,) or y.shape != (self.out_dim,):
            raise ValueError(f"sensorimotor pair must have shapes ({self.in_dim},), ({self.out_dim},); "
                             f"got {x.shape}, {y.shape}")
        if self._n == self._x.shape[0]:
            grown = np.empty((2 * self._n, self.in_dim))
            grown[: self._n] = self._x[: self._n]
            self._x = grown
        row = self._n
        self._x[row] = x
        self._n += 1
        key = _key(y)
        uid = self._ids.get(key)
        if uid is None:
            self._ids[key] = self._index.add(y)
            self._members.append([row])
        else:
            self._members[uid].append(row)

    def _tied(self, y: np.ndarray) -> tuple[np.ndarray | list[int], float]:
        """Distinct ids at the minimum distance to y and that squared distance."""
        uid = self._ids.get(_key(y))
        if uid is not None:
            return [uid], 0.0
        return self._index.nearest(y)

    def nearest_rows(self, y) -> list[int]:
        """Every stored row whose output is at the minimum distance to y (ascending)."""
        uids, _ = self._tied(np.asarray(y, dtype=float))
        return sorted(r for u in uids for r in self._members[u])

    def nearest_sqdist(self, y) -> float:
        """Squared distance from y to the nearest stored output (inf when empty)."""
        if self._n == 0:
            return float("inf")
        return self._tied(np.asarray(y, dtype=float))[1]

    def _pick(self, uids, rng: np.random.Generator) -> int:
        members = self._members
        if self.tie_rule == "first":
            return min(members[u][0] for u in uids)
        if len(uids) == 1:
            rows = members[uids[0]]
            return rows[0] if len(rows) == 1 else rows[int(rng.integers(len(rows)))]
        sizes = [len(members[u]) for u in uids]
        r = int(rng.integers(sum(sizes)))
        for u, size in zip(uids, sizes):
            if r < size:
                return members[u][r]
            r -= size
        raise AssertionError("unreachable")

    def inverse(self, y, rng: np.random.Generator) -> np.ndarray:
        """The input to reach output y: a stored input (uniform among exact ties), plus
        the exploration noise if this model has some; uniform in the bounds when empty."""
        if self._n == 0:
            x = rng.uniform(self.in_low, self.in_high)
        else:
            y = np.asarray(y, dtype=float)
            x = self._x[self._pick(self._tied(y)[0], rng)].copy()
        if self.noise_sigma is not None:
            x = np.clip(x + rng.normal(0.0, self.noise_sigma), self.in_low, self.in_high)
        return x
