"""The registry of curiosity rules: a name per rule and kind, the parameters each rule
declares, and the interface of each kind.

A condition holds one rule of each kind in the field of the same name
(``Condition.model_babbling``, ``.tool_choice``, ``.interest_measure``): a ``Rule``, the
registered name and a value for each parameter the rule declares. The learner builds the
rules through ``build``, which gives each factory its parameters. A rule registered from
outside the package (``register``) is a name like the built-in ones, checked by
``Condition`` and recorded in the trial's configuration.

A name ``"package.module:factory"`` is an import path: the module is imported and the
factory registered under that name when it is first asked for. A suite's worker processes
start with only the built-in rules; an import path lets them find a rule of the user's.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from ...imports import resolve
from .params import Param, ParameterError, Rule, declare


# What a rule is given. The learner (``architecture.Learner``) and its modules
# (``modules.LearningModule``) have these attributes and more; a rule reads only these,
# so that the rules and this registry need neither (the learner imports the registry,
# never the other way round).

@runtime_checkable
class InterestMeasure(Protocol):
    """A module's goals and interest. Built by ``factory(low, high, params)``: the bounds of
    the module's output space, and the rule's parameters."""

    interest: float                        # the module's interest now (read, not written)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """A goal in the output space."""

    def update(self, goal: np.ndarray, reached: np.ndarray):
        """Score the goal of an iteration the module babbled (the return value is unused)."""

    def __len__(self) -> int:
        """Goals scored so far."""


@runtime_checkable
class NearestOutputs(Protocol):
    """A module's sensorimotor model, as a rule sees it."""

    def nearest_sqdist(self, y: np.ndarray) -> float:
        """Squared distance from ``y`` to the nearest output stored."""


@runtime_checkable
class Module(Protocol):
    """One learning module, as a rule sees it."""

    children: tuple[int, ...]              # positions in ``learner.modules`` of those producing its input
    in_slice: slice | None                 # where its input is in the outcome (None: the motor vector)
    interest: InterestMeasure
    sm: NearestOutputs


@runtime_checkable
class Spec(Protocol):
    sensory_dim: int                       # the outcome vector's length


@runtime_checkable
class Learner(Protocol):
    """The learner, as a rule sees it."""

    modules: Sequence[Module]
    spec: Spec

    @property
    def n_modules(self) -> int: ...

    def interests(self) -> np.ndarray:
        """Every module's interest, in the order of ``modules``."""


class ModelBabbling(Protocol):
    """Which module picks the goal of an iteration. Built by ``factory(params)``."""

    def __call__(self, learner: "Learner", rng: np.random.Generator) -> int:
        """A position in ``learner.modules``; random draws only from ``rng``."""


class ToolChoice(Protocol):
    """Which child of a module reaches the goal it asks of its input space (the tool).
    Built by ``factory(params)``."""

    def __call__(self, learner: "Learner", chooser: "Module", goal: np.ndarray,
                 rng: np.random.Generator) -> int:
        """One of ``chooser.children`` (positions in ``learner.modules``)."""


@dataclass(frozen=True)
class Strategy:
    kind: str
    name: str
    factory: Callable
    summary: str                           # a few words for `hacob-mj list`
    # whether the rule looks at module interests (model babbling, tool choice): a learner
    # none of whose rules do scores its goals late (``Learner.defers_interest``)
    reads_interest: bool = True
    # the parameters it declares, in order: each one's default and what it accepts
    params: Mapping[str, Param] = field(default_factory=dict)

    def complete(self, rule: Rule) -> Rule:
        """``rule`` (a Rule of this name) with every declared parameter, those it does not
        give at their defaults, each checked; ParameterError names a parameter the rule
        does not declare or a value it refuses."""
        given = rule.params
        for param in given:
            if param not in self.params:
                known = ", ".join(self.params) or "none"
                problem = f"is not a parameter of {self.kind} {self.name!r} (its parameters: {known})"
                raise ParameterError(f"{param!r} {problem}", param, problem)
        values = {}
        for param, spec in self.params.items():
            if param not in given:
                values[param] = spec.default
                continue
            try:
                values[param] = spec.check(given[param])
            except ValueError as err:
                problem = f"({self.kind} {self.name!r}) {err}"
                raise ParameterError(f"{param!r} {problem}", param, problem) from None
        return Rule(self.name, **values)


#: the kinds, each the name of the Condition field that chooses it, and its interface
KINDS: dict[str, type] = {"model_babbling": ModelBabbling, "tool_choice": ToolChoice,
                          "interest_measure": InterestMeasure}
_RULES: dict[str, dict[str, Strategy]] = {kind: {} for kind in KINDS}


def _kind(kind: str) -> dict[str, Strategy]:
    if kind not in _RULES:
        raise ValueError(f"unknown kind of strategy {kind!r}; kinds: {', '.join(KINDS)}")
    return _RULES[kind]


def _origin(factory) -> tuple[str, str]:
    return getattr(factory, "__module__", ""), getattr(factory, "__qualname__", repr(factory))


def register(kind: str, name: str, factory: Callable, summary: str = "",
             reads_interest: bool = True, params: Mapping | None = None) -> Callable:
    """Register ``factory`` as the rule ``name`` of ``kind`` and return it. Registering the
    same factory again (a module or a notebook cell run twice) replaces it; another factory
    under a taken name is an error, so no import can change a condition silently.
    ``reads_interest=False`` promises that the rule never reads a module's interest (only
    the learner's speed depends on it: its interests are then computed late).

    ``params``: the parameters the rule takes, name -> ``Param`` (a default and a check,
    ``params.probability(0.1)``) or a plain default (values of its type). A condition gives
    them under the rule (``model_babbling = { rule = "greedy", epsilon = 0.3 }``) and the
    factory receives them all, as a dict, the ones not given at their defaults."""
    rules = _kind(kind)
    if not isinstance(name, str) or not name or name != name.strip():
        raise ValueError(f"a {kind} name must be a non-empty string without outer spaces; got {name!r}")
    if not callable(factory):
        raise ValueError(f"{kind} {name!r}: the factory must be callable; got {type(factory).__name__}")
    old = rules.get(name)
    if old is not None and _origin(old.factory) != _origin(factory):
        where = ".".join(_origin(old.factory))
        raise ValueError(f"{kind} {name!r} is already registered (by {where}); choose another name")
    rules[name] = Strategy(kind, name, factory, summary or name, bool(reads_interest), declare(params))
    return factory


def names(kind: str) -> tuple[str, ...]:
    """The registered names of ``kind``, in registration order (the built-in ones first)."""
    return tuple(_kind(kind))


def get(kind: str, name: str) -> Strategy:
    """The rule ``name`` of ``kind``; an import path is imported and registered first."""
    rules = _kind(kind)
    if name not in rules and isinstance(name, str) and ":" in name:
        _import(kind, name)
    if name not in rules:
        raise ValueError(f"unknown {kind} {name!r}; registered: {', '.join(rules)} "
                         f"(add one with hacob_mj.agent.strategies.register, or name its "
                         f"factory as 'package.module:factory')")
    return rules[name]


def _import(kind: str, path: str) -> None:
    """Import the factory ``path`` names (``hacob_mj.imports``, as worlds and conditions
    named by path are) and register it under that path. ValueError, as for any bad field.
    The factory declares its parameters as a ``params`` attribute (a dict, as for
    ``register``), and a rule that reads no interest says so by ``reads_interest = False``."""
    try:
        factory = resolve(path, kind)
    except KeyError as err:
        raise ValueError(err.args[0]) from err
    doc = (getattr(factory, "__doc__", None) or "").strip().splitlines()
    register(kind, path, factory, doc[0] if doc else path.partition(":")[2],
             reads_interest=getattr(factory, "reads_interest", True), params=getattr(factory, "params", None))


def build(kind: str, rule: Rule, *args):
    """The rule of ``kind`` that ``rule`` names, built from ``args`` (see the kind's
    interface) and the rule's parameters, completed (``Strategy.complete``)."""
    strategy = get(kind, rule.name)
    rule = strategy.factory(*args, strategy.complete(rule).params)
    name = strategy.name
    if kind == "interest_measure":
        missing = [a for a in ("interest", "sample", "update") if not hasattr(rule, a)]
        if missing:
            raise ValueError(f"interest_measure {name!r} built a {type(rule).__name__} without "
                             f"{', '.join(missing)}")
    elif not callable(rule):
        raise ValueError(f"{kind} {name!r}: its factory returned a {type(rule).__name__}, not a callable rule")
    return rule
