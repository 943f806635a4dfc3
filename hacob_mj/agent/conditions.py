"""The six learning conditions of the paper, and the 2016 code's unused options, as named,
overridable configurations.

Every choice and every constant of docs/model.md#the-learner is a field of ``Condition`` with
the specification's value as its default (docs/model.md#the-learner), so that a suite can vary one of them (the reproduction
study measures how sensitive the results are to each) without touching the learner. The
three curiosity rules (model babbling, tool choice, interest measure) are names of
registered strategies (``hacob_mj.agent.strategies``), so a rule added from outside the
package is a value like the built-in ones. ``make_condition(name, overrides)`` is the only
way in from files: it validates what a TOML suite gives it and says exactly which key or
value is wrong.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from . import strategies
from .sensorimotor import TIE_RULES as NN_TIE_RULES

ARCHITECTURES = ("flat", "hierarchical")
TIE_RULES = ("first", "random")
TOOL_QUERIES = ("tiled", "direct")
MOTOR_STORAGE = ("sent", "clipped")
FLAT_OUTPUTS = ("spec", "all")


@dataclass(frozen=True)
class Condition:
    """One learning condition. Field docs say what each choice or constant controls."""

    name: str
    # "flat": one module, motor -> whole sensory vector; "hierarchical": the world's hierarchy
    architecture: str = "hierarchical"
    # flat only: True = random motor parameters every iteration (F-RmB), no goals
    motor_babbling: bool = False
    # which module picks the goal, a registered strategy: "random" = uniform, "proportional"
    # = epsilon + proportional to interest, "greedy" = epsilon + the most interesting;
    # "softmax" = exp(interest / 0.1), the 2016 code's unused mode
    model_babbling: str = "proportional"
    # a module with several children (2D: module 4 between 3 and 6), a registered strategy:
    # "competence" = the one whose stored outputs come nearest to the goal; "curiosity" = by
    # interest (CTC); "interest_greedy" = ctc_uniform_probability uniform, else the most
    # interesting (the 2016 code's unused mode)
    tool_choice: str = "competence"
    # exploration noise of the motor module: sigma = noise_ratio * (high - low) per dimension
    noise_ratio: float = 0.01
    # interest: mean competence of the k stored goals nearest to the new goal
    k: int = 20
    # with k or fewer stored goals: mean competence of the last competence_window goals
    competence_window: int = 200
    # module interest I <- I + (i - I) / interest_rate
    interest_rate: int = 200
    # model babbling: probability of a uniform choice of module (proportional and greedy)
    epsilon: float = 0.1
    # curiosity-driven tool choice: probability of a uniform choice of tool ...
    ctc_uniform_probability: float = 0.1
    # ... otherwise an epsilon-proportional choice by interest with this epsilon
    ctc_epsilon: float = 0.1
    # random motor babbling iterations before the condition starts (every module learns)
    bootstrap: int = 100
    # competence c = -max(distance, competence_floor) / diagonal
    competence_floor: float = 0.1
    # flat only: the outcome values the flat module sees and aims at. "spec": the world's
    # ``flat_spaces`` (2D: hand and stick 1, the first 15 values, as the authors ran F-RGB);
    # "all": the whole sensory vector (the paper's text)
    flat_outputs: str = "spec"
    # exact ties of a nearest-neighbour inverse (docs/model.md#nearest-neighbour-ties): "buffered" = as explauto's
    # BufferedDataset answered (a KD-tree over all but the newest ``nn_buffer`` points,
    # rebuilt when the buffer is merged, the buffer searched apart, the bulk winning equal
    # distances); "random" = uniform with the trial's generator; "first" = earliest stored
    nn_tie_rule: str = "buffered"
    # the buffer of nn_tie_rule "buffered" (explauto's BufferedDataset default)
    nn_buffer: int = 200
    # greedy model babbling among equally interesting modules: "first" = the lowest-
    # numbered (the 2016 code's dict order), "random" = uniform
    babbling_tie_rule: str = "first"
    # competence tool choice between equally near tools: "first" = the first listed in the
    # world's tool_choice (2D: module 3, stick 1, as the 2016 argmax), "random" = uniform
    tool_tie_rule: str = "first"
    # the point the competence tool choice looks up: "tiled" = the goal written cyclically
    # over the whole sensory vector and read back at the chooser's input indices (what the
    # 2016 supervisor computed: (goal_y, goal_x) in 2D, docs/model.md#the-point-the-competence-tool-choice-compares); "direct" = the goal
    tool_query: str = "tiled"
    # what the motor module stores: "sent" = the vector sent, noise included and not
    # clipped (the world clips what it executes; the 2016 learner); "clipped" = clipped to
    # the motor bounds before it is sent
    motor_storage: str = "sent"
    # how a module's interest is measured, a registered strategy: "local" = the specification's (goal
    # interest |c - mean c of the k nearest goals|, followed at rate 1 / interest_rate);
    # "global" = |change of mean competence| between the halves of the last
    # competence_window goals (the 2016 code's unused mode)
    interest_measure: str = "local"

    def __post_init__(self):
        _validate(self)

    def as_dict(self) -> dict:
        """Every field: what a trial records as its configuration (and resume compares)."""
        return dataclasses.asdict(self)


_FIELDS = {f.name: f for f in dataclasses.fields(Condition)}


def _check_type(key: str, value, kind):
    if kind is bool:
        if not isinstance(value, bool):
            raise ValueError(f"condition field {key!r} must be true or false; got {value!r}")
        return value
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"condition field {key!r} must be an integer; got {value!r}")
        return value
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"condition field {key!r} must be a number; got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise ValueError(f"condition field {key!r} must be a string; got {value!r}")
    return value


def _validate(c: Condition) -> None:
    types = {"bool": bool, "int": int, "float": float, "str": str}
    for key, f in _FIELDS.items():
        kind = types[f.type] if isinstance(f.type, str) else f.type
        value = _check_type(key, getattr(c, key), kind)
        if value is not getattr(c, key):
            object.__setattr__(c, key, value)   # int given for a float field

    def choice(key, allowed):
        if getattr(c, key) not in allowed:
            raise ValueError(f"condition field {key!r} must be one of {', '.join(allowed)}; "
                             f"got {getattr(c, key)!r}")

    choice("architecture", ARCHITECTURES)
    for kind in strategies.KINDS:
        if ":" not in getattr(c, kind):
            choice(kind, strategies.names(kind))
            continue
        try:                                  # an import path: import it now, not in a worker
            strategies.get(kind, getattr(c, kind))
        except ValueError as err:
            raise ValueError(f"condition field {kind!r}: {err}") from None
    choice("nn_tie_rule", NN_TIE_RULES)
    choice("babbling_tie_rule", TIE_RULES)
    choice("tool_tie_rule", TIE_RULES)
    choice("tool_query", TOOL_QUERIES)
    choice("motor_storage", MOTOR_STORAGE)
    choice("flat_outputs", FLAT_OUTPUTS)
    if c.motor_babbling and c.architecture != "flat":
        raise ValueError("condition field 'motor_babbling' = true needs architecture 'flat'")
    for key in ("epsilon", "ctc_uniform_probability", "ctc_epsilon"):
        if not 0.0 <= getattr(c, key) <= 1.0:
            raise ValueError(f"condition field {key!r} is a probability in [0, 1]; got {getattr(c, key)!r}")
    for key in ("k", "competence_window", "interest_rate", "nn_buffer"):
        if getattr(c, key) < 1:
            raise ValueError(f"condition field {key!r} must be at least 1; got {getattr(c, key)!r}")
    if c.bootstrap < 0:
        raise ValueError(f"condition field 'bootstrap' must be >= 0; got {c.bootstrap!r}")
    for key in ("noise_ratio", "competence_floor"):
        value = getattr(c, key)
        if not (value >= 0.0 and value != float("inf")):
            raise ValueError(f"condition field {key!r} must be finite and >= 0; got {value!r}")


def with_overrides(base: Condition, overrides: dict | None) -> Condition:
    """``base`` with some fields replaced; ValueError names an unknown or bad key/value."""
    if not overrides:
        return base
    if not isinstance(overrides, dict):
        raise ValueError(f"condition overrides must be a table (dict); got {type(overrides).__name__}")
    for key in overrides:
        if key == "tie_rule":
            raise ValueError("condition field 'tie_rule' was split by place: use nn_tie_rule "
                             f"({', '.join(NN_TIE_RULES)}), babbling_tie_rule or tool_tie_rule "
                             f"({', '.join(TIE_RULES)})")
        if key not in _FIELDS:
            raise ValueError(f"unknown condition field {key!r}; fields: "
                             f"{', '.join(k for k in _FIELDS if k != 'name')}")
        if key == "name":
            raise ValueError("condition field 'name' cannot be overridden (it names the base condition)")
    return dataclasses.replace(base, **overrides)


#: the 2016 code's options that the paper did not use, one change from H-P-AMB each
EXTRA = (
    Condition("H-SM-AMB", model_babbling="softmax"),
    Condition("H-P-AMB-GTC", tool_choice="interest_greedy"),
    Condition("H-P-AMB-global", interest_measure="global"),
)

CONDITIONS: dict[str, Condition] = {
    c.name: c for c in (
        Condition("F-RmB", architecture="flat", motor_babbling=True, model_babbling="random"),
        Condition("F-RGB", architecture="flat", model_babbling="random"),
        Condition("F-RGB-all", architecture="flat", model_babbling="random", flat_outputs="all"),
        Condition("H-RMB", model_babbling="random"),
        Condition("H-P-AMB", model_babbling="proportional"),
        Condition("H-GR-AMB", model_babbling="greedy"),
        Condition("H-P-AMB-CTC", model_babbling="proportional", tool_choice="curiosity"),
    ) + EXTRA
}


def make_condition(name: str, overrides: dict | None = None) -> Condition:
    """The named condition (``CONDITIONS``), with ``overrides`` (e.g. from a TOML suite).

    ``name`` may instead be an import path, ``package.module:NAME``, naming a Condition
    defined outside the package (a worker process imports it); it takes the path as its
    name, so that trial files name a condition every process can find again."""
    if ":" in name:
        from ..imports import resolve
        base = resolve(name, "condition")
        if not isinstance(base, Condition):
            raise ValueError(f"condition {name!r} must name a Condition; got {type(base).__name__}")
        return with_overrides(dataclasses.replace(base, name=name), overrides)
    if name not in CONDITIONS:
        raise KeyError(f"unknown condition {name!r}; known conditions: {', '.join(CONDITIONS)} "
                       "(or a Condition by import path, 'package.module:NAME')")
    return with_overrides(CONDITIONS[name], overrides)
