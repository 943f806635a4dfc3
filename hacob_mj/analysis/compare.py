"""Two studies side by side (``hacob-mj compare A B --out DIR``): the same conditions run in
two worlds (the kinematic world and MuJoCo), so that what physics changes can be told apart
from what the learner does. Reads the two reports' report.json (their per-trial values), so
it needs neither trial files nor summaries.

Per condition in both: trials meeting the waves criteria (Fisher exact test between the
studies), abrupt changes, every exploration measure and the late behaviours (Mann-Whitney
U between the studies' trials), beside the paper's values. Every p is also given after
Holm's correction over all the tests of the comparison (``p_holm``), and the differences that
survive it at 5 % are listed: with some sixty tests, a few raw p < 0.05 are expected by chance.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from ..fileio import check_folder, check_replaceable, read_json_dict, write_atomic, write_json_atomic
from ..run_folder import REPORT_JSON
from . import published
from .stats import fisher, format_p, holm, mann_whitney, stars


ALPHA = 0.05
SHOWN = ("a_median", "b_median", "a_pct", "b_pct", "p", "p_holm")   # of a test, in the list of differences


def read_report(path: str | os.PathLike) -> dict:
    """A report.json, or the folder holding one."""
    path = Path(path)
    if path.is_dir():
        path = path / REPORT_JSON
    if not path.is_file():
        raise FileNotFoundError(f"no report at {path} (hacob-mj analyze writes report.json)")
    try:
        report = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not a JSON report ({err})") from None
    if not isinstance(report, dict) or "conditions" not in report or "world" not in report:
        raise ValueError(f"{path}: not a hacob-mj report (no conditions or world)")
    report["_path"] = str(path)
    return report


def _per_trial(c: dict, key: str, sub: str | None = None) -> list[float]:
    return [float(t[key][sub] if sub else t[key]) for t in c["per_trial"] if key in t]


def _mw(a: list, b: list) -> dict | None:
    if not a or not b:
        return None
    u, p = mann_whitney(a, b)
    return {"a_median": float(np.median(a)), "b_median": float(np.median(b)), "u": u, "p": p, "stars": stars(p)}


def compare(a: dict, b: dict) -> dict:
    shared = [c for c in a["conditions"] if c in b["conditions"]]
    if not shared:
        raise ValueError(f"the reports have no condition in common ({', '.join(a['conditions'])} against "
                         f"{', '.join(b['conditions'])})")
    rows = {}
    for name in shared:
        ca, cb = a["conditions"][name], b["conditions"][name]
        measures = [m for m in ca["exploration"] if m in cb["exploration"]]
        rows[name] = {
            "trials": [ca["trials"], cb["trials"]],
            "waves_valid": [ca["waves_valid"], cb["waves_valid"]],
            "waves_valid_pct": [ca["waves_valid_pct"], cb["waves_valid_pct"]],
            "waves_valid_ci": [ca.get("waves_valid_ci"), cb.get("waves_valid_ci")],
            "waves": {"a_pct": ca["waves_valid_pct"], "b_pct": cb["waves_valid_pct"],
                      "p": fisher(ca["waves_valid"], ca["trials"], cb["waves_valid"], cb["trials"])},
            "abrupt_changes": _mw(_per_trial(ca, "abrupt_changes"), _per_trial(cb, "abrupt_changes")),
            "exploration": {m: _mw(_per_trial(ca, "exploration", m), _per_trial(cb, "exploration", m))
                            for m in measures},
            "late_pct": {k: _mw(_per_trial(ca, "late_pct", k), _per_trial(cb, "late_pct", k))
                         for k in ("hand", "stick", "object")},
        }
    family = _tests(rows)
    for (_, _, test), adjusted in zip(family, holm([t["p"] for _, _, t in family])):
        test["p_holm"] = adjusted
    return {"a": {"world": a["world"], "report": a["_path"], "iterations": a["iterations"]},
            "b": {"world": b["world"], "report": b["_path"], "iterations": b["iterations"]},
            "conditions": rows, "tests": len(family), "alpha": ALPHA,
            "significant_after_holm": [{"condition": name, "measure": measure, **{k: t[k] for k in SHOWN if k in t}}
                                       for name, measure, t in family if t["p_holm"] < ALPHA]}


def _tests(rows: dict) -> list[tuple[str, str, dict]]:
    """(condition, measure, test) of every test the comparison made, in the tables' order;
    the waves test is a dict of its own (``rows[c]["waves"]``) so that it can carry its
    adjusted p like the others."""
    family = []
    for name, r in rows.items():
        family.append((name, "waves criteria met", r["waves"]))
        if r["abrupt_changes"]:
            family.append((name, "abrupt changes", r["abrupt_changes"]))
        family += [(name, f"exploration {m}", t) for m, t in r["exploration"].items() if t]
        family += [(name, f"late {k} %", t) for k, t in r["late_pct"].items() if t]
    return family


def markdown(result: dict) -> str:
    wa, wb = result["a"]["world"], result["b"]["world"]
    lines = [f"# `{wa}` against `{wb}`", "",
             f"A: {result['a']['report']} ({result['a']['iterations']} iterations); "
             f"B: {result['b']['report']} ({result['b']['iterations']} iterations). The same learner in two "
             "worlds: a difference here is the physics', not the learner's. p: between the two studies "
             "(waves: Fisher exact; the others: Mann-Whitney U on the trials).", "",
             "## Table 1", "",
             "| condition | trials A / B | criteria met % A | % B | p | paper % | abrupt median A / B | p | paper |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for name, r in result["conditions"].items():
        pub = published.TABLE1.get(name, {})
        ab = r["abrupt_changes"]
        ci = [f" [{x[0]:.0f}, {x[1]:.0f}]" if x else "" for x in r["waves_valid_ci"]]
        lines.append(f"| {name} | {r['trials'][0]} / {r['trials'][1]} | {r['waves_valid_pct'][0]:.0f}{ci[0]} "
                     f"| {r['waves_valid_pct'][1]:.0f}{ci[1]} | {format_p(r['waves']['p'])} | {pub.get('waves_valid', '-')} "
                     f"| {ab['a_median']:g} / {ab['b_median']:g} | {format_p(ab['p'])} | {pub.get('abrupt_changes_median', '-')} |")
    measures = list(next(iter(result["conditions"].values()))["exploration"])
    lines += ["", "## Exploration: median A / B (p)", "",
              "| condition | " + " | ".join(measures) + " |", "| --- |" + " ---: |" * len(measures)]
    for name, r in result["conditions"].items():
        cells = [f"{e['a_median']:g} / {e['b_median']:g} ({format_p(e['p'])})" if e else "-"
                 for e in (r["exploration"].get(m) for m in measures)]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "## Behaviours in the last 20 % of iterations: median % A / B (p)", "",
              "| condition | hand | stick | object |", "| --- | ---: | ---: | ---: |"]
    for name, r in result["conditions"].items():
        cells = [f"{e['a_median']:.1f} / {e['b_median']:.1f} ({format_p(e['p'])})" if e else "-"
                 for e in (r["late_pct"][k] for k in ("hand", "stick", "object"))]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    found = result["significant_after_holm"]
    lines += ["", "## After Holm's correction", "",
              f"Over the {result['tests']} tests above (every p of the three tables), the differences with p < "
              f"{result['alpha']:g} once Holm's correction is applied: "
              + ("none." if not found else f"{len(found)}."), ""]
    if found:
        lines += ["| condition | measure | A / B | p | p after Holm |", "| --- | --- | ---: | ---: | ---: |"]
        for f in found:
            ab = (f"{f['a_median']:g} / {f['b_median']:g}" if "a_median" in f else f"{f['a_pct']:.0f} % / {f['b_pct']:.0f} %")
            lines.append(f"| {f['condition']} | {f['measure']} | {ab} | {format_p(f['p'])} | {format_p(f['p_holm'])} |")
    return "\n".join(lines) + "\n"


COMPARE_FILES = ("compare.md", "compare.json")


def owned(out: Path) -> set[str]:
    """The files of an earlier comparison in ``out`` (a compare.json of ours)."""
    old = read_json_dict(out / "compare.json")
    return set(COMPARE_FILES) if old is not None and {"a", "b", "conditions"} <= set(old) else set()


def write(a_path, b_path, out: str | os.PathLike, overwrite: bool = False) -> dict:
    """Compare the reports at ``a_path`` and ``b_path``; write compare.md and compare.json
    into ``out``, replacing an earlier comparison there, and other files of those names
    only with ``overwrite``."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file; the comparison goes into a folder")
    check_folder(out, "--out")
    check_replaceable(out, COMPARE_FILES, owned(out), "--out", overwrite)
    result = compare(read_report(a_path), read_report(b_path))
    out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(out / "compare.json", result)
    text = markdown(result).encode()
    write_atomic(out / "compare.md", lambda fh: fh.write(text))
    return result
