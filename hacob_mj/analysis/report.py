"""``analyze(run_dir, out)``: every trial under a folder (trial files, their summaries, or a
mix) -> report.json, report.md and the paper's figures (Table 1, Fig. 3-6), beside the
published values, with a written comparison of the paper's findings (findings.py) and,
given the sensitivity suites' trials, their table and figure (sensitivity.py)."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..fileio import check_folder, check_replaceable, read_json_dict, write_atomic, write_json_atomic
from ..reference.authors import load_reference
from . import figures as figure_files, findings, published, waves
from .behaviour import CATEGORIES
from .calibration import expected_bias, load_bias
from .published import PAPER_ITERATIONS, PAPER_ORDER, PUBLISHED_TRIALS, TABLE1
from .report_md import render_markdown
from .stats import binomial_ci, median_ci, pairwise
from ..run_folder import MANIFEST, REPORT_JSON, REPORT_MD, TRIAL_GLOB, find_inputs
from .trial_measures import TrialSummary, by_configuration, check_comparable, load_summaries

WAVES_RULE = waves.rule_text()      # the rule in words, for report.json and report.md
ABRUPT = "abrupt_changes"
CI_LEVEL = 0.95
# every file a report may write; an existing one is replaced only where an earlier report
# there lists it as its own (``owned``), or with --overwrite
REPORT_FILES = (REPORT_MD, REPORT_JSON, *figure_files.FIGURE_FILES)


def order(names) -> list[str]:
    """The paper's conditions in its order, then the others by name."""
    known = [c for c in PAPER_ORDER if c in names]
    return known + sorted(set(names) - set(known))


def group(summaries: list[TrialSummary]) -> dict[str, list[TrialSummary]]:
    """Trials by row (``by_configuration`` names them), in the paper's order, each row's
    trials by seed."""
    by_cond: dict[str, list[TrialSummary]] = {}
    for s in sorted(summaries, key=lambda s: (s.condition, s.seed, str(s.path))):
        by_cond.setdefault(s.condition, []).append(s)
    return {c: by_cond[c] for c in order(by_cond)}


def _quartiles(values) -> dict[str, float]:
    q1, med, q3 = np.percentile(np.asarray(values, dtype=float), [25, 50, 75])
    return {"median": float(med), "q1": float(q1), "q3": float(q3)}


def against_paper(ours: list[float], paper: dict | None) -> dict | None:
    """Where our distribution of a Fig. 5 measure differs from the authors': our median
    outside their quartiles, or their median outside our median's 95 % interval."""
    if paper is None:
        return None
    q = _quartiles(ours)
    lo, hi, cover = median_ci(ours, CI_LEVEL)
    return {"paper": paper, "median_ci": [lo, hi], "median_ci_coverage": cover,
            "median_outside_paper_quartiles": not paper["q1"] <= q["median"] <= paper["q3"],
            # too few trials for a 95 % interval: no claim either way
            "paper_median_outside_ci": cover >= CI_LEVEL and not lo <= paper["median"] <= hi}


def _rule_bias(condition: str, trials: int, data: dict) -> dict | None:
    b = expected_bias(condition, trials, data)
    return None if b is None else {"bias": b[0], "sd": b[1]}


def _timing(trials: list[TrialSummary]) -> dict:
    timed = [t.timing for t in trials if t.timing and t.timing.get("wall_time_s") is not None]
    cpu = [t["cpu_time_s"] for t in timed if t.get("cpu_time_s") is not None]
    return {"trials_timed": len(timed), "wall_time_s": float(sum(t["wall_time_s"] for t in timed)),
            "cpu_time_s": float(sum(cpu)) if len(cpu) == len(timed) else None}


def _condition_entry(trials: list[TrialSummary], run_dir: Path, bias: dict, row: dict) -> dict:
    measures = list(trials[0].exploration)
    at = trials[0].exploration_at
    valid = int(sum(t.waves["valid"] for t in trials))
    return {
        "condition": trials[0].base_condition,
        "changes": row["changes"],
        "labels": row["labels"],
        "trials": len(trials),
        "iterations": trials[0].iterations,
        "bootstrap": trials[0].bootstrap,
        "seeds": [t.seed for t in trials],
        "exploration": {m: _quartiles([t.exploration[m] for t in trials]) for m in measures},
        "exploration_vs_paper": {m: against_paper([t.exploration[m] for t in trials],
                                                  published.FIG5.get(m, {}).get(trials[0].base_condition))
                                 for m in measures if m in published.FIG5},
        "waves_valid": valid,
        "waves_valid_pct": 100.0 * valid / len(trials),
        "waves_valid_ci": list(binomial_ci(valid, len(trials), CI_LEVEL)),
        "waves_rule_bias": _rule_bias(trials[0].base_condition, len(trials), bias),
        "abrupt_changes_median": float(np.median([t.abrupt_changes for t in trials])),
        "abrupt_changes": _quartiles([t.abrupt_changes for t in trials]),
        "behaviour_late_pct": {c: float(np.mean([t.late_pct[c] for t in trials])) for c in CATEGORIES},
        "exploration_curve": {"episodes": at.tolist(),
                              **{m: np.median([t.exploration_curve[m] for t in trials], axis=0).tolist()
                                 for m in measures}},
        "timing": _timing(trials),
        "per_trial": [{"file": os.path.relpath(t.path, run_dir), "seed": t.seed, "label": t.label,
                       "waves_valid": bool(t.waves["valid"]), ABRUPT: t.abrupt_changes,
                       "exploration": t.exploration, "late_pct": t.late_pct} for t in trials],
    }


def _published(reference: dict) -> dict:
    return {"trials_per_condition": PUBLISHED_TRIALS, "iterations": PAPER_ITERATIONS, "table1": TABLE1,
            "gr_abrupt_p": published.GR_ABRUPT_P, "fig5_medians": published.FIG5_MEDIANS,
            "fig5": published.FIG5, "fig5_source": published.FIG5_SOURCE,
            "fig5_sources": published.FIG5_SOURCES,
            "fig5_stars": [{"measure": m, "a": a, "b": b, "stars": s} for (m, a, b), s in published.FIG5_STARS.items()],
            "late_pct": published.late_values(reference)}


def _inputs(summaries: list[TrialSummary]) -> dict:
    """How many trials were read from what: a summary beside its trial file, of that same
    trial, stands for it (the same numbers, without reading the trial file's arrays)."""
    files = sum(s.source == s.path for s in summaries)
    beside = sum(s.source != s.path and s.path.is_file() for s in summaries)
    return {"trial_files": files, "summaries": len(summaries) - files,
            "summaries_beside_trial_files": beside}


def build_report(summaries: list[TrialSummary], run_dir: Path) -> dict:
    check_comparable(summaries)
    summaries, rows = by_configuration(summaries)
    groups = group(summaries)
    bias = load_bias()
    conditions = {c: _condition_entry(trials, run_dir, bias, rows[c]) for c, trials in groups.items()}
    measures = list(summaries[0].exploration) + [ABRUPT]
    samples = {c: {**{m: [t.exploration[m] for t in trials] for m in measures[:-1]},
                   ABRUPT: [t.abrupt_changes for t in trials]} for c, trials in groups.items()}
    first = summaries[0]
    report = {
        "run_dir": str(run_dir),
        "world": first.env,
        "dmp": first.dmp,
        "iterations": first.iterations,
        "bootstrap": first.bootstrap,
        "conditions": conditions,
        "tests": pairwise(samples, measures),
        "published": _published(load_reference()),
        "waves_rule": WAVES_RULE,
        "inputs": _inputs(summaries),
        "missing": planned_missing(run_dir, summaries),
        "timing": _timing(summaries),
    }
    report["findings"] = findings.findings(report)
    return report


def owned(out: Path) -> set[str]:
    """The files of an earlier report in ``out``: its report.json, report.md and the
    figures its report.json lists (what regenerating the report replaces freely)."""
    old = read_json_dict(out / REPORT_JSON)
    if old is None or not {"conditions", "world", "waves_rule"} <= set(old):
        return set()
    made = old.get("figures") if isinstance(old.get("figures"), dict) else {}
    kept = old.get("figures_not_redrawn") if isinstance(old.get("figures_not_redrawn"), list) else []
    return {REPORT_MD, REPORT_JSON, *(f for fs in made.values() if isinstance(fs, list) for f in fs),
            *(f for f in kept if isinstance(f, str))}


def planned_missing(run_dir: Path, read: list[TrialSummary]) -> list[dict]:
    """The trials that a run's manifest (experiment/manifest.py) under ``run_dir`` planned
    and that are not among those read: an interrupted run, or failed trials. [] where there
    is no manifest."""
    have = {t.path.resolve() for t in read}
    missing = []
    for manifest in sorted(run_dir.rglob(MANIFEST)):
        doc = read_json_dict(manifest)
        entries = doc.get("trials") if doc else None
        if not isinstance(entries, list):
            continue
        for entry in entries:
            if not isinstance(entry, dict) or not isinstance(entry.get("file"), str):
                continue
            path = manifest.parent / entry["file"]
            if path.resolve() in have:
                continue
            status = str(entry.get("status", "?"))
            if path.exists():
                status = "its file is there but could not be analysed (see the skipped files)"
            elif status == "failed":
                status = f"failed: {entry.get('error') or 'no error recorded'}"
            elif status == "done":
                status = "done, but its file is not there any more"
            elif status in ("pending", "running"):
                status = "not run" if status == "pending" else "running when the manifest was last written"
            missing.append({"file": os.path.relpath(path, run_dir), "label": entry.get("label"),
                            "seed": entry.get("seed"), "status": status,
                            "manifest": os.path.relpath(manifest, run_dir),
                            "run_finished": bool(doc.get("finished"))})
    return missing


def analyze(run_dir: str | os.PathLike, out: str | os.PathLike | None = None,
            skip_bad: bool = False, files: list | None = None,
            sensitivity=None, overwrite: bool = False, figures: bool = True) -> dict:
    """Analyse every trial under ``run_dir`` (recursively: trial files, or their summaries
    where the trial files are absent), or only ``files`` (a suite's planned trials), and
    write report.json, report.md and the figures into ``out`` (default ``run_dir``).
    ``sensitivity``: a folder of the sensitivity suites' trials, or a list of folders (their
    union), for their table and figure. ``figures`` False writes the tables without drawing
    a figure (most of the time a report takes). Returns the report.

    Trials of different lengths or worlds are refused (ValueError naming them); so are
    unreadable or incomplete files, unless ``skip_bad``, which lists them in the report.
    A run's manifest under ``run_dir`` says which trials were planned: the missing ones
    are listed at the top of the report (``report["missing"]``). Files in ``out`` that the
    report would replace must be an earlier report's own (``owned``), unless ``overwrite``.
    """
    run_dir = Path(run_dir)
    target = Path(out) if out is not None else run_dir
    check_folder(target, "the report's folder")
    earlier = owned(target)
    check_replaceable(target, REPORT_FILES, earlier, "the report's folder", overwrite)
    files = find_inputs(run_dir) if files is None else [Path(f) for f in files]
    if not files:
        raise ValueError(f"no trial files ({TRIAL_GLOB}) or summaries under {run_dir}")
    sens_trials = None
    if sensitivity is not None:
        from .sensitivity import load as load_sensitivity
        sens_trials = load_sensitivity(sensitivity, skip_bad=skip_bad)   # checked before the long work
    summaries, skipped = load_summaries(files, skip_bad=skip_bad)
    if not summaries:
        raise ValueError(f"no readable trial file under {run_dir}: " + "; ".join(skipped))
    report = build_report(summaries, run_dir)
    summaries, _ = by_configuration(summaries)       # the figures name the rows as the report does
    report["skipped"] = skipped
    out = target
    out.mkdir(parents=True, exist_ok=True)
    if figures:
        made, notes = figure_files.make_all(summaries, report, out)
    else:
        made, notes = {}, ["Figures not drawn (--no-figures); any figure files in this folder are an earlier "
                           "report's."]
        # still an earlier report's own: the next report with figures replaces them freely
        report["figures_not_redrawn"] = sorted(f for f in earlier - {REPORT_MD, REPORT_JSON} if (out / f).exists())
    if sens_trials is not None:
        from .sensitivity import figure as sensitivity_figure, folders_of, table as sensitivity_table
        report["sensitivity"] = sensitivity_table(sens_trials, baseline_world=report["world"])
        sources = [str(f) for f in folders_of(sensitivity)]
        report["sensitivity"]["source"] = sources[0] if len(sources) == 1 else sources
        if figures:
            made["sensitivity"] = sensitivity_figure(report["sensitivity"], out)
    if report["iterations"] < PAPER_ITERATIONS:
        notes.insert(0, f"Trials of {report['iterations']} iterations, the paper's of {PAPER_ITERATIONS}: the "
                        "overlapping-waves criteria and abrupt changes describe a whole development and are "
                        "not comparable with Table 1 on shorter trials.")
    report["figures"] = made
    report["notes"] = notes
    write_json_atomic(out / REPORT_JSON, report)
    text = render_markdown(report).encode()
    write_atomic(out / REPORT_MD, lambda fh: fh.write(text))
    return report
