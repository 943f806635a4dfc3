"""Tool choice: which child of a module reaches its goal (docs/model.md#tool-choice), as registered rules.

The paper's two ('competence', the more competent tool; 'curiosity', CTC) and the 2016
supervisor's unused 'interest_greedy' mode (``choose_space_child``: uniform with
probability 0.1, otherwise the child of highest module interest, ties to the first).
"""
from __future__ import annotations

import numpy as np

from .. import choice
from .params import one_of, probability
from .registry import register

TIE_RULES = ("first", "random")
QUERIES = ("tiled", "direct")
TIE_RULE = one_of("first", TIE_RULES, "between equally good tools: the first listed in the world's "
                                      "tool_choice (2D: module 3, stick 1, as the 2016 argmax), or uniform")
UNIFORM = probability(0.1, "probability of a uniform choice of tool")


class ByCompetence:
    """The child whose stored outputs come nearest to the goal (ties by tie_rule)."""

    def __init__(self, params):
        self.tie_rule, self.how = params["tie_rule"], params["query"]

    def query(self, learner, chooser, goal: np.ndarray) -> np.ndarray:
        """The point looked up for ``goal`` (an input of ``chooser``).

        "tiled", as the 2016 supervisor did (``choose_space_child`` in the authors'
        src/supervisor.py): it wrote the goal into the sensory part of a full (m, s) vector
        through all the sensory indices, which the NumPy of early 2016 filled by repeating
        the goal, and read the chooser's input indices back. In 2D that gives the object
        goal's mirror image (goal_y, goal_x). "direct": the goal itself."""
        if self.how == "direct":
            return goal
        return np.resize(goal, learner.spec.sensory_dim)[chooser.in_slice]

    def __call__(self, learner, chooser, goal, rng) -> int:
        kids = chooser.children
        query = self.query(learner, chooser, goal)
        d = [learner.modules[j].sm.nearest_sqdist(query) for j in kids]
        return kids[choice.closest(d, self.tie_rule, rng)]


def by_curiosity(params):
    """CTC: uniform with probability uniform_probability, otherwise epsilon-proportional
    to the children's module interests."""
    uniform, epsilon = params["uniform_probability"], params["epsilon"]

    def rule(learner, chooser, goal, rng):
        kids = chooser.children
        if rng.random() < uniform:
            return kids[int(rng.integers(len(kids)))]
        weights = np.array([learner.modules[j].interest.interest for j in kids])
        return kids[choice.proportional(weights, epsilon, rng)]
    return rule


def greedy_by_interest(params):
    """Uniform with probability uniform_probability (0.1, as in 2016), otherwise the child
    of highest module interest (ties by tie_rule: 'first' is the 2016 argmax)."""
    uniform, tie_rule = params["uniform_probability"], params["tie_rule"]

    def rule(learner, chooser, goal, rng):
        kids = chooser.children
        if rng.random() < uniform:
            return kids[int(rng.integers(len(kids)))]
        return kids[choice.best([learner.modules[j].interest.interest for j in kids], tie_rule, rng)]
    return rule


register("tool_choice", "competence", ByCompetence, "tool choice by competence", reads_interest=False,
         params={"tie_rule": TIE_RULE,
                 "query": one_of("tiled", QUERIES, "the point looked up: the goal tiled over the "
                                 "outcome and read back, as the 2016 code did, or the goal itself")})
register("tool_choice", "curiosity", by_curiosity, "tool choice by curiosity",
         params={"uniform_probability": UNIFORM,
                 "epsilon": probability(0.1, "probability of a uniform choice within the choice by interest")})
register("tool_choice", "interest_greedy", greedy_by_interest, "greedy tool choice by interest",
         params={"uniform_probability": UNIFORM, "tie_rule": TIE_RULE})
