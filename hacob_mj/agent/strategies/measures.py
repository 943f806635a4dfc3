"""Interest measures: how a module's goals are scored into its interest, as registered rules.

'local' is the specification's (docs/model.md#interest-model, the paper's); 'global' is the 2016 code's unused sliding-window
mode (explauto ``MiscRandomInterest``, ``progress_mode='global'``), over the last
``window`` competences (explauto had one window, win_size, for both modes).
"""
from __future__ import annotations

from ..interest import GlobalProgress, InterestModel
from .params import at_least_one, non_negative
from .registry import register

WINDOW = at_least_one(200, "competences averaged: local, while k or fewer goals are stored; "
                           "global, the last ones, in two halves")
FLOOR = non_negative(0.1, "competence c = -max(distance, floor) / diagonal of the goal space")


def local(low, high, params) -> InterestModel:
    return InterestModel(low, high, params["k"], params["window"], params["rate"], params["floor"])


def global_progress(low, high, params) -> GlobalProgress:
    return GlobalProgress(low, high, params["window"], params["floor"])


register("interest_measure", "local", local, "local progress",
         params={"k": at_least_one(20, "the stored goals nearest to a new goal, whose mean competence "
                                       "it is compared with"),
                 "window": WINDOW,
                 "rate": at_least_one(200, "module interest I <- I + (i - I) / rate"),
                 "floor": FLOOR})
register("interest_measure", "global", global_progress, "global progress",
         params={"window": WINDOW, "floor": FLOOR})
