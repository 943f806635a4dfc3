"""Rewrite the numbers of README.md's "Results" section from the studies' reports.

    .venv/bin/python scripts/readme_results.py          # after `hacob-mj analyze` of the studies

Everything between ``<!-- results:begin -->`` and ``<!-- results:end -->`` in README.md is
regenerated from ``results/cogsci2016/report/report.json`` (kinematic),
``results/cogsci2016-mujoco/report/report.json`` (MuJoCo, once it has trials on the default
DMP), ``results/cogsci2016-fast/report/report.json`` (MuJoCo on ``planar_tools_fast``, once
it has trials) and ``results/pydmps2014/cogsci2016/report/report.json`` (the superseded study): the
trial counts, the verdicts on the paper's findings, Fig. 5's medians beside the authors'
and Table 1. The block between ``<!-- contact:begin -->`` and ``<!-- contact:end -->``, the
answer so far to the contact question, is regenerated from the contact study's report and
its comparison with the magnet world (``results/contact/report/report.json``,
``results/compare-contact/compare.json``) once they exist. Nothing is typed by hand, so the
README cannot drift from the reports.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hacob_mj.analysis.published import PAPER_ORDER, TABLE1  # noqa: E402
from hacob_mj.analysis.stats import format_p  # noqa: E402
from hacob_mj.seeds import format_seeds  # noqa: E402

BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
COMPARE = ROOT / "results/compare/compare.json"
COMPARE_FAST = ROOT / "results/compare-fast/compare.json"
FAST = "MuJoCo (fast)"
STUDIES = {"kinematic": ROOT / "results/cogsci2016/report/report.json",
           "MuJoCo": ROOT / "results/cogsci2016-mujoco/report/report.json",
           FAST: ROOT / "results/cogsci2016-fast/report/report.json",
           "kinematic, pydmps2014 (superseded)": ROOT / "results/pydmps2014/cogsci2016/report/report.json"}
REQUIRED = ("kinematic", "kinematic, pydmps2014 (superseded)")   # the MuJoCo studies may not have started
CONTACT = ROOT / "results/contact/report/report.json"
CONTACT_COMPARE = ROOT / "results/compare-contact/compare.json"
CONTACT_BEGIN, CONTACT_END = "<!-- contact:begin -->", "<!-- contact:end -->"
TOO_FEW = 5           # fewer trials than this in some condition: the block says they judge nothing yet
FIG5_ROWS = ("hand", "stick_1", "stick_2", "object", "box_authors")


def seeds_text(report: dict) -> str:
    """'seeds 0-49: 300 trials of 100 000 iterations, 50 per condition'; a set with gaps (two
    slices run side by side) as its ranges, 'seeds 0-8, 19'."""
    conds = report["conditions"]
    counts = {c: v["trials"] for c, v in conds.items()}
    total = sum(counts.values())
    seeds = sorted({s for v in conds.values() for s in v["seeds"]})
    span = f"seeds {format_seeds(seeds)}" if len(seeds) > 1 else f"seed {seeds[0]}"
    per = min(counts.values()), max(counts.values())
    per_text = f"{per[0]} per condition" if per[0] == per[1] else f"{per[0]}-{per[1]} per condition"
    return f"{span}: {total} trials of 100 000 iterations, {per_text}"


def cell(report: dict, condition: str, key: str) -> str:
    c = report["conditions"].get(condition)
    if c is None:
        return "-"
    if key == "waves":
        return f"{c['waves_valid']} of {c['trials']} ({c['waves_valid_pct']:.0f} %)"
    return f"{c['abrupt_changes_median']:g}"


def _differences(comparison: dict, a: str, b: str) -> str:
    """The differences of a ``hacob-mj compare`` that survive Holm's correction, in words."""
    found = comparison["significant_after_holm"]
    head = f"the differences that survive Holm's correction over its {comparison['tests']} tests: "
    if not found:
        return head + "none"
    return head + "; ".join(
        f"{f['condition']} {f['measure']} ("
        + (f"{f['a_median']:g} {a}, {f['b_median']:g} {b}" if "a_median" in f
           else f"{f['a_pct']:.0f} % {a}, {f['b_pct']:.0f} % {b}")
        + f", p {format_p(f['p_holm'])} after correction)" for f in found)


def block(reports: dict[str, dict], comparison: dict | None = None, comparison_fast: dict | None = None) -> str:
    kin = reports["kinematic"]
    old = reports["kinematic, pydmps2014 (superseded)"]
    mj = reports.get("MuJoCo")
    fast = reports.get(FAST)
    lines = [f"**So far**, on the default (forestier2017) DMP: the kinematic study has {seeds_text(kin)}; "
             + (f"the MuJoCo study has {seeds_text(mj)}" if mj else "the MuJoCo study has not started")
             + (f"; the MuJoCo study on `planar_tools_fast` has {seeds_text(fast)}. " if fast else ". ")
             + f"The superseded pydmps2014 kinematic study ({seeds_text(old)}) is in "
             "[`results/pydmps2014/`](results/pydmps2014/README.md). The plan to grow the studies to the "
             "paper's 100 per condition is in [`results/README.md`](results/README.md).", ""]
    lines.append("![headline](results/cogsci2016/report/fig_headline.png)")
    lines.append("")
    lines.append("- Reports: [kinematic world](results/cogsci2016/report/report.md)"
                 + (", [MuJoCo world](results/cogsci2016-mujoco/report/report.md), the two "
                    "[side by side](results/compare/compare.md)" if mj else "")
                 + (", [MuJoCo world, `planar_tools_fast`](results/cogsci2016-fast/report/report.md), beside the "
                    "kinematic world's [side by side](results/compare-fast/compare.md)" if fast else "")
                 + ", [pydmps2014 kinematic world](results/pydmps2014/cogsci2016/report/report.md).")
    for name, report in reports.items():
        if report is None:
            continue
        fewest = min(v["trials"] for v in report["conditions"].values())
        caveat = f" (only {fewest} trial(s) in some condition: too few to judge)" if fewest < TOO_FEW else ""
        lines.append(f"- The report's verdicts on the paper's findings, {name} world{caveat}: {_verdicts(report)}.")
    if mj and comparison:
        lines.append(f"- Kinematic against MuJoCo ([`results/compare/`](results/compare/compare.md)): "
                     f"{_differences(comparison, 'kinematic', 'MuJoCo')}.")
    if fast and comparison_fast:
        lines.append(f"- Kinematic against `planar_tools_fast` ([`results/compare-fast/`](results/compare-fast/compare.md)): "
                     f"{_differences(comparison_fast, 'kinematic', 'fast')}.")
    fig5 = kin["published"]["fig5"]
    lines += ["", "Fig. 5 at 100 000 iterations, medians: ours (kinematic, forestier2017) / the authors' "
              "(exact, 100 trials) / ours on pydmps2014. Bold: our median outside the authors' quartiles.", "",
              "| condition | " + " | ".join(m.replace("_", " ").replace("box authors", "boxes") for m in FIG5_ROWS) + " |",
              "| --- |" + " ---: |" * len(FIG5_ROWS)]
    for c in PAPER_ORDER:
        if c not in kin["conditions"]:
            continue
        cells = []
        for m in FIG5_ROWS:
            ours = kin["conditions"][c]["exploration"][m]["median"]
            out = kin["conditions"][c].get("exploration_vs_paper", {}).get(m, {}).get("median_outside_paper_quartiles")
            was = old["conditions"].get(c, {}).get("exploration", {}).get(m, {}).get("median")
            mine = f"**{ours:g}**" if out else f"{ours:g}"
            cells.append(f"{mine} / {fig5[m][c]['median']:g} / {was:g}" if was is not None else f"{mine} / {fig5[m][c]['median']:g}")
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    cols = [(n, r) for n, r in reports.items() if r is not None]
    lines += ["", "Table 1, ours beside the paper's. The waves rule's measured bias is printed beside each",
              "count in the reports.", "",
              "| condition | trials meeting the criteria: paper (of 100) | " + " | ".join(n for n, _ in cols)
              + " | median abrupt changes: paper | " + " | ".join(n for n, _ in cols) + " |",
              "| --- |" + " ---: |" * (2 + 2 * len(cols))]
    for c in PAPER_ORDER:
        t = TABLE1[c]
        lines.append(f"| {c} | {t['waves_valid']} | " + " | ".join(cell(r, c, 'waves') for _, r in cols)
                     + f" | {t['abrupt_changes_median']} | " + " | ".join(cell(r, c, 'abrupt') for _, r in cols) + " |")
    return "\n".join(lines)


def _verdicts(report: dict) -> str:
    return "; ".join(f"{f['finding']}: **{f['verdict']}**" for f in report["findings"])


def contact_block(contact: dict, magnets: dict, comparison: dict) -> str:
    """The contact study beside the magnet world's MuJoCo study and the paper: the report's
    verdicts on the paper's three findings, the numbers behind them per condition, and the
    differences between the two worlds that survive Holm's correction."""
    fewest = min(v["trials"] for v in contact["conditions"].values())
    caveat = (f" With {fewest} trial(s) in some condition, that judges nothing yet: the verdicts below "
              "are where the numbers stand, not findings." if fewest < TOO_FEW else "")
    lines = [f"**The answer so far** (generated from the reports): the contact study has {seeds_text(contact)}; "
             f"the magnet world's MuJoCo study beside it has {seeds_text(magnets)}.{caveat}", "",
             f"- The paper's findings with contact: {_verdicts(contact)} (with magnets: {_verdicts(magnets)}).",
             f"- Magnets against contact ([`results/compare-contact/`](results/compare-contact/compare.md)): "
             f"{_differences(comparison, 'with magnets', 'with contact')}.",
             "", "Per condition, paper / magnets / contact: the median object cells (Fig. 5), the mean share of "
             "'object' in the last 20 % of iterations (the paper's from the authors' exact curves), the share of "
             "trials meeting the waves criteria (Table 1) and the median abrupt changes.", "",
             "| condition | object cells | late 'object' % | waves criteria met % | abrupt changes |",
             "| --- | ---: | ---: | ---: | ---: |"]
    pub = contact["published"]
    for c in PAPER_ORDER:
        if c not in contact["conditions"] or c not in magnets["conditions"]:
            continue
        m, k = magnets["conditions"][c], contact["conditions"][c]
        late_paper = pub["late_pct"].get(c, {}).get("pct", {}).get("object")
        cells = [f"{pub['fig5']['object'][c]['median']:g} / {m['exploration']['object']['median']:g} / "
                 f"{k['exploration']['object']['median']:g}",
                 (f"{late_paper:.1f}" if late_paper is not None else "-")
                 + f" / {m['behaviour_late_pct']['object']:.1f} / {k['behaviour_late_pct']['object']:.1f}",
                 f"{TABLE1[c]['waves_valid']} / {m['waves_valid_pct']:.0f} / {k['waves_valid_pct']:.0f}",
                 f"{TABLE1[c]['abrupt_changes_median']} / {m['abrupt_changes_median']:g} / "
                 f"{k['abrupt_changes_median']:g}"]
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def load_comparison(path: Path = COMPARE) -> dict | None:
    """The kinematic-against-MuJoCo comparison at ``path`` (``COMPARE``, ``COMPARE_FAST``),
    once there is one."""
    return json.loads(path.read_text()) if path.is_file() else None


def load_contact() -> tuple[dict, dict] | None:
    """The contact study's report and its comparison, or None before the study has both."""
    if not (CONTACT.is_file() and CONTACT_COMPARE.is_file()):
        return None
    return json.loads(CONTACT.read_text()), json.loads(CONTACT_COMPARE.read_text())


def rewrite(text: str, begin: str, end: str, body: str) -> str:
    if begin not in text or end not in text:
        raise ValueError(f"README.md has no {begin} ... {end} block")
    return re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{body}\n{end}",
                  text, count=1, flags=re.S)


def load_reports() -> dict[str, dict | None]:
    """The studies' report.json files (None for an optional one not there yet)."""
    missing = [str(STUDIES[n]) for n in REQUIRED if not STUDIES[n].is_file()]
    if missing:
        raise FileNotFoundError(f"no report at {', '.join(missing)}: run `hacob-mj analyze` on the study first")
    return {n: json.loads(p.read_text()) if p.is_file() else None for n, p in STUDIES.items()}


def main() -> int:
    try:
        reports = load_reports()
    except FileNotFoundError as err:
        print(err, file=sys.stderr)
        return 2
    readme = ROOT / "README.md"
    contact = load_contact()
    try:
        text = rewrite(readme.read_text(), BEGIN, END, block(reports, load_comparison(), load_comparison(COMPARE_FAST)))
        if contact is not None and reports["MuJoCo"] is not None:
            text = rewrite(text, CONTACT_BEGIN, CONTACT_END, contact_block(contact[0], reports["MuJoCo"], contact[1]))
    except ValueError as err:
        print(err, file=sys.stderr)
        return 2
    readme.write_text(text)
    print("README.md: Results block rewritten from",
          ", ".join(str(STUDIES[n].relative_to(ROOT)) for n, r in reports.items() if r is not None)
          + (f"; contact block from {CONTACT.relative_to(ROOT)}, {CONTACT_COMPARE.relative_to(ROOT)}" if contact else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
