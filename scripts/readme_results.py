"""Rewrite the numbers of README.md's "Results" section from the studies' reports.

    .venv/bin/python scripts/readme_results.py          # after `hacob-mj analyze` of the studies

Everything between ``<!-- results:begin -->`` and ``<!-- results:end -->`` in README.md is
regenerated from ``results/cogsci2016/report/report.json`` (kinematic),
``results/cogsci2016-mujoco/report/report.json`` (MuJoCo, once it has trials on the default
DMP) and ``results/pydmps2014/cogsci2016/report/report.json`` (the superseded study): the
trial counts, the verdicts on the paper's findings, Fig. 5's medians beside the authors'
and Table 1. Nothing is typed by hand, so the README cannot drift from the reports.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hacob_mj.analysis.published import PAPER_ORDER, TABLE1  # noqa: E402

BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
STUDIES = {"kinematic": ROOT / "results/cogsci2016/report/report.json",
           "MuJoCo": ROOT / "results/cogsci2016-mujoco/report/report.json",
           "kinematic, pydmps2014 (superseded)": ROOT / "results/pydmps2014/cogsci2016/report/report.json"}
REQUIRED = ("kinematic", "kinematic, pydmps2014 (superseded)")   # the MuJoCo study may not have started
FIG5_ROWS = ("hand", "stick_1", "stick_2", "object", "box_authors")


def seeds_text(report: dict) -> str:
    """'seeds 0-49: 300 trials' (or the per-condition range when they differ)."""
    conds = report["conditions"]
    counts = {c: v["trials"] for c, v in conds.items()}
    total = sum(counts.values())
    lo = min(min(v["seeds"]) for v in conds.values())
    hi = [max(v["seeds"]) for v in conds.values()]
    span = f"seeds {lo}-{max(hi)}" if max(hi) > lo else f"seed {lo}"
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


def block(reports: dict[str, dict]) -> str:
    kin = reports["kinematic"]
    old = reports["kinematic, pydmps2014 (superseded)"]
    mj = reports.get("MuJoCo")
    lines = [f"**So far**, on the default (forestier2017) DMP: the kinematic study has {seeds_text(kin)}; "
             + (f"the MuJoCo study has {seeds_text(mj)}. " if mj else "the MuJoCo study has not started. ")
             + f"The superseded pydmps2014 kinematic study ({seeds_text(old)}) is in "
             "[`results/pydmps2014/`](results/pydmps2014/README.md). The plan to grow the studies to the "
             "paper's 100 per condition is in [`results/README.md`](results/README.md).", ""]
    lines.append("![headline](results/cogsci2016/report/fig_headline.png)")
    lines.append("")
    lines.append("- Reports: [kinematic world](results/cogsci2016/report/report.md)"
                 + (", [MuJoCo world](results/cogsci2016-mujoco/report/report.md), the two "
                    "[side by side](results/compare/compare.md)" if mj else "")
                 + ", [pydmps2014 kinematic world](results/pydmps2014/cogsci2016/report/report.md).")
    for name, report in reports.items():
        if report is None:
            continue
        verdicts = "; ".join(f"{f['finding']}: **{f['verdict']}**" for f in report["findings"])
        fewest = min(v["trials"] for v in report["conditions"].values())
        caveat = f" (only {fewest} trial(s) in some condition: too few to judge)" if fewest < 5 else ""
        lines.append(f"- The report's verdicts on the paper's findings, {name} world{caveat}: {verdicts}.")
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
    text = readme.read_text()
    if BEGIN not in text or END not in text:
        print(f"README.md has no {BEGIN} ... {END} block", file=sys.stderr)
        return 2
    new = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: f"{BEGIN}\n{block(reports)}\n{END}",
                 text, count=1, flags=re.S)
    readme.write_text(new)
    print("README.md: Results block rewritten from",
          ", ".join(str(STUDIES[n].relative_to(ROOT)) for n, r in reports.items() if r is not None))
    return 0


if __name__ == "__main__":
    sys.exit(main())
