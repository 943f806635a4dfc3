"""report.md from a report (report.py): the findings, Table 1, Fig. 5's numbers and the
late behaviours, each beside the paper's, then every test, the sensitivity suites, the
waves rule and the figures."""
from __future__ import annotations

from ..seeds import format_seeds
from . import published
from .stats import format_p

MEASURE_NAMES = {"hand": "hand", "stick_1": "stick 1", "stick_2": "stick 2", "object": "object",
                 "box": "boxes (ours)", "box_authors": "boxes (authors' count)"}


def _fmt(x: float) -> str:
    return f"{x:g}" if float(x).is_integer() else f"{x:.1f}"


def _findings(report: dict) -> list[str]:
    lines = ["## The paper's findings", "",
             "Generated from the numbers below (hacob_mj/analysis/findings.py).", ""]
    for f in report["findings"]:
        lines.append(f"- **{f['finding']}: {f['verdict']}.** {f['text']}")
    return lines + [""]


def _table1(report: dict) -> list[str]:
    conds = report["conditions"]
    by_c = {r["condition"]: r for f in report["findings"] if f["finding"].startswith("overlapping")
            for r in f.get("rows", [])}
    lines = [
        "## Table 1: behavioural analysis", "",
        "Trials meeting the overlapping-waves criteria (automated rule, see below) with a 95 % Wilson "
        "interval, and the number of abrupt changes (median [q1, q3]); the paper ran 100 trials of "
        "100 000 iterations per condition. Fisher: exact test of our count against the paper's. Rule bias: "
        "what the rule's count of this many trials differs from the authors' own verdicts, measured held "
        "out on 300 of their (kinematic) trials, with its spread (hacob_mj/analysis/waves_bias.json).", "",
        "| condition | trials | criteria met | % [95 % CI] | rule bias | paper (of 100) | Fisher p "
        "| abrupt changes | paper |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name, c in conds.items():
        pub = published.TABLE1.get(name, {})
        b = c.get("waves_rule_bias")
        bias = "-" if b is None else f"{round(b['bias'], 1) + 0.0:+.1f} ± {b['sd']:.1f}"
        lo, hi = c["waves_valid_ci"]
        fisher = by_c.get(name)
        a = c["abrupt_changes"]
        lines.append(f"| {name} | {c['trials']} | {c['waves_valid']} | {c['waves_valid_pct']:.0f} [{lo:.0f}, {hi:.0f}] "
                     f"| {bias} | {pub.get('waves_valid', '-')} | {format_p(fisher['fisher_p']) if fisher else '-'} "
                     f"| {_fmt(a['median'])} [{_fmt(a['q1'])}, {_fmt(a['q3'])}] | {pub.get('abrupt_changes_median', '-')} |")
    return lines + [""]


def _exploration(report: dict) -> list[str]:
    conds = report["conditions"]
    measures = list(next(iter(conds.values()))["exploration"])
    lines = ["## Exploration (Fig. 5): ours beside the authors', median [q1, q3] over trials", "",
             "Cells of the 100 x 100 grid reached by the final position of each item, and boxes reached. "
             "The authors counted \"no box\" as one of the boxes reached (their F-RmB median of 2 is one "
             "box plus none): *boxes (authors' count)* is ours counted that way, and it is the one put "
             "beside theirs and drawn in Fig. 5; *boxes (ours)* leaves \"none\" out. The authors' "
             f"values are exact ({report['published'].get('fig5_source', '')}). "
             "**Bold**: our median lies outside the authors' quartiles; †: the authors' median lies "
             "outside our median's 95 % interval (distribution-free, from the order statistics).", "",
             "| condition | " + " | ".join(MEASURE_NAMES.get(m, m) for m in measures) + " |",
             "| --- |" + " ---: |" * len(measures)]
    differ = []
    for name, c in conds.items():
        cells = []
        for m in measures:
            q = c["exploration"][m]
            cell = f"{_fmt(q['median'])} [{_fmt(q['q1'])}, {_fmt(q['q3'])}]"
            vs = c.get("exploration_vs_paper", {}).get(m)
            if vs is not None:
                p = vs["paper"]
                if vs["median_outside_paper_quartiles"]:
                    cell = f"**{cell}**"
                mark = " †" if vs["paper_median_outside_ci"] else ""
                cell += f" / {_fmt(p['median'])} [{_fmt(p['q1'])}, {_fmt(p['q3'])}]{mark}"
                if vs["median_outside_paper_quartiles"] or vs["paper_median_outside_ci"]:
                    side = "below" if q["median"] < p["median"] else "above"
                    differ.append(f"{name}, {MEASURE_NAMES.get(m, m)}: our median {_fmt(q['median'])} is {side} "
                                  f"the authors' {_fmt(p['median'])} ({q['median'] / p['median']:.2f} of it; "
                                  f"their quartiles [{_fmt(p['q1'])}, {_fmt(p['q3'])}], our median's 95 % "
                                  f"interval [{_fmt(vs['median_ci'][0])}, {_fmt(vs['median_ci'][1])}])"
                                  if p["median"] else f"{name}, {MEASURE_NAMES.get(m, m)}: differs")
            cells.append(cell)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("")
    if differ:
        lines += ["Where our distribution differs from the authors':", ""] + [f"- {d}." for d in differ]
    else:
        lines.append("Every median lies within the authors' quartiles, and every one of their medians "
                     "within our median's 95 % interval.")
    return lines + [""]


def _fig5_tests(report: dict, pairs) -> list[str]:
    """Our Mann-Whitney tests of Fig. 5's pairs beside the order of the authors' medians (the
    paper's own stars are not transcribed; its text states two orders, marked)."""
    fig5 = report["published"].get("fig5", {})
    lines = ["## Fig. 5's comparisons: our Mann-Whitney tests beside the authors' order", "",
             "Stars: * p<0.05, ** p<0.01, *** p<0.001, **** p<0.0001; ns: not significant. Authors: the "
             "order of their medians (exact, Fig. 5); the paper's text states two of these orders "
             "(marked ‡: H-P-AMB explores the object more than H-RMB; H-P-AMB-CTC stick 2 more than "
             "H-P-AMB). Agree: our medians are in the authors' order.", "",
             "| measure | a | b | ours: medians | p | | authors: medians | agree |",
             "| --- | --- | --- | --- | ---: | --- | --- | --- |"]
    from .figures import FIG5_MEASURES
    stated = {("object", "H-P-AMB", "H-RMB"), ("object", "H-RMB", "H-P-AMB"),
              ("stick_2", "H-P-AMB-CTC", "H-P-AMB"), ("stick_2", "H-P-AMB", "H-P-AMB-CTC")}
    conds = report["conditions"]

    def order(x, y):
        return ">" if x > y else "<" if x < y else "="
    for t in report["tests"]:
        if t["measure"] in FIG5_MEASURES and ((t["a"], t["b"]) in pairs or (t["b"], t["a"]) in pairs):
            m, a, b = t["measure"], t["a"], t["b"]
            ours = [conds[x]["exploration"][m]["median"] for x in (a, b)]
            pa, pb = (fig5.get(m, {}).get(conds[x]["condition"]) for x in (a, b))
            theirs = agree = "-"
            if pa and pb:
                theirs = f"{_fmt(pa['median'])} {order(pa['median'], pb['median'])} {_fmt(pb['median'])}"
                theirs += " ‡" if (m, conds[a]["condition"], conds[b]["condition"]) in stated else ""
                agree = "yes" if order(*ours) == order(pa["median"], pb["median"]) else "**no**"
            lines.append(f"| {m} | {a} | {b} | {_fmt(ours[0])} {order(*ours)} {_fmt(ours[1])} | "
                         f"{format_p(t['p'])} | {t['stars'] or 'ns'} | {theirs} | {agree} |")
    return lines + [""]


def _late(report: dict) -> list[str]:
    late = report["published"]["late_pct"]
    lines = ["## Behaviours in the last 20 % of iterations (mean %), ours / paper", "",
             "| condition | hand | stick | object | paper's values from |", "| --- | ---: | ---: | ---: | --- |"]
    for name, c in report["conditions"].items():
        b, pub = c["behaviour_late_pct"], late.get(name)
        cells = [f"{b[k]:.1f} / {pub['pct'][k]:.1f}" if pub else f"{b[k]:.1f} / -" for k in ("hand", "stick", "object")]
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {pub['source'] if pub else '-'} |")
    return lines + [""]


def _all_tests(report: dict) -> list[str]:
    lines = ["## Every Mann-Whitney U test (two-sided)", "",
             "| measure | a | b | U | p | |", "| --- | --- | --- | ---: | ---: | --- |"]
    for t in report["tests"]:
        lines.append(f"| {t['measure']} | {t['a']} | {t['b']} | {t['u']:g} | {t['p']:.3g} | {t['stars']} |")
    return lines + [""]


def _sensitivity(report: dict) -> list[str]:
    from .sensitivity import markdown
    return markdown(report["sensitivity"]) + [""]


def _inputs(report: dict) -> list[str]:
    i, t = report["inputs"], report["timing"]
    beside = i.get("summaries_beside_trial_files", 0)
    parts = [f"{i['trial_files']} from their trial files"]
    if beside:
        parts.append(f"{beside} from the summaries beside their trial files (a summary of the same trial "
                     "stands for its file: the same numbers, without reading the file's arrays)")
    parts.append(f"{i['summaries'] - beside} from summaries alone (no trial file)")
    line = (f"Read {i['trial_files'] + i['summaries']} trial(s): " + ", ".join(parts) + ". "
            f"The trials took {t['wall_time_s'] / 3600:.2f} h of wall time")
    line += (f" and {t['cpu_time_s'] / 3600:.2f} h of CPU time" if t["cpu_time_s"] is not None else "")
    line += f" ({t['trials_timed']} trials timed)."
    return [line, ""]


def _incomplete(report: dict) -> list[str]:
    """First in the report: planned trials it lacks, and files it could not read."""
    lines = []
    missing = report.get("missing") or []
    if missing:
        manifests = sorted({m["manifest"] for m in missing})
        unfinished = any(not m["run_finished"] for m in missing)
        lines += [f"**Incomplete: {len(missing)} trial(s) that the run planned ({', '.join(manifests)}) are "
                  "not in this report**" + (" (the run did not finish: rerun it to resume)" if unfinished else "")
                  + ":", ""]
        lines += [f"- `{m['file']}` ({m['label']}, seed {m['seed']}): {m['status']}" for m in missing] + [""]
    if report.get("skipped"):
        lines += [f"**{len(report['skipped'])} file(s) skipped** (unreadable, incomplete, too short or repeated):", ""]
        lines += [f"- {s}" for s in report["skipped"]] + [""]
    return lines


def _rows(report: dict) -> list[str]:
    """What each row pools: one configuration (world, iterations and every condition
    field), whatever labels its trials carry."""
    lines = ["## Rows", "",
             "Each row is one configuration: the trials' world and length (the same for the whole report) and "
             "every field of the condition, as each trial recorded it. A row named `X+key=value` is condition "
             "X with those fields changed from its defaults; trials of different configurations are never "
             "pooled, whatever their labels.", "",
             "| row | condition | changes | labels | trials | seeds |", "| --- | --- | --- | --- | ---: | --- |"]
    for name, c in report["conditions"].items():
        changes = ", ".join(f"{k}={v}" for k, v in c.get("changes", {}).items()) or "none"
        lines.append(f"| {name} | {c['condition']} | {changes} | {', '.join(c.get('labels', []))} "
                     f"| {c['trials']} | {format_seeds(c['seeds'])} |")
    return lines + [""]


def render_markdown(report: dict) -> str:
    from .figures import fig5_pairs
    conds = report["conditions"]
    lines = [
        "# HACOB reproduction report", "",
        f"Run directory: `{report['run_dir']}`; world `{report['world']}` (DMP set "
        f"`{report.get('dmp') or 'not recorded'}`); "
        f"{report['iterations']} iterations after a {report['bootstrap']}-iteration bootstrap per trial; "
        f"{sum(c['trials'] for c in conds.values())} trials.", "",
    ]
    lines += _incomplete(report) + _inputs(report) + _rows(report)
    lines += _findings(report) + _table1(report) + _exploration(report)
    lines += _fig5_tests(report, fig5_pairs(list(conds))) + _late(report)
    if report.get("sensitivity"):
        lines += _sensitivity(report)
    lines += _all_tests(report)
    lines += ["## Overlapping-waves rule", "", report["waves_rule"], "",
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
    return "\n".join(lines)
