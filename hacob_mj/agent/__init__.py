"""The HACOB learner (docs/model.md#the-learner): conditions, models, architectures."""
from .architecture import Learner, Plan
from .conditions import CONDITIONS, Condition, make_condition, with_overrides

__all__ = ["CONDITIONS", "Condition", "Learner", "Plan", "make_condition", "with_overrides"]
