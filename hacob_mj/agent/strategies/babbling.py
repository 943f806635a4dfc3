"""Model babbling: which module picks the goal (docs/model.md#model-babbling), as registered rules.

The paper's three (random, proportional, greedy) and the 2016 supervisor's unused
'softmax' mode (``choose_babbling_module``: explauto's ``softmax_choice`` on the module
interests at temperature 0.1, with no uniform share).
"""
from __future__ import annotations

from .. import choice
from .registry import register

SOFTMAX_TEMPERATURE = 0.1      # the 2016 supervisor's constant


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


def softmax(temperature: float = SOFTMAX_TEMPERATURE):
    """A factory of softmax babbling at ``temperature``: P(module) ~ exp(interest / T),
    uniform while every interest is 0. Register another temperature with
    ``register("model_babbling", name, softmax(T))``."""
    if not temperature > 0:
        raise ValueError(f"softmax temperature must be > 0; got {temperature!r}")

    def factory(condition):
        def rule(learner, rng):
            return choice.softmax(learner.interests(), temperature, rng)
        return rule
    factory.__qualname__ = f"softmax[{temperature!r}]"     # one factory per temperature
    return factory


register("model_babbling", "random", uniform, "random model babbling", reads_interest=False)
register("model_babbling", "proportional", proportional, "proportional model babbling")
register("model_babbling", "greedy", greedy, "greedy model babbling")
register("model_babbling", "softmax", softmax(), f"softmax model babbling (T {SOFTMAX_TEMPERATURE})")
