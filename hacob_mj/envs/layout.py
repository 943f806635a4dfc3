"""The order of a world's outcome vector (``OutcomeLayout``): plain data, no simulator."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

AXES = "xyz"
# the paper's sample steps (0-based) of the per-step channels, at which both tool-use
# worlds (planar and 3-D) sample their outcomes: the one place they are written
PAPER_SAMPLE_STEPS = (15, 32, 49)


@dataclass(frozen=True)
class OutcomeLayout:
    """The order of the outcome vector, written once per world (docs/model.md#the-world).

    The outcome holds every sampled channel's values at ``sample_steps``, channel by
    channel, then the values taken once at the end of the episode (``final``). The
    worlds write their outcomes by it, and the spec's spaces, behaviour rule and
    exploration indices are taken from it, so an index is never written by hand twice.

    A channel that is a coordinate of a point is named ``<point>_<x|y|z>`` (``hand_x``,
    ``stick1_y``: stick 1's magnet, ``ball_z``); other names are scalars (``gripper``,
    ``box``, ``dist``). ``split`` reads a name so.

    ``discrete`` names the sampled channels that take only a few exact values (the
    gripper's +1 and -1): the learner groups stored outcomes by them to search faster
    (``hacob_mj.agent.grouped_index``). It changes no answer, only the speed.
    """

    sample_steps: tuple[int, ...]
    sampled: tuple[str, ...]
    final: tuple[str, ...]
    discrete: tuple[str, ...] = ()

    def __post_init__(self):
        names = self.sampled + self.final
        if len(set(names)) != len(names):
            raise ValueError(f"outcome layout: repeated channel names in {names}")
        steps = list(self.sample_steps)
        if not steps or steps != sorted(set(steps)) or steps[0] < 0:
            raise ValueError(f"outcome layout: sample steps must increase from >= 0; got {self.sample_steps}")
        unknown = [name for name in self.discrete if name not in self.sampled]
        if unknown:
            raise ValueError(f"outcome layout: discrete channels {unknown} are not sampled channels")

    def discrete_indices(self) -> frozenset[int]:
        """Indices of every sample of the ``discrete`` channels."""
        return frozenset(self.index(name, k) for name in self.discrete for k in range(self.n_samples))

    @property
    def n_samples(self) -> int:
        return len(self.sample_steps)

    @property
    def dim(self) -> int:
        return len(self.sampled) * self.n_samples + len(self.final)

    def index(self, name: str, sample: int | None = None) -> int:
        """Index of the final value ``name``, or of sample ``sample`` (negative: from the
        last) of the sampled channel ``name``."""
        if name in self.final:
            if sample is not None:
                raise ValueError(f"outcome layout: {name!r} is a final value, it has no samples")
            return len(self.sampled) * self.n_samples + self.final.index(name)
        if name not in self.sampled:
            raise KeyError(f"outcome layout has no channel {name!r}; channels: {', '.join(self.sampled + self.final)}")
        if sample is None:
            raise ValueError(f"outcome layout: {name!r} is sampled; say which sample")
        k = range(self.n_samples)[sample]
        return self.sampled.index(name) * self.n_samples + k

    def last(self, name: str) -> int:
        """Index of ``name``'s value at the end of the episode: its last sample, or the
        final value."""
        return self.index(name, -1) if name in self.sampled else self.index(name)

    def final_xy(self, point: str) -> tuple[int, int]:
        """Indices of ``point``'s x and y at the end of the episode (exploration grids)."""
        return self.last(f"{point}_x"), self.last(f"{point}_y")

    def span(self, first: str, last: str | None = None) -> slice:
        """The values from channel ``first`` to channel ``last`` (default: ``first``),
        both included, in layout order: e.g. a sensory space."""
        last = first if last is None else last
        start = self.index(first, 0) if first in self.sampled else self.index(first)
        stop = self.last(last) + 1
        if stop <= start:
            raise ValueError(f"outcome layout: {last!r} comes before {first!r}")
        return slice(start, stop)

    def vector(self, per_channel: Mapping[str, float]) -> np.ndarray:
        """A vector in this layout with one number per channel, repeated at each sample
        of a sampled channel (e.g. the clipping bounds)."""
        missing = [name for name in self.sampled + self.final if name not in per_channel]
        if missing:
            raise KeyError(f"outcome layout: no value for {', '.join(missing)}")
        return np.array([float(per_channel[name]) for name in self.sampled for _ in self.sample_steps]
                        + [float(per_channel[name]) for name in self.final])

    def assemble(self, values: Mapping[str, np.ndarray]) -> np.ndarray:
        """Outcomes (n, dim) from each sampled channel's values at the sample steps, shape
        (n, n_samples), and each final value, shape (n,)."""
        n = len(values[self.final[0] if self.final else self.sampled[0]])
        out = np.empty((n, self.dim))
        for name, place in self._places():
            out[:, place] = values[name]
        return out

    def _places(self) -> list[tuple[str, slice | int]]:
        """(channel, its slice or index) in layout order, worked out once per layout."""
        places = self.__dict__.get("_places_cache")
        if places is None:
            places = [(name, self.span(name)) for name in self.sampled] + \
                     [(name, self.index(name)) for name in self.final]
            object.__setattr__(self, "_places_cache", places)   # frozen: a cache, not a field
        return places

    @staticmethod
    def split(name: str) -> tuple[str, int | None]:
        """(point, axis) of a coordinate channel (``"stick1_y"`` -> ``("stick1", 1)``),
        (name, None) of a scalar."""
        point, sep, axis = name.rpartition("_")
        if sep and len(axis) == 1 and axis in AXES:
            return point, AXES.index(axis)
        return name, None
