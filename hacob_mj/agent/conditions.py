"""The six learning conditions of the paper, and the 2016 code's unused options, as named,
overridable configurations.

Every choice and every constant of docs/model.md#the-learner is part of ``Condition``, with
the specification's value as its default, so that a suite can vary one of them (the
reproduction study measures how sensitive the results are to each) without touching the
learner. The learner's own constants are fields; the three curiosity rules (model
babbling, tool choice, interest measure) are ``Rule`` values: a registered strategy
(``hacob_mj.agent.strategies``) with the parameters that rule declares, so that a rule
added from outside the package is a value like the built-in ones and brings its own
parameters. ``make_condition(name, overrides)`` is the only way in from files: it
validates what a TOML suite gives it and says exactly which key or value is wrong.

A trial records ``as_dict()``: the flat configuration that trials have always recorded
(results/ and the analysis read it), each rule's parameters under their historical names.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from . import strategies
from .sensorimotor import TIE_RULES as NN_TIE_RULES
from .strategies import ParameterError, Rule

ARCHITECTURES = ("flat", "hierarchical")
MOTOR_STORAGE = ("sent", "clipped")
FLAT_OUTPUTS = ("spec", "all")
KINDS = tuple(strategies.KINDS)


@dataclass(frozen=True)
class Condition:
    """One learning condition. Field docs say what each choice or constant controls.

    A rule field takes a ``Rule`` (``Rule("greedy", epsilon=0.3)``), a rule's name (with
    its parameters at their defaults) or a table ``{"rule": "greedy", "epsilon": 0.3}``;
    the condition holds it as a Rule with every parameter the rule declares, each checked
    by the rule (``hacob-mj list`` shows them)."""

    name: str
    # "flat": one module, motor -> whole sensory vector; "hierarchical": the world's hierarchy
    architecture: str = "hierarchical"
    # flat only: True = random motor parameters every iteration (F-RmB), no goals
    motor_babbling: bool = False
    # which module picks the goal, a registered strategy: "random" = uniform; "proportional"
    # = uniform with probability epsilon (0.1), else proportional to interest; "greedy" =
    # the same epsilon, else the most interesting (ties by tie_rule: "first" = the lowest-
    # numbered, the 2016 code's dict order, or "random"); "softmax" = exp(interest /
    # temperature), temperature 0.1: the 2016 code's unused mode
    model_babbling: Rule = "proportional"
    # a module with several children (2D: module 4 between 3 and 6), a registered strategy:
    # "competence" = the one whose stored outputs come nearest to the goal (ties by
    # tie_rule: "first" = the first listed in the world's tool_choice, 2D: module 3, stick 1,
    # as the 2016 argmax, or "random"; the point looked up, query: "tiled" = the goal written
    # cyclically over the whole sensory vector and read back at the chooser's input
    # indices, what the 2016 supervisor computed, (goal_y, goal_x) in 2D,
    # docs/model.md#the-point-the-competence-tool-choice-compares, or "direct" = the goal);
    # "curiosity" = by interest (CTC: uniform with probability uniform_probability, 0.1,
    # else epsilon-proportional, epsilon 0.1); "interest_greedy" = uniform_probability
    # uniform, else the most interesting (tie_rule; the 2016 code's unused mode)
    tool_choice: Rule = "competence"
    # exploration noise of the motor module: sigma = noise_ratio * (high - low) per dimension
    noise_ratio: float = 0.01
    # how a module's interest is measured, a registered strategy: "local" = the
    # specification's (goal interest |c - mean c of the k (20) stored goals nearest to the
    # new goal|, or of the last window (200) goals while k or fewer are stored, followed at
    # rate 1 / rate, rate 200); "global" = |change of mean competence| between the halves of
    # the last window goals (the 2016 code's unused mode). Both: competence
    # c = -max(distance, floor) / diagonal, floor 0.1
    interest_measure: Rule = "local"
    # random motor babbling iterations before the condition starts (every module learns)
    bootstrap: int = 100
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
    # what the motor module stores: "sent" = the vector sent, noise included and not
    # clipped (the world clips what it executes; the 2016 learner); "clipped" = clipped to
    # the motor bounds before it is sent
    motor_storage: str = "sent"

    def __post_init__(self):
        _validate(self)

    def as_dict(self) -> dict:
        """What a trial records as its configuration (and resume compares): the flat form
        trials have always written (``RECORD``), each rule by its name and its parameters by
        their historical names (``RECORDED_AS``; where the condition's rule has no such
        parameter, the value recorded before it had one of its own). A parameter without a
        historical name is recorded as ``"kind.parameter"`` where it differs from the rule's
        default, so that a condition records what it always did."""
        out = {}
        for key in RECORD:
            if key in KINDS:
                out[key] = getattr(self, key).name
            elif key in RECORDED_AS:
                kind, param, absent = RECORDED_AS[key]
                out[key] = getattr(self, kind).params.get(param, absent)
            else:
                out[key] = getattr(self, key)
        for kind in KINDS:
            rule = getattr(self, kind)
            declared = strategies.get(kind, rule.name).params
            for param, value in rule.params.items():
                if (kind, param) not in _HISTORICAL and value != declared[param].default:
                    out[f"{kind}.{param}"] = value
        return out

    def rules(self) -> dict[str, dict]:
        """The rules with their parameters, nested as a suite writes them:
        ``{"model_babbling": {"rule": "greedy", "epsilon": 0.1, "tie_rule": "first"}, ...}``."""
        return {kind: {"rule": getattr(self, kind).name, **getattr(self, kind).params} for kind in KINDS}


#: the learner's own fields (the rules' parameters are the rules')
_FIELDS = {f.name: f for f in dataclasses.fields(Condition)}

#: The names by which trials have recorded the rules' parameters, which results/ and the
#: analysis read: record name -> (kind, parameter, the value recorded where the condition's
#: rule has no such parameter: what every condition recorded before rules had parameters).
RECORDED_AS = {
    "k": ("interest_measure", "k", 20),
    "competence_window": ("interest_measure", "window", 200),
    "interest_rate": ("interest_measure", "rate", 200),
    "epsilon": ("model_babbling", "epsilon", 0.1),
    "ctc_uniform_probability": ("tool_choice", "uniform_probability", 0.1),
    "ctc_epsilon": ("tool_choice", "epsilon", 0.1),
    "competence_floor": ("interest_measure", "floor", 0.1),
    "babbling_tie_rule": ("model_babbling", "tie_rule", "first"),
    "tool_tie_rule": ("tool_choice", "tie_rule", "first"),
    "tool_query": ("tool_choice", "query", "tiled"),
}
_HISTORICAL = {(kind, param): key for key, (kind, param, _) in RECORDED_AS.items()}

#: the keys of a trial's recorded configuration, in their order in trial files
RECORD = ("name", "architecture", "motor_babbling", "model_babbling", "tool_choice", "noise_ratio",
          "k", "competence_window", "interest_rate", "epsilon", "ctc_uniform_probability", "ctc_epsilon",
          "bootstrap", "competence_floor", "flat_outputs", "nn_tie_rule", "nn_buffer", "babbling_tie_rule",
          "tool_tie_rule", "tool_query", "motor_storage", "interest_measure")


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


def _rule(kind: str, value) -> Rule:
    """``value`` (a Rule, a name or a table with ``rule``) as a complete, checked Rule."""
    if isinstance(value, str):
        rule = Rule(value)
    elif isinstance(value, Rule):
        rule = value
    elif isinstance(value, dict):
        params = dict(value)
        if not isinstance(params.get("rule"), str):
            raise ValueError(f"condition field {kind!r}: a table names its rule, "
                             f"{{ rule = NAME, parameter = value, ... }}; got {value!r}")
        rule = Rule(params.pop("rule"), **params)
    else:
        raise ValueError(f"condition field {kind!r} must be a rule: its name, or a table "
                         f"{{ rule = NAME, parameter = value, ... }}; got {value!r}")
    if ":" not in rule.name and rule.name not in strategies.names(kind):
        raise ValueError(f"condition field {kind!r} must be one of {', '.join(strategies.names(kind))}; "
                         f"got {rule.name!r}")
    try:                                      # an import path: import it now, not in a worker
        strategy = strategies.get(kind, rule.name)
    except ValueError as err:
        raise ValueError(f"condition field {kind!r}: {err}") from None
    try:
        return strategy.complete(rule)
    except ParameterError as err:
        raise ValueError(f"condition field '{kind}.{err.param}' {err.problem}") from None


def _validate(c: Condition) -> None:
    types = {"bool": bool, "int": int, "float": float, "str": str}
    for key, f in _FIELDS.items():
        if key in KINDS:
            object.__setattr__(c, key, _rule(key, getattr(c, key)))
            continue
        kind = types[f.type] if isinstance(f.type, str) else f.type
        value = _check_type(key, getattr(c, key), kind)
        if value is not getattr(c, key):
            object.__setattr__(c, key, value)   # int given for a float field

    def choice(key, allowed):
        if getattr(c, key) not in allowed:
            raise ValueError(f"condition field {key!r} must be one of {', '.join(allowed)}; "
                             f"got {getattr(c, key)!r}")

    choice("architecture", ARCHITECTURES)
    choice("nn_tie_rule", NN_TIE_RULES)
    choice("motor_storage", MOTOR_STORAGE)
    choice("flat_outputs", FLAT_OUTPUTS)
    if c.motor_babbling and c.architecture != "flat":
        raise ValueError("condition field 'motor_babbling' = true needs architecture 'flat'")
    if c.nn_buffer < 1:
        raise ValueError(f"condition field 'nn_buffer' must be at least 1; got {c.nn_buffer!r}")
    if c.bootstrap < 0:
        raise ValueError(f"condition field 'bootstrap' must be >= 0; got {c.bootstrap!r}")
    if not (c.noise_ratio >= 0.0 and c.noise_ratio != float("inf")):
        raise ValueError(f"condition field 'noise_ratio' must be finite and >= 0; got {c.noise_ratio!r}")


def with_overrides(base: Condition, overrides: dict | None) -> Condition:
    """``base`` with some fields replaced; ValueError names an unknown or bad key/value.

    A rule is replaced by its name (its parameters at their defaults) or by a table with
    ``rule`` (the parameters it leaves out at their defaults); a table without ``rule``, or
    keys ``kind.parameter`` (``--set model_babbling.epsilon=0.2``), change parameters of
    the condition's rule (of the one named beside them, if any)."""
    if not overrides:
        return base
    if not isinstance(overrides, dict):
        raise ValueError(f"condition overrides must be a table (dict); got {type(overrides).__name__}")
    fields, rules = {}, {}
    for key, value in overrides.items():
        kind, dot, param = key.partition(".") if isinstance(key, str) else (key, "", "")
        if key in RECORDED_AS:
            where, name, _ = RECORDED_AS[key]
            raise ValueError(f"condition field {key!r} is a parameter of the {where} rule: "
                             f"give it as '{where}.{name}' (in a suite, "
                             f"overrides = {{ {where} = {{ {name} = ... }} }}); trials record it as {key!r}")
        if key == "tie_rule":
            raise ValueError("condition field 'tie_rule' was split by place: use nn_tie_rule "
                             f"({', '.join(NN_TIE_RULES)}), model_babbling.tie_rule or "
                             "tool_choice.tie_rule (first, random)")
        if kind in KINDS:
            table = rules.setdefault(kind, {})
            if dot:
                given = {param: value}
            elif isinstance(value, str):
                given = {"rule": value}
            elif isinstance(value, Rule):
                given = {"rule": value.name, **value.params}
            elif isinstance(value, dict):
                given = dict(value)
            else:
                raise ValueError(f"condition field {kind!r} must be a rule: its name, or a table "
                                 f"{{ rule = NAME, parameter = value, ... }}; got {value!r}")
            twice = sorted(set(given) & set(table))
            if twice:
                raise ValueError(f"condition field '{kind}.{twice[0]}' is given twice")
            table.update(given)
            continue
        if key not in _FIELDS or dot:
            raise ValueError(f"unknown condition field {key!r}; fields: "
                             f"{', '.join(k for k in _FIELDS if k != 'name')} "
                             f"(and a rule's parameters, as {KINDS[0]}.epsilon)")
        if key == "name":
            raise ValueError("condition field 'name' cannot be overridden (it names the base condition)")
        fields[key] = value
    for kind, table in rules.items():
        if "rule" in table:
            fields[kind] = table
        else:
            current = getattr(base, kind)
            fields[kind] = Rule(current.name, **{**current.params, **table})
    return dataclasses.replace(base, **fields)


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
