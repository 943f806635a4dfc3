"""Interest measures: how a module's goals are scored into its interest, as registered rules.

'local' is the specification's (docs/model.md#interest-model, the paper's); 'global' is the 2016 code's unused sliding-window
mode (explauto ``MiscRandomInterest``, ``progress_mode='global'``), over the last
competence_window competences (explauto had one window, win_size, for both modes).
"""
from __future__ import annotations

from ..interest import GlobalProgress, InterestModel
from .registry import register


def local(low, high, condition) -> InterestModel:
    return InterestModel(low, high, condition.k, condition.competence_window,
                         condition.interest_rate, condition.competence_floor)


def global_progress(low, high, condition) -> GlobalProgress:
    return GlobalProgress(low, high, condition.competence_window, condition.competence_floor)


register("interest_measure", "local", local, "local progress")
register("interest_measure", "global", global_progress, "global progress")
