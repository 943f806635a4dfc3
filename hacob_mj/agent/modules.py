"""One learning module bound to a world: where its input and output live in (m, s), its
sensorimotor model and its interest model (the condition's interest measure)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..envs.spec import Module, WorldSpec
from . import strategies
from .conditions import Condition
from .sensorimotor import SensorimotorModel

MOTOR = "motor"


@dataclass
class LearningModule:
    spec: Module
    in_slice: slice | None            # None: the input is the motor vector m
    out_slice: slice | np.ndarray     # where the output is in s (indices: a flat module
                                      # seeing non-contiguous spaces)
    sm: SensorimotorModel
    interest: strategies.InterestMeasure
    children: tuple[int, ...] = ()    # positions of the modules that produce our input
    parents: tuple[int, ...] = ()     # positions of the modules whose input is our output
    ancestors: frozenset = field(default_factory=frozenset)

    @property
    def number(self) -> int:
        return self.spec.number

    @property
    def is_motor(self) -> bool:
        return self.in_slice is None

    def observed(self, m: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(input, output) actually observed in an episode."""
        x = m if self.in_slice is None else s[self.in_slice]
        return x, s[self.out_slice]


def discrete_outputs(spec: WorldSpec, out_slice) -> tuple[int, ...]:
    """Positions in a module's output of the layout's discrete channels (the gripper):
    the sensorimotor model's index groups by them (a speed-up; the answers are the same)."""
    if spec.layout is None:
        return ()
    where = np.arange(spec.sensory_dim)[out_slice]
    discrete = spec.layout.discrete_indices()
    return tuple(j for j, i in enumerate(where.tolist()) if i in discrete)


def rest_blocks(spec: WorldSpec, out_slice) -> tuple[tuple[int, ...], ...]:
    """A module's output coordinates space by space, the discrete ones left out, if the
    output spans several spaces (a flat learner's: hand and stick 1 in 2D). A space often
    holds exactly its values at rest (a stick that no episode moved), and the index groups
    those outcomes apart (a speed-up; the same answers). A module seeing one space stores
    each distinct outcome once, so the rest value is one point there already."""
    where = np.arange(spec.sensory_dim)[out_slice].tolist()
    discrete = set(discrete_outputs(spec, out_slice))
    blocks = []
    for space in spec.spaces.values():
        block = tuple(j for j, i in enumerate(where) if space.slice.start <= i < space.slice.stop
                      and j not in discrete and not any(j in b for b in blocks))
        if block:
            blocks.append(block)
    return tuple(blocks) if len(blocks) > 1 else ()


def build_module(spec: WorldSpec, mod: Module, out_slice, out_low, out_high,
                 condition: Condition) -> LearningModule:
    in_low, in_high = spec.space_bounds(mod.input)
    in_slice = None if mod.input == MOTOR else spec.spaces[mod.input].slice
    # only the bottom (motor) module explores: sigma = noise_ratio * range
    sigma = condition.noise_ratio * (np.asarray(in_high) - np.asarray(in_low)) if in_slice is None else None
    out_dim = len(np.asarray(out_low))
    sm = SensorimotorModel(in_low, in_high, out_dim, sigma, condition.nn_tie_rule,
                           buffer=condition.nn_buffer, clip=condition.motor_storage == "clipped",
                           discrete=discrete_outputs(spec, out_slice), blocks=rest_blocks(spec, out_slice))
    interest = strategies.build("interest_measure", condition.interest_measure, out_low, out_high)
    return LearningModule(mod, in_slice, out_slice, sm, interest)
