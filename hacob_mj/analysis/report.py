"""``analyze(run_dir, out)``: every trial file under a run directory -> report.json,
report.md and the paper's figures (Table 1, Fig. 3-6), next to the published values."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..experiment.atomic import write_atomic, write_json_atomic
from . import figures
from .behaviour import CATEGORIES
from .calibration import expected_bias, load_bias
from .stats import pairwise
from .trials import PATTERN, TrialSummary, check_comparable, find_trial_files, load_summaries

PAPER_ORDER = ("F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC")
# Table 1 of the paper: trials validating the criteria (of 100) and median abrupt changes
PUBLISHED = {
    "F-RmB": {"waves_valid": 0, "abrupt_changes_median": 0},
    "F-RGB": {"waves_valid": 0, "abrupt_changes_median": 1},
    "H-RMB": {"waves_valid": 60, "abrupt_changes_median": 2},
    "H-P-AMB": {"waves_valid": 70, "abrupt_changes_median": 2},
    "H-GR-AMB": {"waves_valid": 7, "abrupt_changes_median": 6},
    "H-P-AMB-CTC": {"waves_valid": 79, "abrupt_changes_median": 1},
}
PUBLISHED_TRIALS = 100
PAPER_ITERATIONS = 100_000
WAVES_RULE = (
    "Each curve is read as its median over consecutive 2000-iteration windows, then as the running "
    "median of three windows, so that a spike shorter than two windows does not count. A curve has "
    "risen at the first window above 10 % or above half its final level (median over the second half), "
    "whichever is lower; the step out of that window still belongs to the rise, which may be steep. A "
    "trial meets the criteria when stick and object final levels exceed 10 %, the object rises at least "
    "1000 iterations after the stick, and after its rise neither curve changes by 15 points or more "
    "between consecutive windows."
)
ABRUPT = "abrupt_changes"


def _order(names) -> list[str]:
    known = [c for c in PAPER_ORDER if c in names]
    return known + sorted(set(names) - set(known))


def _quartiles(values) -> dict[str, float]:
    q1, med, q3 = np.percentile(np.asarray(values, dtype=float), [25, 50, 75])
    return {"median": float(med), "q1": float(q1), "q3": float(q3)}


def _rule_bias(condition: str, trials: int, data: dict) -> dict | None:
    b = expected_bias(condition, trials, data)
    return None if b is None else {"bias": b[0], "sd": b[1]}


def _condition_entry(trials: list[TrialSummary], run_dir: Path, bias: dict) -> dict:
    measures = list(trials[0].exploration)
    at = trials[0].exploration_at
    return {
        "condition": trials[0].base_condition,
        "trials": len(trials),
        "iterations": trials[0].iterations,
        "bootstrap": trials[0].bootstrap,
        "seeds": [t.seed for t in trials],
        "exploration": {m: _quartiles([t.exploration[m] for t in trials]) for m in measures},
        "waves_valid": int(sum(t.waves["valid"] for t in trials)),
        "waves_valid_pct": float(100.0 * np.mean([t.waves["valid"] for t in trials])),
        "waves_rule_bias": _rule_bias(trials[0].base_condition, len(trials), bias),
        "abrupt_changes_median": float(np.median([t.abrupt_changes for t in trials])),
        "behaviour_late_pct": {c: float(np.mean([t.late_pct[c] for t in trials])) for c in CATEGORIES},
        "exploration_curve": {"episodes": at.tolist(),
                              **{m: np.median([t.exploration_curve[m] for t in trials], axis=0).tolist()
                                 for m in measures}},
        "per_trial": [{"file": os.path.relpath(t.path, run_dir), "seed": t.seed,
                       "waves_valid": bool(t.waves["valid"]), ABRUPT: t.abrupt_changes,
                       "exploration": t.exploration} for t in trials],
    }


def build_report(summaries: list[TrialSummary], run_dir: Path) -> dict:
    check_comparable(summaries)
    by_cond: dict[str, list[TrialSummary]] = {}
    for s in sorted(summaries, key=lambda s: (s.condition, s.seed, str(s.path))):
        by_cond.setdefault(s.condition, []).append(s)
    names = _order(by_cond)
    bias = load_bias()
    conditions = {c: _condition_entry(by_cond[c], run_dir, bias) for c in names}
    measures = list(summaries[0].exploration) + [ABRUPT]
    samples = {c: {**{m: [t.exploration[m] for t in by_cond[c]] for m in measures[:-1]},
                   ABRUPT: [t.abrupt_changes for t in by_cond[c]]} for c in names}
    first = summaries[0]
    return {
        "run_dir": str(run_dir),
        "world": first.env,
        "iterations": first.iterations,
        "bootstrap": first.bootstrap,
        "conditions": conditions,
        "tests": pairwise(samples, measures),
        "published": {"trials_per_condition": PUBLISHED_TRIALS, "table1": PUBLISHED,
                      "exploration": "only shown as box plots (paper Fig. 5); no numbers published"},
        "waves_rule": WAVES_RULE,
    }


def _fmt(x: float) -> str:
    return f"{x:g}" if float(x).is_integer() else f"{x:.1f}"


def render_markdown(report: dict) -> str:
    conds = report["conditions"]
    lines = [
        "# HACOB reproduction report", "",
        f"Run directory: `{report['run_dir']}`; world `{report['world']}`; "
        f"{report['iterations']} iterations after a {report['bootstrap']}-iteration bootstrap per trial.", "",
        "## Table 1: behavioural analysis", "",
        "Trials meeting the overlapping-waves criteria (automated rule, see below) and the median "
        "number of abrupt changes; the paper ran 100 trials of 100 000 iterations per condition. "
        "Rule bias: what the rule's count of this many trials differs from the authors' own verdicts, "
        "measured held out on 300 of their (kinematic) trials, with its spread "
        "(hacob_mj/analysis/waves_bias.json).", "",
        "| condition | trials | criteria met | % | rule bias | paper (of 100) | median abrupt changes | paper |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, c in conds.items():
        pub = PUBLISHED.get(name, {})
        b = c.get("waves_rule_bias")
        bias = "-" if b is None else f"{round(b['bias'], 1) + 0.0:+.1f} ± {b['sd']:.1f}"
        lines.append(f"| {name} | {c['trials']} | {c['waves_valid']} | {c['waves_valid_pct']:.0f} | {bias} | "
                     f"{pub.get('waves_valid', '-')} | {_fmt(c['abrupt_changes_median'])} | "
                     f"{pub.get('abrupt_changes_median', '-')} |")
    measures = list(next(iter(conds.values()))["exploration"])
    lines += ["", "## Exploration (median [q1, q3] over trials)", "",
              "The paper gives these only as box plots (its Fig. 5), not as numbers, so there is no "
              "published value to put beside them; compare with the figure.", "",
              "| condition | " + " | ".join(measures) + " |",
              "| --- |" + " ---: |" * len(measures)]
    for name, c in conds.items():
        cells = [f"{_fmt(c['exploration'][m]['median'])} [{_fmt(c['exploration'][m]['q1'])}, "
                 f"{_fmt(c['exploration'][m]['q3'])}]" for m in measures]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "## Behaviours in the last 20 % of iterations (mean %)", "",
              "| condition | hand | stick | object |", "| --- | ---: | ---: | ---: |"]
    for name, c in conds.items():
        b = c["behaviour_late_pct"]
        lines.append(f"| {name} | {b['hand']:.1f} | {b['stick']:.1f} | {b['object']:.1f} |")
    lines += ["", "## Mann-Whitney U tests (two-sided)", "",
              "Stars: * p<0.05, ** p<0.01, *** p<0.001, **** p<0.0001.", "",
              "| measure | a | b | U | p | |", "| --- | --- | --- | ---: | ---: | --- |"]
    for t in report["tests"]:
        lines.append(f"| {t['measure']} | {t['a']} | {t['b']} | {t['u']:g} | {t['p']:.3g} | {t['stars']} |")
    lines += ["", "## Overlapping-waves rule", "", report["waves_rule"], "",
              "Cross-validated on the authors' own verdicts for 300 of their trials "
              "(see docs/waves-calibration.md in the repository).", ""]
    if report.get("figures"):
        lines += ["## Figures", ""]
        for name, files in report["figures"].items():
            png = [f for f in files if f.endswith(".png")]
            if png:
                lines += [f"![{name}]({png[0]})", ""]
    if report.get("notes"):
        lines += ["## Notes", ""] + [f"- {n}" for n in report["notes"]] + [""]
    if report.get("skipped"):
        lines += ["## Skipped files", ""] + [f"- {s}" for s in report["skipped"]] + [""]
    return "\n".join(lines)


def analyze(run_dir: str | os.PathLike, out: str | os.PathLike | None = None,
            skip_bad: bool = False, files: list | None = None) -> dict:
    """Analyse every trial file under ``run_dir`` (recursively), or only ``files`` (a
    suite's planned trials), and write report.json, report.md and the figures into
    ``out`` (default ``run_dir``). Returns the report.

    Trials of different lengths or worlds are refused (ValueError naming them); so are
    unreadable or incomplete files, unless ``skip_bad``, which lists them in the report.
    """
    run_dir = Path(run_dir)
    files = find_trial_files(run_dir) if files is None else [Path(f) for f in files]
    if not files:
        raise ValueError(f"no trial files ({PATTERN}) under {run_dir}")
    summaries, skipped = load_summaries(files, skip_bad=skip_bad)
    if not summaries:
        raise ValueError(f"no readable trial file under {run_dir}: " + "; ".join(skipped))
    report = build_report(summaries, run_dir)
    report["skipped"] = skipped
    out = Path(out) if out is not None else run_dir
    out.mkdir(parents=True, exist_ok=True)
    made, notes = figures.make_all(summaries, report, out)
    if report["iterations"] < PAPER_ITERATIONS:
        notes.insert(0, f"Trials of {report['iterations']} iterations, the paper's of {PAPER_ITERATIONS}: the "
                        "overlapping-waves criteria and abrupt changes describe a whole development and are "
                        "not comparable with Table 1 on shorter trials.")
    report["figures"] = made
    report["notes"] = notes
    write_json_atomic(out / "report.json", report)
    text = render_markdown(report).encode()
    write_atomic(out / "report.md", lambda fh: fh.write(text))
    return report
