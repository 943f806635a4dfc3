"""The written comparison with the paper, generated from a report's numbers.

Three findings of the paper are checked, each with a verdict and a sentence of numbers:

1. the ordering of the conditions on object exploration (Fig. 5 medians, where transcribed),
   and whether each paper median lies outside the 95 % order-statistic interval of ours
   ("beyond what the trial count explains");
2. the overlapping-waves percentages (Table 1), each against ours with a Fisher exact test
   of the two counts (ours of n, theirs of 100): "beyond what the trial counts explain"
   when p < 0.05;
3. the abrupt changes of H-GR-AMB: more than every other condition (paper: median 6,
   Mann-Whitney p < 1e-4 against each).

A verdict is "holds", "partly", "does not hold" or "no data"; "not comparable" replaces it
when the trials are shorter than the paper's.
"""
from __future__ import annotations

from . import published
from .stats import fisher, median_ci

ALPHA = 0.05
GR = "H-GR-AMB"


def _test(report: dict, measure: str, a: str, b: str) -> dict | None:
    for t in report["tests"]:
        if t["measure"] == measure and {t["a"], t["b"]} == {a, b}:
            return t
    return None


def _p(p: float) -> str:
    return f"p = {p:.2g}" if p >= 1e-4 else "p < 1e-4"


def _ranked(names: list[str], value: dict) -> str:
    """'a 3 > b 2 = c 2': names in decreasing order of value."""
    text = f"{names[0]} {value[names[0]]:g}"
    for prev, name in zip(names, names[1:]):
        text += f" {'=' if value[name] == value[prev] else '>'} {name} {value[name]:g}"
    return text


def object_ordering(report: dict) -> dict:
    conds = report["conditions"]
    paper = {c: v for c, v in published.FIG5_MEDIANS["object"].items() if v is not None and c in conds}
    if len(paper) < 2:
        return {"finding": "object exploration ordering", "verdict": "no data",
                "text": "Fewer than two conditions with a transcribed Fig. 5 object median are in this report."}
    ours = {c: conds[c]["exploration"]["object"]["median"] for c in paper}
    theirs_order = sorted(paper, key=lambda c: -paper[c])
    ours_order = sorted(paper, key=lambda c: -ours[c])
    swaps = []
    for i, a in enumerate(theirs_order):
        for b in theirs_order[i + 1:]:
            if ours[a] < ours[b]:
                t = _test(report, "object", a, b)
                swaps.append(f"{b} above {a} ({_p(t['p'])})" if t else f"{b} above {a}")
    ratio = ", ".join(f"{c} {ours[c]:g} / {paper[c]:g} = {ours[c] / paper[c]:.2f}" for c in theirs_order)
    text = (f"Paper (Fig. 5 medians, object cells): {_ranked(theirs_order, paper)}. "
            f"Ours: {_ranked(ours_order, ours)}. Ours / paper: {ratio}.")
    if swaps:
        text += " Out of the paper's order: " + "; ".join(swaps) + " (Mann-Whitney, ours)."
    cis = _median_cis(conds, paper)
    outside = [c for c in theirs_order if c in cis and not cis[c][0] <= paper[c] <= cis[c][1]]
    if outside:
        text += (" Beyond what the trial count explains: the paper's median lies outside the 95 % "
                 "interval of our median (order statistics) for "
                 + ", ".join(f"{c} ({paper[c]:g} against [{cis[c][0]:g}, {cis[c][1]:g}])" for c in outside) + ".")
    return {"finding": "object exploration ordering", "verdict": "holds" if not swaps else "does not hold",
            "paper": paper, "ours": ours, "median_ci": {c: list(v) for c, v in cis.items()},
            "outside_ci": outside, "text": text}


def _median_cis(conds: dict, names) -> dict[str, tuple[float, float]]:
    """95 % interval of each condition's median object cells, where its per-trial values
    are in the report and give the interval 95 % coverage (6 trials or more)."""
    out = {}
    for c in names:
        values = [t["exploration"]["object"] for t in conds[c].get("per_trial", [])]
        if len(values) >= 6:
            lo, hi, _ = median_ci(values)
            out[c] = (lo, hi)
    return out


def waves_percentages(report: dict) -> dict:
    conds = report["conditions"]
    rows, consistent = [], []
    n_paper = published.PUBLISHED_TRIALS
    for c, pub in published.TABLE1.items():
        if c not in conds:
            continue
        e = conds[c]
        p = fisher(e["waves_valid"], e["trials"], pub["waves_valid"], n_paper)
        lo, hi = e["waves_valid_ci"]
        bias = e.get("waves_rule_bias")
        rows.append({"condition": c, "ours": e["waves_valid"], "trials": e["trials"], "pct": e["waves_valid_pct"],
                     "ci": [lo, hi], "paper_pct": 100.0 * pub["waves_valid"] / n_paper, "fisher_p": p,
                     "rule_bias_pct": None if bias is None else 100.0 * bias["bias"] / e["trials"]})
        consistent.append(p >= ALPHA)
    if not rows:
        return {"finding": "overlapping-waves percentages", "verdict": "no data",
                "text": "None of the paper's conditions is in this report."}
    parts = []
    for r in rows:
        mark = "" if r["fisher_p"] >= ALPHA else ", beyond what the trial counts explain"
        parts.append(f"{r['condition']} {r['pct']:.0f} % [{r['ci'][0]:.0f}, {r['ci'][1]:.0f}] against "
                     f"{r['paper_pct']:.0f} % ({r['pct'] - r['paper_pct']:+.0f} points, Fisher {_p(r['fisher_p'])}{mark})")
    verdict = "holds" if all(consistent) else ("partly" if any(consistent) else "does not hold")
    text = ("Trials meeting the criteria, ours (95 % Wilson interval) against the paper's 100 trials: "
            + "; ".join(parts) + ". The rule's own measured bias is in Table 1.")
    return {"finding": "overlapping-waves percentages", "verdict": verdict, "rows": rows, "text": text}


def gr_abrupt_changes(report: dict) -> dict:
    conds = report["conditions"]
    if GR not in conds or len(conds) < 2:
        return {"finding": "abrupt changes of H-GR-AMB", "verdict": "no data",
                "text": "H-GR-AMB and at least one other condition are needed."}
    gr = conds[GR]["abrupt_changes_median"]
    others = {c: e["abrupt_changes_median"] for c, e in conds.items() if c != GR}
    tests = {c: _test(report, "abrupt_changes", GR, c) for c in others}
    above = all(gr > m for m in others.values())
    strong = all(t is not None and t["p"] < published.GR_ABRUPT_P for t in tests.values())
    weak = all(t is not None and t["p"] < ALPHA for t in tests.values())
    verdict = "holds" if above and strong else ("partly" if above and weak else "does not hold")
    text = (f"Median abrupt changes: H-GR-AMB {gr:g} (paper 6) against "
            + ", ".join(f"{c} {m:g} ({_p(tests[c]['p']) if tests[c] else 'not tested'})" for c, m in others.items())
            + f"; the paper: p < {published.GR_ABRUPT_P:g} against every other condition.")
    return {"finding": "abrupt changes of H-GR-AMB", "verdict": verdict, "ours_median": gr,
            "paper_median": published.TABLE1[GR]["abrupt_changes_median"],
            "p": {c: t["p"] for c, t in tests.items() if t}, "text": text}


def findings(report: dict) -> list[dict]:
    out = [object_ordering(report), waves_percentages(report), gr_abrupt_changes(report)]
    if report["iterations"] < published.PAPER_ITERATIONS:
        for f in out:
            if f["verdict"] != "no data":
                f["verdict"] = "not comparable"
                f["text"] += f" (Trials of {report['iterations']} iterations, the paper's of {published.PAPER_ITERATIONS}.)"
    return out
