"""Model babbling: which module picks the goal (DESIGN.md 5), as registered rules: the
paper's three (random, proportional, greedy)."""
from __future__ import annotations

from .. import choice
from .registry import register


def uniform(condition):
    """RMB: every module equally likely."""
    def rule(learner, rng):
        return int(rng.integers(learner.n_modules))
    return rule


def proportional(condition):
    """P-AMB: uniform with probability epsilon, otherwise proportional to the interests."""
    epsilon = condition.epsilon

    def rule(learner, rng):
        return choice.proportional(learner.interests(), epsilon, rng)
    return rule


def greedy(condition):
    """GR-AMB: uniform with probability epsilon, otherwise the most interesting module
    (ties by ``babbling_tie_rule``)."""
    epsilon, tie_rule = condition.epsilon, condition.babbling_tie_rule

    def rule(learner, rng):
        return choice.greedy(learner.interests(), epsilon, tie_rule, rng)
    return rule


register("model_babbling", "random", uniform, "random model babbling")
register("model_babbling", "proportional", proportional, "proportional model babbling")
register("model_babbling", "greedy", greedy, "greedy model babbling")
