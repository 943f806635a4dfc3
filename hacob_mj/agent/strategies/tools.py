"""Tool choice: which child of a module reaches its goal (docs/model.md#tool-choice), as registered rules.

The paper's two ('competence', the more competent tool; 'curiosity', CTC) and the 2016
supervisor's unused 'interest_greedy' mode (``choose_space_child``: uniform with
probability 0.1, otherwise the child of highest module interest, ties to the first).
"""
from __future__ import annotations

import numpy as np

from .. import choice
from .registry import register


class ByCompetence:
    """The child whose stored outputs come nearest to the goal (ties by tool_tie_rule)."""

    def __init__(self, condition):
        self.tie_rule, self.how = condition.tool_tie_rule, condition.tool_query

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


def by_curiosity(condition):
    """CTC: uniform with probability ctc_uniform_probability, otherwise epsilon-proportional
    (ctc_epsilon) to the children's module interests."""
    uniform, epsilon = condition.ctc_uniform_probability, condition.ctc_epsilon

    def rule(learner, chooser, goal, rng):
        kids = chooser.children
        if rng.random() < uniform:
            return kids[int(rng.integers(len(kids)))]
        weights = np.array([learner.modules[j].interest.interest for j in kids])
        return kids[choice.proportional(weights, epsilon, rng)]
    return rule


def greedy_by_interest(condition):
    """Uniform with probability ctc_uniform_probability (0.1, as in 2016), otherwise the
    child of highest module interest (ties by tool_tie_rule: 'first' is the 2016 argmax)."""
    uniform, tie_rule = condition.ctc_uniform_probability, condition.tool_tie_rule

    def rule(learner, chooser, goal, rng):
        kids = chooser.children
        if rng.random() < uniform:
            return kids[int(rng.integers(len(kids)))]
        return kids[choice.best([learner.modules[j].interest.interest for j in kids], tie_rule, rng)]
    return rule


register("tool_choice", "competence", ByCompetence, "tool choice by competence", reads_interest=False)
register("tool_choice", "curiosity", by_curiosity, "tool choice by curiosity")
register("tool_choice", "interest_greedy", greedy_by_interest, "greedy tool choice by interest")
