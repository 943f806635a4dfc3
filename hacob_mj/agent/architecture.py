"""The learner: flat or hierarchical goal babbling over a world's modules (docs/model.md#the-learner).

The hierarchy comes from ``world.spec.hierarchy``: module i's input space is produced by
its children (the modules whose output it is), down to the motor module. A module with
several children (``spec.tool_choice``) chooses among them. Which module babbles, which
tool is chosen and how interest is measured are the condition's rules, registered
strategies (``hacob_mj.agent.strategies``) built with their parameters; a rule is given
this learner (what it may read of it: ``strategies.Learner``). Nothing here depends on
the 2D world: other spaces and dimensions reuse it.

One iteration is ``plan`` (choose a module and a goal, infer down the chain to m),
the world's episode, then ``learn`` (the chain and the babbling module's ancestors store
what was observed; only the babbling module scores its goal).
"""
from __future__ import annotations

from array import array
from dataclasses import dataclass

import numpy as np

from ..envs.spec import Module, WorldSpec
from . import strategies
from .conditions import Condition
from .modules import MOTOR, LearningModule, build_module

FLAT = Module(1, "flat", MOTOR, "sensory")


@dataclass
class Plan:
    """What one iteration chose, before its episode."""

    m: np.ndarray
    babbling: int                      # position of the babbling module, -1: bootstrap
    goal: np.ndarray | None            # in the babbling module's output space
    learners: tuple[int, ...]          # positions of the modules that learn the episode
    tools: tuple = ()                  # (chooser position, goal in its input space, chosen position)
    chain: tuple = ()                  # (position, goal it was asked), babbling module first


class Learner:
    def __init__(self, spec: WorldSpec, condition: Condition):
        self.spec = spec
        self.condition = condition
        self.model_babbling = strategies.build("model_babbling", condition.model_babbling)
        self.tool_choice = strategies.build("tool_choice", condition.tool_choice)
        for mod in spec.hierarchy:
            for space in (mod.input, mod.output):
                if space != MOTOR and space not in spec.spaces:
                    raise ValueError(f"module {mod.number} ({mod.name}): unknown space {space!r}; "
                                     f"world {spec.name!r} has {', '.join(spec.spaces)}")
        if condition.architecture == "flat":
            where, low, high = spec.flat_outputs(whole=condition.flat_outputs == "all")
            self.modules = [build_module(spec, FLAT, where, low, high, condition)]
        else:
            self.modules = [build_module(spec, mod, spec.spaces[mod.output].slice,
                                         *spec.space_bounds(mod.output), condition)
                            for mod in spec.hierarchy]
        self._link()
        self.numbers = np.array([mod.number for mod in self.modules], dtype=np.int16)
        self._all = tuple(range(len(self.modules)))
        # with no rule reading them, the interests are computed late, many goals at a
        # time (the same numbers, ``interest_log``)
        self.defers_interest = not self._reads_interest() and all(
            hasattr(mod.interest, "defer") for mod in self.modules)
        self._scored = array("h")         # deferred: per learn(), the module that scored a goal
        if self.defers_interest:
            for mod in self.modules:
                mod.interest.defer()

    def _reads_interest(self) -> bool:
        """Whether a rule that runs may read module interests: the model babbling (with
        several modules and goals) or the tool choice (if a module has several children)."""
        c = self.condition
        babbling = len(self.modules) > 1 and not c.motor_babbling
        tools = any(len(mod.children) > 1 for mod in self.modules)
        return ((babbling and strategies.get("model_babbling", c.model_babbling.name).reads_interest)
                or (tools and strategies.get("tool_choice", c.tool_choice.name).reads_interest))

    def _link(self) -> None:
        mods = self.modules
        pos = {mod.number: i for i, mod in enumerate(mods)}
        names = {mod.spec.output for mod in mods}
        for i, mod in enumerate(mods):
            if mod.is_motor:
                continue
            if mod.spec.input not in names:
                raise ValueError(f"module {mod.number}: no module produces its input {mod.spec.input!r}")
            kids = [j for j, other in enumerate(mods) if other.spec.output == mod.spec.input]
            if len(kids) > 1:
                order = self.spec.tool_choice.get(mod.number)
                if order is None or sorted(order) != sorted(mods[j].number for j in kids):
                    raise ValueError(f"module {mod.number}: several modules produce {mod.spec.input!r}; "
                                     f"world spec tool_choice must list them")
                kids = [pos[n] for n in order]
            mod.children = tuple(kids)
        for i, mod in enumerate(mods):
            mod.parents = tuple(j for j, other in enumerate(mods) if not other.is_motor
                                and other.spec.input == mod.spec.output)
        for i, mod in enumerate(mods):
            seen, todo = set(), list(mod.parents)
            while todo:
                j = todo.pop()
                if j not in seen:
                    seen.add(j)
                    todo.extend(mods[j].parents)
            mod.ancestors = frozenset(seen)
        if not any(mod.is_motor for mod in mods):
            raise ValueError("the hierarchy has no module driven by the motor space")
        for i, mod in enumerate(mods):    # every chain must end at the motor module
            if i in mod.ancestors:
                raise ValueError(f"module {mod.number}: the hierarchy has a cycle through it")

    # -- state -------------------------------------------------------------------------------

    @property
    def n_modules(self) -> int:
        return len(self.modules)

    def position(self, number: int) -> int:
        """Position in ``modules`` of the module numbered ``number`` (the numbering of docs/model.md#hierarchy)."""
        for i, mod in enumerate(self.modules):
            if mod.number == number:
                return i
        raise KeyError(f"no module {number}; modules: {', '.join(str(int(n)) for n in self.numbers)}")

    def interests(self) -> np.ndarray:
        return np.array([mod.interest.interest for mod in self.modules])

    def interest_log(self) -> np.ndarray:
        """(learn calls, n_modules): every module's interest after each ``learn``, as
        ``interests()`` read then would have given it; only when ``defers_interest``."""
        if not self.defers_interest:
            raise RuntimeError("interest_log is kept only by a learner that defers its interests")
        scored = np.frombuffer(self._scored, dtype=np.int16)
        out = np.empty((len(scored), self.n_modules))
        for j, mod in enumerate(self.modules):
            out[:, j] = mod.interest.trajectory()[np.cumsum(scored == j)]
        return out

    # -- one iteration -----------------------------------------------------------------------

    def random_motor(self, rng: np.random.Generator) -> np.ndarray:
        return rng.uniform(self.spec.motor_low, self.spec.motor_high)

    def plan_bootstrap(self, rng: np.random.Generator) -> Plan:
        """Random motor babbling; every module learns the episode."""
        return Plan(self.random_motor(rng), -1, None, self._all)

    def choose_module(self, rng: np.random.Generator) -> int:
        """Position of the module that babbles: the condition's model babbling."""
        n = len(self.modules)
        if n == 1:
            return 0
        k = self.model_babbling(self, rng)
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < n:
            raise ValueError(f"model_babbling {self.condition.model_babbling.name!r} chose {k!r}; "
                             f"a module position is an integer in 0..{n - 1}")
        return int(k)

    def choose_child(self, mod: LearningModule, goal: np.ndarray, rng: np.random.Generator) -> int:
        """Which of the children reaches ``goal`` (an input of ``mod``): the condition's
        tool choice."""
        j = self.tool_choice(self, mod, goal, rng)
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or j not in mod.children:
            raise ValueError(f"tool_choice {self.condition.tool_choice.name!r} chose {j!r} for module "
                             f"{mod.number}; its children are at positions {list(mod.children)}")
        return int(j)

    def plan(self, rng: np.random.Generator, module: int | None = None) -> Plan:
        """Choose the babbling module (or use position ``module``) and its goal, and infer
        down the chain to the motor parameters."""
        if self.condition.motor_babbling:
            return Plan(self.random_motor(rng), 0, None, ())
        k = self.choose_module(rng) if module is None else int(module)
        mod = self.modules[k]
        goal = mod.interest.sample(rng)
        chain, tools, x, asked = [k], [], goal, [(k, goal)]
        while True:
            x_in = mod.sm.inverse(x, rng)
            if mod.is_motor:
                break
            if len(mod.children) == 1:
                j = mod.children[0]
            else:
                j = self.choose_child(mod, x_in, rng)
                tools.append((chain[-1], x_in, j))
            chain.append(j)
            asked.append((j, x_in))
            mod, x = self.modules[j], x_in
        learners = tuple(sorted(set(chain) | self.modules[k].ancestors))
        return Plan(x_in, k, goal, learners, tuple(tools), tuple(asked))

    def learn(self, plan: Plan, m: np.ndarray, s: np.ndarray) -> None:
        for j in plan.learners:
            mod = self.modules[j]
            mod.sm.add(*mod.observed(m, s))
        if plan.goal is not None:
            mod = self.modules[plan.babbling]
            mod.interest.update(plan.goal, s[mod.out_slice])
        if self.defers_interest:
            self._scored.append(plan.babbling if plan.goal is not None else -1)
