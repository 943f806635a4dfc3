"""A curiosity rule's parameters: what each accepts, and a condition's choice of a rule with them.

A rule declares its parameters when it is registered (``register(..., params={...})``): a
name and a ``Param`` (its default and what it accepts), or just a default, which then
takes values of the default's type. A condition holds each of its rules as a ``Rule``: the
registered name and a value for every parameter the rule declares. This module imports
nothing of the package: the registry, the conditions and the learner all read it.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Iterable, Mapping


class ParameterError(ValueError):
    """A parameter a rule does not declare, or a value it does not accept: ``param`` names
    it, ``problem`` says what is wrong (the message says both)."""

    def __init__(self, message: str, param: str, problem: str):
        super().__init__(message)
        self.param, self.problem = param, problem


class Param:
    """One parameter of a rule: its default, what it accepts (``check``: the value as the
    rule gets it, or ValueError with a problem such as "must be at least 1; got 0") and a
    few words for ``hacob-mj list``."""

    def __init__(self, default, check: Callable[[Any], Any] | None = None, doc: str = ""):
        self.check = check or typed(default)
        self.doc = doc
        self.default = self.check(default)

    def __repr__(self) -> str:
        return f"Param({self.default!r})"


def typed(default) -> Callable[[Any], Any]:
    """Values of the default's type: true/false, an integer, a finite number (an integer
    too) or text."""
    if isinstance(default, bool):
        def check(value):
            if not isinstance(value, bool):
                raise ValueError(f"must be true or false; got {value!r}")
            return value
    elif isinstance(default, int):
        def check(value):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f"must be an integer; got {value!r}")
            return value
    elif isinstance(default, float):
        def check(value):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"must be a number; got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"must be a finite number; got {value!r}")
            return float(value)
    elif isinstance(default, str):
        def check(value):
            if not isinstance(value, str):
                raise ValueError(f"must be a string; got {value!r}")
            return value
    else:
        raise ValueError(f"a parameter's default is true/false, an integer, a number or a string; "
                         f"got {default!r} (declare a Param with its own check for others)")
    return check


def probability(default: float, doc: str = "") -> Param:
    """A number in [0, 1]."""
    number = typed(0.0)

    def check(value):
        value = number(value)
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"is a probability in [0, 1]; got {value!r}")
        return value
    return Param(default, check, doc)


def at_least_one(default: int, doc: str = "") -> Param:
    """An integer >= 1."""
    integer = typed(0)

    def check(value):
        value = integer(value)
        if value < 1:
            raise ValueError(f"must be at least 1; got {value!r}")
        return value
    return Param(default, check, doc)


def positive(default: float, doc: str = "") -> Param:
    """A finite number > 0."""
    number = typed(0.0)

    def check(value):
        value = number(value)
        if not (value > 0.0 and math.isfinite(value)):
            raise ValueError(f"must be finite and > 0; got {value!r}")
        return value
    return Param(default, check, doc)


def non_negative(default: float, doc: str = "") -> Param:
    """A finite number >= 0."""
    number = typed(0.0)

    def check(value):
        value = number(value)
        if not (value >= 0.0 and math.isfinite(value)):
            raise ValueError(f"must be finite and >= 0; got {value!r}")
        return value
    return Param(default, check, doc)


def one_of(default: str, allowed: Iterable[str], doc: str = "") -> Param:
    """One of the strings ``allowed``."""
    allowed = tuple(allowed)

    def check(value):
        if not isinstance(value, str):
            raise ValueError(f"must be a string; got {value!r}")
        if value not in allowed:
            raise ValueError(f"must be one of {', '.join(allowed)}; got {value!r}")
        return value
    return Param(default, check, doc)


def declare(params: Mapping | None) -> dict[str, Param]:
    """``register``'s ``params``: each a Param, or a default (a Param of its type)."""
    out = {}
    for name, spec in dict(params or {}).items():
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"a parameter name is an identifier; got {name!r}")
        if name == "rule":
            raise ValueError("'rule' cannot name a parameter: in a condition's table it names the rule")
        out[name] = spec if isinstance(spec, Param) else Param(spec)
    return out


class Rule:
    """A condition's rule of one kind: a registered name (or import path) and its parameters,
    ``Rule("greedy", epsilon=0.3)``. A condition completes it: every parameter the rule
    declares, the ones not given at their defaults, each checked by the rule
    (``Strategy.complete``). Immutable and hashable, as a condition is."""

    __slots__ = ("name", "_items")

    def __init__(self, name: str, /, **params):
        if not isinstance(name, str):
            raise ValueError(f"a rule is named by a string; got {name!r}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "_items", tuple(params.items()))

    @property
    def params(self) -> dict:
        """The parameters, in the rule's order (a copy)."""
        return dict(self._items)

    def __getitem__(self, param: str):
        return self.params[param]

    def __setattr__(self, key, value):
        raise AttributeError("a Rule is immutable: make another (Rule(name, **params))")

    def __eq__(self, other) -> bool:
        return isinstance(other, Rule) and (self.name, self._items) == (other.name, other._items)

    def __hash__(self) -> int:
        return hash((self.name, self._items))

    def __reduce__(self):
        return (_rule, (self.name, self._items))

    def __repr__(self) -> str:
        return "Rule(" + ", ".join([repr(self.name)] + [f"{k}={v!r}" for k, v in self._items]) + ")"


def _rule(name, items):
    return Rule(name, **dict(items))
