"""Model babbling: which module picks the goal (docs/model.md#model-babbling), as registered rules.

The paper's three (random, proportional, greedy) and the 2016 supervisor's unused
'softmax' mode (``choose_babbling_module``: explauto's ``softmax_choice`` on the module
interests at temperature 0.1, with no uniform share).
"""
from __future__ import annotations

from .. import choice
from .params import one_of, positive, probability
from .registry import register

SOFTMAX_TEMPERATURE = 0.1      # the 2016 supervisor's constant
TIE_RULES = ("first", "random")
EPSILON = probability(0.1, "probability of a uniform choice of module")


def uniform(params):
    """RMB: every module equally likely."""
    def rule(learner, rng):
        return int(rng.integers(learner.n_modules))
    return rule


def proportional(params):
    """P-AMB: uniform with probability epsilon, otherwise proportional to the interests."""
    epsilon = params["epsilon"]

    def rule(learner, rng):
        return choice.proportional(learner.interests(), epsilon, rng)
    return rule


def greedy(params):
    """GR-AMB: uniform with probability epsilon, otherwise the most interesting module
    (ties by ``tie_rule``)."""
    epsilon, tie_rule = params["epsilon"], params["tie_rule"]

    def rule(learner, rng):
        return choice.greedy(learner.interests(), epsilon, tie_rule, rng)
    return rule


def softmax(params):
    """P(module) ~ exp(interest / temperature), uniform while every interest is 0."""
    temperature = params["temperature"]

    def rule(learner, rng):
        return choice.softmax(learner.interests(), temperature, rng)
    return rule


register("model_babbling", "random", uniform, "random model babbling", reads_interest=False)
register("model_babbling", "proportional", proportional, "proportional model babbling",
         params={"epsilon": EPSILON})
register("model_babbling", "greedy", greedy, "greedy model babbling",
         params={"epsilon": EPSILON,
                 "tie_rule": one_of("first", TIE_RULES, "between equally interesting modules: the "
                                    "lowest-numbered (the 2016 code's dict order), or uniform")})
register("model_babbling", "softmax", softmax, "softmax model babbling",
         params={"temperature": positive(SOFTMAX_TEMPERATURE, "the temperature T")})
