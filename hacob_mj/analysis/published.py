"""What the paper published, to put beside our numbers, each with where it comes from.

Table 1 is in the paper's text. Fig. 5 is a figure: the paper's text gives none of its
medians or stars, so only the values that the project's specification and issues read off
it are here, each with its source; the others are None, and the report prints them as
"TODO: not transcribed" rather than guessing. The authors' box count included "no box" as
one of the boxes reached (issue 12: their F-RmB median of 2 is one box plus "none"), so
their box medians are compared with ``box_authors``, our count with "none" included.

The late behaviour percentages (last 20 % of iterations) of the conditions whose exact mean
curves are not in ``hacob_mj/reference/authors.npz`` are those quoted in issue 10; the
others are computed from the exact curves (``late_from_curves``).
"""
from __future__ import annotations

import numpy as np

PAPER_ORDER = ("F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC")
PUBLISHED_TRIALS = 100
PAPER_ITERATIONS = 100_000

# Table 1 of the paper: trials validating the criteria (of 100) and median abrupt changes
TABLE1 = {
    "F-RmB": {"waves_valid": 0, "abrupt_changes_median": 0},
    "F-RGB": {"waves_valid": 0, "abrupt_changes_median": 1},
    "H-RMB": {"waves_valid": 60, "abrupt_changes_median": 2},
    "H-P-AMB": {"waves_valid": 70, "abrupt_changes_median": 2},
    "H-GR-AMB": {"waves_valid": 7, "abrupt_changes_median": 6},
    "H-P-AMB-CTC": {"waves_valid": 79, "abrupt_changes_median": 1},
}
# the paper's text: "a significant difference between condition H-GR-AMB and others
# (Mann-Whitney U tests, p < 10^-4)" on the number of abrupt changes
GR_ABRUPT_P = 1e-4

# Fig. 5 medians (100 trials per condition), measure -> condition -> cells (boxes)
FIG5_MEDIANS: dict[str, dict[str, float | None]] = {
    m: {c: None for c in PAPER_ORDER} for m in ("hand", "stick_1", "stick_2", "object", "box_authors")
}
FIG5_MEDIANS["object"].update({"H-RMB": 2235, "H-P-AMB": 2440, "H-GR-AMB": 1238, "H-P-AMB-CTC": 2340})
FIG5_MEDIANS["stick_2"].update({"F-RmB": 310, "F-RGB": 150})
FIG5_MEDIANS["box_authors"].update({"F-RmB": 2})
FIG5_SOURCES = {
    "object": "issue 10 (object cells, 'paper median', read off Fig. 5)",
    "stick_2": "DESIGN.md section 5 (Fig. 5: F-RGB 150 stick-2 cells against 310 for random babbling)",
    "box_authors": "issue 12 (the authors' F-RmB box median of 2: one box plus 'none')",
}
# Fig. 5's significance stars, (measure, a, b) -> stars: none transcribed yet (TODO)
FIG5_STARS: dict[tuple[str, str, str], str] = {}

# late behaviour % (hand, stick, object) where the exact curves are not packaged (issue 10)
LATE_QUOTED = {
    "H-RMB": {"hand": 58.1, "stick": 22.9, "object": 19.0},
    "H-GR-AMB": {"hand": 39.0, "stick": 23.2, "object": 37.8},
    "H-P-AMB-CTC": {"hand": 51.3, "stick": 26.0, "object": 22.7},
}
LATE_SOURCE_QUOTED = "issue 10 (the paper's late percentages)"
LATE_SOURCE_CURVES = "the authors' exact mean curves (hacob_mj/reference/authors.npz), iterations 80k-100k"


def late_from_curves(reference: dict, condition: str, start: float = 80_000) -> dict[str, float] | None:
    """Mean of the authors' exact curve of each behaviour over their points from ``start``
    (their index counts the bootstrap, as ours does), or None without curves."""
    if f"{condition}/hand" not in reference:
        return None
    keep = reference["iterations"] >= start
    return {b: float(np.mean(reference[f"{condition}/{b}"][keep])) for b in ("hand", "stick", "object")}


def late_values(reference: dict) -> dict[str, dict]:
    """condition -> {"pct": {behaviour: %}, "source": ...}, for every paper condition."""
    out = {}
    for c in PAPER_ORDER:
        curves = late_from_curves(reference, c)
        if curves is not None:
            out[c] = {"pct": curves, "source": LATE_SOURCE_CURVES}
        elif c in LATE_QUOTED:
            out[c] = {"pct": dict(LATE_QUOTED[c]), "source": LATE_SOURCE_QUOTED}
    return out
