"""What the paper published, to put beside our numbers, each with where it comes from.

Table 1 is in the paper's text. Fig. 5 is a figure: its exact medians and quartiles were
read from the vector paths of the authors' own plots (``hacob_mj/reference/
authors_fig5.json``, which says from which files). Its significance stars are not
transcribed. The authors' box count included "no box" as one of the boxes reached (their
F-RmB median of 2 is one box plus "none"), so their box medians are compared with
``box_authors``, our count with "none" included.

The late behaviour percentages (last 20 % of iterations) of the conditions whose exact mean
curves are not in ``hacob_mj/reference/authors.npz`` are the paper's quoted ones; the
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

# Fig. 5 exactly (hacob_mj/reference/authors_fig5.json): measure -> condition -> median, q1,
# q3 of the cells (boxes) reached by 100 000 iterations, over the authors' 100 trials.
# Their box count includes "no box", so it is keyed ``box_authors`` as ours with "none".
def _fig5() -> tuple[dict[str, dict[str, dict[str, float]]], str]:
    from importlib import resources
    import json
    text = resources.files("hacob_mj").joinpath("reference/authors_fig5.json").read_text(encoding="utf-8")
    data = json.loads(text)
    rename = {"box": "box_authors"}
    return ({rename.get(m, m): {c: {k: float(v[k]) for k in ("median", "q1", "q3")} for c, v in per.items()}
             for m, per in data["measures"].items()}, data["_source"])


FIG5, FIG5_SOURCE = _fig5()
FIG5_MEDIANS: dict[str, dict[str, float | None]] = {
    m: {c: per.get(c, {}).get("median") for c in PAPER_ORDER} for m, per in FIG5.items()}
FIG5_SOURCES = {m: "hacob_mj/reference/authors_fig5.json: " + FIG5_SOURCE for m in FIG5}
# Fig. 5's significance stars, (measure, a, b) -> stars: none transcribed yet (TODO)
FIG5_STARS: dict[tuple[str, str, str], str] = {}

# late behaviour % (hand, stick, object) where the exact curves are not packaged (quoted)
LATE_QUOTED = {
    "H-RMB": {"hand": 58.1, "stick": 22.9, "object": 19.0},
    "H-GR-AMB": {"hand": 39.0, "stick": 23.2, "object": 37.8},
    "H-P-AMB-CTC": {"hand": 51.3, "stick": 26.0, "object": 22.7},
}
LATE_SOURCE_QUOTED = "the authors' late percentages as given to the project (their exact curves are not packaged)"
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
