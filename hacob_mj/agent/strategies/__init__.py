"""Curiosity rules as registered strategies: model babbling, tool choice, interest measure.

A condition names one rule of each kind (``Condition.model_babbling``, ``.tool_choice``,
``.interest_measure``). To add a rule, register a factory under a new name::

    from hacob_mj.agent import strategies
    strategies.register("model_babbling", "mine", lambda condition: my_rule, "my babbling")

and name it in a condition (docs/extending.md, "Adding a curiosity rule"), or name the
factory by import path (``"package.module:factory"``), which a suite's worker processes
import for themselves. Each kind's interface is a Protocol of ``registry``; what a rule
is given of the learner too (``registry.Learner``, ``registry.Module``). Importing this
package imports neither the learner nor the conditions: they import it.
"""
from . import babbling, measures, tools  # noqa: F401  (the built-in rules register themselves)
from .registry import (KINDS, InterestMeasure, Learner, ModelBabbling, Module, Strategy, ToolChoice, build,
                       get, names, register)

__all__ = ["KINDS", "InterestMeasure", "Learner", "ModelBabbling", "Module", "Strategy", "ToolChoice",
           "build", "get", "names", "register"]
