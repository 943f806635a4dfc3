"""The HACOB learner (docs/model.md#the-learner): conditions, models, architectures.

The names below are imported when first used (PEP 562), so that importing a part of the
package, such as the curiosity rules' registry (``hacob_mj.agent.strategies``, which a
user's rule module imports to register itself), does not import the learner."""
from __future__ import annotations

from typing import TYPE_CHECKING

_WHERE = {"Learner": "architecture", "Plan": "architecture", "CONDITIONS": "conditions",
          "Condition": "conditions", "make_condition": "conditions", "with_overrides": "conditions"}

__all__ = ["CONDITIONS", "Condition", "Learner", "Plan", "make_condition", "with_overrides"]

if TYPE_CHECKING:
    from .architecture import Learner, Plan
    from .conditions import CONDITIONS, Condition, make_condition, with_overrides


def __getattr__(name):
    if name in _WHERE:
        import importlib
        value = getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
