"""Interest measures: how a module's goals are scored into its interest, as registered rules:
'local' is DESIGN.md 5's (the paper's)."""
from __future__ import annotations

from ..interest import InterestModel
from .registry import register


def local(low, high, condition) -> InterestModel:
    return InterestModel(low, high, condition.k, condition.competence_window,
                         condition.interest_rate, condition.competence_floor)


register("interest_measure", "local", local, "local progress")
