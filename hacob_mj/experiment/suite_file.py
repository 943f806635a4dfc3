"""The suite loader: declarative TOML files that say which world, which conditions, which
seeds and how many iterations (README.md, Layout, ``tasks/``).

A suite is named by the stem of a file in ``tasks/`` (``quick`` -> ``tasks/quick.toml``) or
given as a path to any TOML file. The schema (every other key is an error)::

    description = "one line shown by `hacob-mj list`"    # optional
    world = "planar_tools"          # an `envs.load` name (`hacob-mj list`)
    iterations = 100000             # learning iterations per trial (the bootstrap is extra)
    trials = 100                    # seeds 0..99; or an explicit list: trials = [0, 7, 12]
    conditions = [                  # by name, or a table {name, label, overrides}
        "F-RmB",
        { name = "H-P-AMB", label = "H-P-AMB-k10", overrides = { interest_measure = { k = 10 } } },
    ]

``label`` (default: the condition's name) names the condition's output folder and must be
unique within the suite, so one condition can appear several times with different
overrides (a sensitivity study). A world or a condition from outside the package is
named by import path, ``world = "mylab.worlds:make_world"``, ``name =
"mylab.rules:CURIOUS"`` (docs/extending.md); such a condition's label defaults to the
part after the colon. ``overrides`` replaces named fields of the condition, and a curiosity
rule's parameters in a table under the rule's field (``model_babbling = { epsilon = 0.2 }``,
or ``{ rule = "softmax", temperature = 0.05 }`` for another rule; ``make_condition`` checks
them). Everything is checked before anything runs; an error is
a ValueError (or KeyError for unknown names) naming the file and the key.
"""
from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

from .. import envs
from ..imports import is_reference
from ..paths import tasks_dir
from ..seeds import format_seeds

TOP_KEYS = ("description", "world", "iterations", "trials", "conditions")
CONDITION_KEYS = ("name", "label", "overrides")
LABEL_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+=-]*$")


class SuiteError(ValueError):
    """A suite file that cannot be run: the message names the file and the key."""


@dataclass(frozen=True)
class SuiteCondition:
    label: str          # output folder name, unique in the suite
    name: str           # a name of hacob_mj.agent.conditions.CONDITIONS, or an import path
    overrides: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"label": self.label, "condition": self.name, "overrides": dict(self.overrides)}


@dataclass(frozen=True)
class Suite:
    name: str
    path: Path
    world: str
    iterations: int
    seeds: tuple[int, ...]
    conditions: tuple[SuiteCondition, ...]
    description: str = ""
    seeds_explicit: bool = False   # `trials` was a list, not a count

    def with_trials(self, n: int) -> "Suite":
        """The suite with ``n`` trials per condition: seeds 0..n-1 for a counted suite, the
        first ``n`` seeds of an explicit list."""
        n = positive_int(n, "--trials")
        if self.seeds_explicit:
            if n > len(self.seeds):
                raise ValueError(f"--trials {n}: suite {self.name!r} lists only {len(self.seeds)} seeds")
            seeds = self.seeds[:n]
        else:
            seeds = tuple(range(n))
        return replace(self, seeds=seeds)

    def with_iterations(self, n: int) -> "Suite":
        return replace(self, iterations=positive_int(n, "--iterations"))

    def with_seeds(self, seeds) -> "Suite":
        """The suite restricted to a slice of its seeds (``seeds.parse_seeds``), in the suite's
        order; a seed the suite does not plan is an error."""
        seeds = tuple(seeds)
        outside = sorted(set(seeds) - set(self.seeds))
        if outside:
            raise ValueError(f"--seeds: suite {self.name!r} has no seed {format_seeds(outside)} (its seeds: "
                             f"{format_seeds(self.seeds)}; --trials N plans seeds 0..N-1)")
        chosen = set(seeds)
        return replace(self, seeds=tuple(s for s in self.seeds if s in chosen))


def positive_int(value, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{what} must be a positive integer, got {value!r}")
    return value


def suite_names() -> list[str]:
    """The suites shipped in ``tasks/`` (file stems)."""
    try:
        folder = tasks_dir()
    except FileNotFoundError:
        return []
    return sorted(p.stem for p in folder.glob("*.toml"))


def resolve(source: str | Path) -> Path:
    """A suite name (``tasks/<name>.toml``) or a path to a TOML file."""
    text = str(source)
    path = Path(text).expanduser()
    if text.endswith(".toml") or "/" in text or path.is_file():
        if not path.is_file():
            raise FileNotFoundError(f"no suite file {text}")
        return path.resolve()
    names = suite_names()
    if text not in names:
        raise KeyError(f"unknown suite {text!r}; known suites: {', '.join(names) or 'none'} "
                       f"(or give a path to a .toml file)")
    return (tasks_dir() / f"{text}.toml").resolve()


def _default_condition_check(name: str, overrides: dict) -> None:
    from ..agent.conditions import make_condition
    make_condition(name, overrides)


def _condition_names() -> list[str]:
    from ..agent.conditions import CONDITIONS
    return list(CONDITIONS)


def load_suite(source: str | Path, *,
               check_condition: Callable[[str, dict], None] | None = None,
               condition_names: Callable[[], list[str]] | None = None,
               world_names: Callable[[], list[str]] | None = None) -> Suite:
    """Read and validate a suite. The keyword arguments replace the real learner and world
    registries (tests); by default they are ``make_condition``, ``CONDITIONS`` and
    ``envs.names``."""
    path = resolve(source)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise SuiteError(f"{path}: malformed TOML: {err}") from err
    except UnicodeDecodeError as err:     # TOML is UTF-8; the codec's message names no file
        raise SuiteError(f"{path}: not UTF-8 text, as TOML must be (byte {err.start}: {err.reason})") from err
    return parse_suite(data, path, check_condition=check_condition or _default_condition_check,
                       condition_names=condition_names or _condition_names,
                       world_names=world_names or envs.names)


def parse_suite(data: dict, path: Path, *, check_condition, condition_names, world_names) -> Suite:
    def fail(key: str, problem: str):
        raise SuiteError(f"{path}: {key}: {problem}")

    for key in data:
        if key not in TOP_KEYS:
            fail(key, f"unknown key (allowed: {', '.join(TOP_KEYS)})")
    for key in ("world", "iterations", "trials", "conditions"):
        if key not in data:
            fail(key, "missing (required)")

    description = data.get("description", "")
    if not isinstance(description, str):
        fail("description", "must be a string")

    world = data["world"]
    if not isinstance(world, str):
        fail("world", f"must be a string, got {world!r}")
    known_worlds = world_names()
    if is_reference(world):
        try:
            envs.spec(world)
        except (KeyError, ValueError) as err:
            fail("world", _message(err))
    elif world not in known_worlds:
        fail("world", f"unknown world {world!r} (known: {', '.join(known_worlds)}, "
             "or a factory by import path, 'package.module:name')")

    iterations = data["iterations"]
    if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 1:
        fail("iterations", f"must be a positive integer, got {iterations!r}")

    trials = data["trials"]
    explicit = isinstance(trials, list)
    if explicit:
        if not trials:
            fail("trials", "an explicit seed list must not be empty")
        for i, seed in enumerate(trials):
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                fail(f"trials[{i}]", f"a seed must be a non-negative integer, got {seed!r}")
        if len(set(trials)) != len(trials):
            dup = sorted({s for s in trials if trials.count(s) > 1})
            fail("trials", f"repeated seeds {dup}")
        seeds = tuple(trials)
    elif isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        fail("trials", f"must be a positive number of trials or a list of seeds, got {trials!r}")
    else:
        seeds = tuple(range(trials))

    entries = data["conditions"]
    if not isinstance(entries, list) or not entries:
        fail("conditions", "must be a non-empty list of condition names or tables")
    known = condition_names()
    conditions: list[SuiteCondition] = []
    labels: dict[str, str] = {}
    for i, entry in enumerate(entries):
        where = f"conditions[{i}]"
        if isinstance(entry, str):
            entry = {"name": entry}
        if not isinstance(entry, dict):
            fail(where, f"must be a condition name or a table, got {entry!r}")
        for key in entry:
            if key not in CONDITION_KEYS:
                fail(f"{where}.{key}", f"unknown key (allowed: {', '.join(CONDITION_KEYS)})")
        name = entry.get("name")
        if not isinstance(name, str):
            fail(f"{where}.name", "missing or not a string")
        if name not in known and not is_reference(name):
            fail(f"{where}.name", f"unknown condition {name!r} (known: {', '.join(known)}, "
                 "or a Condition by import path, 'package.module:NAME')")
        label = entry.get("label", name.partition(":")[2] if is_reference(name) else name)
        if not isinstance(label, str) or not LABEL_RE.match(label):
            fail(f"{where}.label", f"{label!r} is not a usable folder name "
                 "(letters, digits and . _ + = -, not starting with a symbol)")
        if label in labels:
            fail(f"{where}.label", f"{label!r} is already used by {labels[label]}; "
                 "give each repeated condition its own label")
        labels[label] = where
        overrides = entry.get("overrides", {})
        if not isinstance(overrides, dict):
            fail(f"{where}.overrides", f"must be a table of parameter = value, got {overrides!r}")
        _check_overrides(name, overrides, f"{where}.overrides", check_condition, fail)
        conditions.append(SuiteCondition(label=label, name=name, overrides=dict(overrides)))

    return Suite(name=path.stem, path=path, world=world, iterations=iterations, seeds=seeds,
                 conditions=tuple(conditions), description=description, seeds_explicit=explicit)


def _check_overrides(name, overrides, where, check_condition, fail) -> None:
    """Build the condition once; on failure, find the offending key to name it."""
    def finite(table, at):
        for key, value in table.items():
            if isinstance(value, dict):          # a rule's parameters
                finite(value, f"{at}.{key}")
            elif isinstance(value, float) and not math.isfinite(value):
                fail(f"{at}.{key}", f"{value!r} is not a finite number")
    finite(overrides, where)
    try:
        check_condition(name, dict(overrides))
        return
    except (KeyError, ValueError, TypeError) as err:
        whole = err
    for key, value in overrides.items():
        try:
            check_condition(name, {key: value})
        except (KeyError, ValueError, TypeError) as err:
            if isinstance(value, dict):          # a rule's parameters: name the one at fault
                rule = {"rule": value["rule"]} if "rule" in value else {}
                for param, v in value.items():
                    if param == "rule":
                        continue
                    try:
                        check_condition(name, {key: {**rule, param: v}})
                    except (KeyError, ValueError, TypeError) as narrow:
                        fail(f"{where}.{key}.{param}", _message(narrow))
            fail(f"{where}.{key}", _message(err))
    fail(where, _message(whole))


def _message(err: BaseException) -> str:
    if isinstance(err, KeyError) and err.args:
        return str(err.args[0])
    return str(err)
