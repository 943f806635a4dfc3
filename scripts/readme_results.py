"""Rewrite the numbers of README.md's "Results" section from the two studies' reports.

    .venv/bin/python scripts/readme_results.py          # after `hacob-mj analyze` of both studies

Everything between ``<!-- results:begin -->`` and ``<!-- results:end -->`` in README.md is
regenerated from ``results/cogsci2016/report/report.json`` (kinematic) and
``results/cogsci2016-mujoco/report/report.json`` (MuJoCo): the trial counts, the
verdicts on the paper's findings, the object-cell medians and Table 1. Nothing is typed
by hand, so the README cannot drift from the reports.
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
           "MuJoCo": ROOT / "results/cogsci2016-mujoco/report/report.json"}


def seeds_text(report: dict) -> str:
    """'seeds 0-49: 300 trials' (or the per-condition range when they differ)."""
    conds = report["conditions"]
    counts = {c: v["trials"] for c, v in conds.items()}
    total = sum(counts.values())
    lo = min(min(v["seeds"]) for v in conds.values())
    hi = [max(v["seeds"]) for v in conds.values()]
    span = f"seeds {lo}-{max(hi)}"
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
    kin, mj = reports["kinematic"], reports["MuJoCo"]
    lines = [f"**So far:** the kinematic study has {seeds_text(kin)}; the MuJoCo study has "
             f"{seeds_text(mj)}. The plan to grow both to the paper's 100 per condition is in "
             "[`results/README.md`](results/README.md).", ""]
    lines.append("![headline](results/cogsci2016/report/fig_headline.png)")
    lines.append("")
    lines.append("- Reports: [kinematic world](results/cogsci2016/report/report.md),")
    lines.append("  [MuJoCo world](results/cogsci2016-mujoco/report/report.md), and the two")
    lines.append("  [side by side](results/compare/compare.md).")
    for name, report in reports.items():
        verdicts = "; ".join(f"{f['finding']}: **{f['verdict']}**" for f in report["findings"])
        fewest = min(v["trials"] for v in report["conditions"].values())
        caveat = f" (only {fewest} trial(s) in some condition: too few to judge)" if fewest < 5 else ""
        lines.append(f"- The report's verdicts on the paper's findings, {name} world{caveat}: {verdicts}.")
    obj = next(f for f in kin["findings"] if f["finding"] == "object exploration ordering")
    pairs = ", ".join(f"{c} {obj['ours'][c]:.0f} / {obj['paper'][c]}"
                      for c in sorted(obj["ours"], key=lambda c: -obj["ours"][c]))
    lines.append(f"- Object cells, kinematic median against the paper's: {pairs}.")
    lines += ["", "Table 1, ours beside the paper's. The waves rule's measured bias is printed beside each",
              "count in the reports.", "",
              "| condition | trials meeting the criteria: paper (of 100) | kinematic | MuJoCo "
              "| median abrupt changes: paper | kinematic | MuJoCo |",
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for c in PAPER_ORDER:
        t = TABLE1[c]
        lines.append(f"| {c} | {t['waves_valid']} | {cell(kin, c, 'waves')} | {cell(mj, c, 'waves')} "
                     f"| {t['abrupt_changes_median']} | {cell(kin, c, 'abrupt')} | {cell(mj, c, 'abrupt')} |")
    return "\n".join(lines)


def main() -> int:
    missing = [str(p) for p in STUDIES.values() if not p.is_file()]
    if missing:
        print(f"no report at {', '.join(missing)}: run `hacob-mj analyze` on the study first", file=sys.stderr)
        return 2
    reports = {name: json.loads(path.read_text()) for name, path in STUDIES.items()}
    readme = ROOT / "README.md"
    text = readme.read_text()
    if BEGIN not in text or END not in text:
        print(f"README.md has no {BEGIN} ... {END} block", file=sys.stderr)
        return 2
    new = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: f"{BEGIN}\n{block(reports)}\n{END}",
                 text, count=1, flags=re.S)
    readme.write_text(new)
    print("README.md: Results block rewritten from", ", ".join(str(p.relative_to(ROOT)) for p in STUDIES.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
