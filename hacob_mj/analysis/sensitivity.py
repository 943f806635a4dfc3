"""How the paper's findings move with choices the paper did not fix:
the nearest-neighbour tie rule, the clipping of the DMP commands, the flat goal space, the
exploration noise, the DMP set. The suites ``tasks/sensitivity*.toml`` run them; this reads
their trials (trial files or summaries, from one folder or several) and gives one table and
one figure for the kinematic study's report.

A trial's variant is read from the trial itself, not from its label: its configuration
against that of the paper condition it is closest to (fewest fields changed), and its
world against the report's. ``F-RGB-all`` is thus F-RGB with ``flat_outputs=all``, a
trial of the unclipped world is its condition with ``world=planar_tools_kinematic_unclipped``,
and one of the report's world driven by another DMP set is its condition with
``dmp=explauto2016`` (the DMP dimension: ``dmp_rows`` puts the sets side by side).
Each variant is compared with the baseline (same condition, no change) on the findings'
measures: the waves count (Fisher exact test), abrupt changes and object cells
(Mann-Whitney U).
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..agent.conditions import CONDITIONS
from .published import PAPER_ORDER
from .stats import binomial_ci, fisher, format_p, mann_whitney
from ..run_folder import find_inputs
from .trial_measures import TrialSummary, load_summaries
from ..envs.registry import split_dmp_world_name

BASELINE = "baseline"


def folders_of(source) -> list[Path]:
    """``source`` (one folder, or a list of them) as a list of paths."""
    return [Path(source)] if isinstance(source, (str, os.PathLike)) else [Path(f) for f in source]


def load(source, skip_bad: bool = False) -> list[TrialSummary]:
    """The sensitivity trials under ``source``: a folder, or several (their union; a trial
    found twice is refused, naming both files). They must all have one length."""
    files = []
    for folder in folders_of(source):
        found = find_inputs(folder)
        if not found:
            raise ValueError(f"no trial files or summaries under the sensitivity folder {folder}")
        files += found
    trials, _ = load_summaries(files, skip_bad=skip_bad)
    lengths = sorted({t.n for t in trials})
    if len(lengths) > 1:
        where = ", ".join(str(f) for f in folders_of(source))
        raise ValueError(f"sensitivity trials under {where} have different lengths {lengths} (episodes); "
                         "the variants are compared at one length")
    return trials


def variant(t: TrialSummary, baseline_world: str) -> tuple[str, str]:
    """(the paper condition the trial varies, what it changes: 'baseline' or 'key=value, ..')."""
    config = {k: v for k, v in t.config.items() if k != "name"}

    def changed(name: str) -> dict:
        ref = CONDITIONS[name].as_dict()
        return {k: v for k, v in config.items() if ref.get(k) != v}

    ref = t.base_condition if t.base_condition in PAPER_ORDER else \
        min(PAPER_ORDER, key=lambda c: (len(changed(c)), PAPER_ORDER.index(c)))
    parts = [f"{k}={v}" for k, v in sorted(changed(ref).items())]
    if t.env != baseline_world:
        (base, dmp), (ours, our_dmp) = split_dmp_world_name(t.env), split_dmp_world_name(baseline_world)
        parts.insert(0, f"dmp={dmp}" if base == ours and dmp != our_dmp else f"world={t.env}")
    return ref, ", ".join(parts) or BASELINE


def _row(trials: list[TrialSummary]) -> dict:
    valid = int(sum(t.waves["valid"] for t in trials))
    return {"trials": len(trials), "waves_valid": valid, "waves_valid_pct": 100.0 * valid / len(trials),
            "waves_valid_ci": list(binomial_ci(valid, len(trials))),
            "abrupt": [t.abrupt_changes for t in trials], "object": [t.exploration["object"] for t in trials],
            "late_object_pct": float(np.mean([t.late_pct["object"] for t in trials]))}


def table(trials: list[TrialSummary], baseline_world: str) -> dict:
    """Per (condition, variant): the findings' measures, and their tests against the
    baseline where it is present."""
    groups: dict[tuple[str, str], list[TrialSummary]] = {}
    for t in trials:
        groups.setdefault(variant(t, baseline_world), []).append(t)
    variants = [BASELINE] + sorted({v for _, v in groups} - {BASELINE})
    rows = []
    for cond in PAPER_ORDER:
        base = groups.get((cond, BASELINE))
        for v in variants:
            if (cond, v) not in groups:
                continue
            r = {"condition": cond, "variant": v, **_row(groups[(cond, v)])}
            r["abrupt_median"] = float(np.median(r["abrupt"]))
            r["object_median"] = float(np.median(r["object"]))
            if base is not None and v != BASELINE:
                b = _row(base)
                r["vs_baseline"] = {
                    "waves_fisher_p": fisher(r["waves_valid"], r["trials"], b["waves_valid"], b["trials"]),
                    "abrupt_p": mann_whitney(r["abrupt"], b["abrupt"])[1],
                    "object_p": mann_whitney(r["object"], b["object"])[1],
                    "object_ratio": float(r["object_median"] / np.median(b["object"])) if np.median(b["object"]) else None}
            rows.append(r)
    first = trials[0]
    return {"baseline_world": baseline_world, "baseline_dmp": split_dmp_world_name(baseline_world)[1],
            "iterations": first.iterations, "variants": variants, "rows": rows}


def dmp_rows(sens: dict) -> tuple[list[str], list[dict]]:
    """The DMP dimension: the DMP sets present (the baseline's first) and, per condition
    with more than one, each set's row (the baseline, or the variant ``dmp=<set>``)."""
    base = sens.get("baseline_dmp")
    sets = [base] + sorted({r["variant"][4:] for r in sens["rows"] if r["variant"].startswith("dmp=")
                            and "," not in r["variant"]})
    out = []
    for cond in PAPER_ORDER:
        got = {r["variant"]: r for r in sens["rows"] if r["condition"] == cond}
        per = {d: got.get(BASELINE if d == base else f"dmp={d}") for d in sets}
        if sum(r is not None for r in per.values()) > 1:
            out.append({"condition": cond, "sets": per})
    return sets, out


def markdown(sens: dict) -> list[str]:
    source = sens.get("source", "?")
    sources = ", ".join(f"`{s}`" for s in (source if isinstance(source, list) else [source]))
    lines = ["## Sensitivity: how the findings move with choices the paper did not fix", "",
             f"Suites tasks/sensitivity*.toml ({sens['iterations']} iterations per trial; trials from "
             f"{sources}). A variant is what a trial changes from its "
             f"paper condition on world `{sens['baseline_world']}`; p: against the baseline (waves: Fisher exact; "
             "abrupt changes and object cells: Mann-Whitney U). At this length the waves criteria and abrupt "
             "changes are compared between variants, not with the paper's Table 1.", "",
             "| condition | variant | trials | criteria met % [95 % CI] | p | abrupt (median) | p "
             "| object cells (median) | x baseline | p | late object % |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in sens["rows"]:
        vs = r.get("vs_baseline")
        ratio = "-" if not vs or vs["object_ratio"] is None else f"{vs['object_ratio']:.2f}"
        lines.append(
            f"| {r['condition']} | {r['variant']} | {r['trials']} | {r['waves_valid_pct']:.0f} "
            f"[{r['waves_valid_ci'][0]:.0f}, {r['waves_valid_ci'][1]:.0f}] | {format_p(vs['waves_fisher_p']) if vs else '-'} "
            f"| {r['abrupt_median']:g} | {format_p(vs['abrupt_p']) if vs else '-'} | {r['object_median']:g} | {ratio} "
            f"| {format_p(vs['object_p']) if vs else '-'} | {r['late_object_pct']:.1f} |")
    sets, dmp = dmp_rows(sens)
    if dmp:
        def cell(r, key, fmt):
            return "-" if r is None else fmt(r[key])
        lines += ["", "**The DMP set.** The rows above with the baseline and `dmp=...`, side by side: how much each "
                  "finding depends on the DMP set (docs/model.md#motor-commands). Per set: " + ", ".join(
                      f"`{d}`" + (" (the baseline's)" if k == 0 else "") for k, d in enumerate(sets)) + ".", "",
                  "| condition | trials | criteria met % | abrupt (median) | object cells (median) | late object % |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for row in dmp:
            rs = [row["sets"][d] for d in sets]
            lines.append("| " + " | ".join([
                row["condition"],
                " / ".join(cell(r, "trials", str) for r in rs),
                " / ".join(cell(r, "waves_valid_pct", lambda v: f"{v:.0f}") for r in rs),
                " / ".join(cell(r, "abrupt_median", lambda v: f"{v:g}") for r in rs),
                " / ".join(cell(r, "object_median", lambda v: f"{v:g}") for r in rs),
                " / ".join(cell(r, "late_object_pct", lambda v: f"{v:.1f}") for r in rs)]) + " |")
    lines += ["", "![sensitivity](sensitivity.png)"]
    return lines


def figure(sens: dict, out: Path) -> list[str]:
    """Three panels (criteria met, object cells, abrupt changes) per condition, one marker
    per variant."""
    import matplotlib.pyplot as plt

    from .figures import save_figure
    conds = [c for c in PAPER_ORDER if any(r["condition"] == c for r in sens["rows"])]
    variants = sens["variants"]
    width = 0.8 / max(1, len(variants))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    for k, v in enumerate(variants):
        colour = plt.cm.tab10(k % 10)
        for j, r in enumerate(r for r in sens["rows"] if r["variant"] == v):
            x = conds.index(r["condition"]) - 0.4 + (k + 0.5) * width
            pct, (lo, hi) = r["waves_valid_pct"], r["waves_valid_ci"]
            axes[0].errorbar([x], [pct], yerr=[[pct - lo], [hi - pct]], fmt="o", color=colour, ms=4, capsize=2,
                             label=v if j == 0 else None)
            for ax, key in ((axes[1], "object"), (axes[2], "abrupt")):
                q1, med, q3 = np.percentile(r[key], [25, 50, 75])
                ax.errorbar([x], [med], yerr=[[med - q1], [q3 - med]], fmt="o", color=colour, ms=4, capsize=2)
    for ax, title in zip(axes, ("criteria met, % (95 % CI)", "object cells (median, quartiles)",
                                "abrupt changes (median, quartiles)")):
        ax.set_xticks(range(len(conds)), conds, rotation=45, ha="right", fontsize=8)
        ax.set_title(title, fontsize=9)
    axes[0].legend(fontsize=7, frameon=False)
    fig.suptitle(f"Sensitivity of the findings ({sens['iterations']} iterations per trial)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out, "sensitivity")
