"""Curiosity rules as registered strategies: model babbling, tool choice, interest measure.

A condition holds one rule of each kind (``Condition.model_babbling``, ``.tool_choice``,
``.interest_measure``), with the parameters the rule declares. To add a rule, register a
factory under a new name, with its parameters::

    from hacob_mj.agent import strategies
    strategies.register("model_babbling", "mine", my_factory, "my babbling", params={"beta": 1.0})

and name it in a condition (docs/extending.md, "Adding a curiosity rule"), or name the
factory by import path (``"package.module:factory"``), which a suite's worker processes
import for themselves. Each kind's interface is a Protocol of ``registry``; what a rule
is given of the learner too (``registry.Learner``, ``registry.Module``). Importing this
package imports neither the learner nor the conditions: they import it.
"""
from . import babbling, measures, tools  # noqa: F401  (the built-in rules register themselves)
from .params import Param, ParameterError, Rule, at_least_one, non_negative, one_of, positive, probability
from .registry import (KINDS, InterestMeasure, Learner, ModelBabbling, Module, Strategy, ToolChoice, build,
                       get, names, register)

__all__ = ["KINDS", "InterestMeasure", "Learner", "ModelBabbling", "Module", "Param", "ParameterError",
           "Rule", "Strategy", "ToolChoice", "at_least_one", "build", "get", "names", "non_negative",
           "one_of", "positive", "probability", "register"]
