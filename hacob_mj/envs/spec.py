"""What a world tells the learner and the measures about itself, as plain data.

A ``WorldSpec`` is everything outside the world that depends on it: the motor and sensory
spaces with their bounds, the hierarchy of sensorimotor modules the HACOB learner builds on
them, and how the measures read an outcome (behaviour categories, exploration grids). It is
cheap to build and needs no simulator, so the analysis of a trial file can ask for the
spec of the world that produced it without loading MuJoCo.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .layout import OutcomeLayout


@dataclass(frozen=True)
class Space:
    """A named slice of a vector (motor or sensory) with its bounds."""

    name: str
    slice: slice
    low: np.ndarray
    high: np.ndarray

    @property
    def dim(self) -> int:
        return self.slice.stop - self.slice.start

    @property
    def diagonal(self) -> float:
        return float(np.linalg.norm(self.high - self.low))


@dataclass(frozen=True)
class Module:
    """One sensorimotor model of the hierarchy: it maps ``input`` to ``output``.

    ``input`` is ``"motor"`` for the bottom module, else the name of a sensory space that
    is the output of the module(s) below. ``number`` follows docs/model.md#hierarchy (1-6 in 2D).
    """

    number: int
    name: str
    input: str
    output: str


@dataclass(frozen=True)
class BehaviourRule:
    """docs/model.md#measures: 'object' if the ball moved, else 'stick' if a magnet moved.

    Each entry is (outcome index, rest value); a value counts as moved when it differs
    from its rest value by more than ``tolerance``.
    """

    object: tuple[tuple[int, float], ...]
    stick: tuple[tuple[int, float], ...]
    tolerance: float = 0.01


def check_revision(revision, where: str) -> None:
    """A world's revision is an integer >= 1 (``WorldSpec.revision``); ValueError otherwise."""
    if not isinstance(revision, int) or isinstance(revision, bool) or revision < 1:
        raise ValueError(f"{where}: revision must be an integer >= 1; got {revision!r}")


@dataclass(frozen=True)
class WorldSpec:
    name: str
    motor_dim: int
    motor_low: np.ndarray
    motor_high: np.ndarray
    sensory_low: np.ndarray          # the clipping bounds, also the goal-sampling bounds
    sensory_high: np.ndarray
    spaces: dict[str, Space]
    hierarchy: tuple[Module, ...]
    # module number -> the modules it may delegate to for its input space, in the order
    # tool choice reports them (2D: module 4 chooses between 3 = stick 1 and 6 = stick 2).
    tool_choice: dict[int, tuple[int, ...]]
    behaviour: BehaviourRule
    # exploration measures: name -> (x index, y index) of the final position in s
    exploration: dict[str, tuple[int, int]]
    exploration_bounds: tuple[float, float, float, float]   # xmin, xmax, ymin, ymax
    exploration_cells: int = 100
    box_index: int | None = None          # index in s of the number of the box reached
    # the spaces a flat learner sees and aims at, in order (empty: the whole sensory
    # vector). The authors' F-RGB saw hand and stick 1 only (docs/model.md#the-learner).
    flat_spaces: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict)
    layout: OutcomeLayout | None = None   # the outcome's order (the MuJoCo worlds need it)
    # the DMP parameter set that turns motor parameters into commands (``hacob_mj.dmp``);
    # None for a world that does not use the package's DMPs
    dmp: str | None = None
    # which version of the world's physics and rules: raised whenever a change to the world
    # changes any outcome's bytes, so that its trials and their summaries, recorded with
    # it, are never taken for the same trials as before (docs/extending.md#changing-a-world)
    revision: int = 1

    def __post_init__(self):
        check_revision(self.revision, f"world {self.name!r}")
        if self.layout is not None and self.layout.dim != self.sensory_dim:
            raise ValueError(f"world {self.name!r}: its outcome layout has {self.layout.dim} values, "
                             f"its sensory bounds {self.sensory_dim}")

    @property
    def sensory_dim(self) -> int:
        return int(self.sensory_low.shape[0])

    def clip(self, s: np.ndarray) -> np.ndarray:
        """Outcomes (..., sensory_dim) clipped to the sensory bounds, as every world returns
        them (``World.execute``) and the dm_control tasks observe them."""
        return np.clip(s, self.sensory_low, self.sensory_high)

    def module(self, number: int) -> Module:
        for mod in self.hierarchy:
            if mod.number == number:
                return mod
        raise KeyError(f"world {self.name!r} has no module {number}")

    def flat_outputs(self, whole: bool = False) -> tuple[slice | np.ndarray, np.ndarray, np.ndarray]:
        """(where in s, low, high) of what a flat module sees: ``flat_spaces`` joined (a
        slice when they are contiguous), or the whole sensory vector with ``whole``."""
        if whole or not self.flat_spaces:
            return slice(0, self.sensory_dim), self.sensory_low, self.sensory_high
        idx = np.concatenate([np.arange(self.spaces[n].slice.start, self.spaces[n].slice.stop)
                              for n in self.flat_spaces])
        where = (slice(int(idx[0]), int(idx[-1]) + 1)
                 if np.array_equal(idx, np.arange(idx[0], idx[-1] + 1)) else idx)
        return where, self.sensory_low[idx].copy(), self.sensory_high[idx].copy()

    def space_bounds(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the motor space (``"motor"``) or of a sensory space."""
        if name == "motor":
            return self.motor_low, self.motor_high
        sp = self.spaces[name]
        return sp.low, sp.high


# The paper's six modules (docs/model.md#the-learner), over spaces named hand, stick1, stick2,
# object and boxes; any world that names its spaces so (2D and 3D do) reuses them.
TOOL_HIERARCHY = (
    Module(1, "arm", "motor", "hand"),
    Module(2, "hand-stick1", "hand", "stick1"),
    Module(3, "stick1-object", "stick1", "object"),
    Module(4, "object-boxes", "object", "boxes"),
    Module(5, "hand-stick2", "hand", "stick2"),
    Module(6, "stick2-object", "stick2", "object"),
)
TOOL_CHOICE = {4: (3, 6)}   # module 4 reaches its S_object goal with stick 1 (3) or stick 2 (6)
# the paper's exploration measures (docs/model.md#measures) and the point each follows
TOOL_EXPLORATION = {"hand": "hand", "stick_1": "stick1", "stick_2": "stick2", "object": "ball"}
