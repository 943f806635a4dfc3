"""``hacob-mj analyze RUN_DIR [--out DIR]``: the paper's measures, tests and figures for
every trial under RUN_DIR, from its trial file or its summary (report.md, report.json,
fig*.png/pdf), with the sensitivity suites' table and figure given ``--sensitivity``.

One row per configuration: trials are grouped by the configuration they recorded, not by
their labels, and a variant is named after what it changes (``H-P-AMB+k=5``). Planned
trials that a run's manifest lists and the folder lacks are named at the top of the report,
and the exit code is then 1. An earlier report in DIR is replaced; any other file the
report would replace is refused unless ``--overwrite``."""
from __future__ import annotations

import sys


def add_parser(sub) -> None:
    p = sub.add_parser("analyze", help="measures, statistics and figures of the trials under a run directory",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR",
                   help="directory searched recursively for trial-*.npz and their summaries (trial-*.summary.npz)")
    p.add_argument("--out", metavar="DIR", help="where to write the report and figures (default: RUN_DIR)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace files in DIR named as the report's (report.md, report.json, figures) that an "
                        "earlier report there did not write (default: refuse)")
    p.add_argument("--skip-bad", action="store_true",
                   help="analyse the readable trials and list unreadable or incomplete ones in the report "
                        "(default: refuse, naming them)")
    p.add_argument("--sensitivity", metavar="DIR", nargs="+",
                   help="the sensitivity suites' trials or summaries (tasks/sensitivity*.toml), one folder or "
                        "several (their union): adds their table and figure")
    p.add_argument("--no-figures", action="store_true",
                   help="write report.md and report.json without drawing the figures (most of a report's time)")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..analysis.report import analyze
    from ..run_folder import REPORT_JSON, REPORT_MD

    if args.out and Path(args.out).exists() and not Path(args.out).is_dir():
        raise ValueError(f"--out {args.out} is a file; the report goes into a folder")
    report = analyze(args.run_dir, args.out, skip_bad=args.skip_bad, sensitivity=args.sensitivity,
                     overwrite=args.overwrite, figures=not args.no_figures)
    out = Path(args.out or args.run_dir)
    width = max(14, *(len(name) for name in report["conditions"]))
    print(f"{'row':<{width}} {'trials':>6} {'waves':>6} {'abrupt':>7}  late hand/stick/object %")
    for name, c in report["conditions"].items():
        late = c["behaviour_late_pct"]
        print(f"{name:<{width}} {c['trials']:>6} {c['waves_valid']:>6} {c['abrupt_changes_median']:>7g}  "
              f"{late['hand']:.1f}/{late['stick']:.1f}/{late['object']:.1f}")
    for f in report["findings"]:
        print(f"{f['finding']}: {f['verdict']}")
    for bad in report.get("skipped", []):
        print(f"skipped: {bad}")
    print(f"wrote {out / REPORT_MD}, {out / REPORT_JSON} and "
          f"{sum(len(v) for v in report['figures'].values())} figure files")
    missing = report.get("missing", [])
    if missing:
        print(f"incomplete: {len(missing)} planned trial(s) are not in the report (listed at its top):", file=sys.stderr)
        for m in missing:
            print(f"  missing: {m['file']} ({m['status']})", file=sys.stderr)
        return 1
    return 0
