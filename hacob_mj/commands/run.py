"""``hacob-mj run SUITE``: every (condition, seed) trial of a suite, in parallel, resumable,
then the suite's report (``hacob-mj analyze``).

Rerunning the same command skips the trials already complete and reruns the missing or
broken ones; the results are the same bytes whether the suite ran in one go or in pieces
(``--seeds`` slices, into one folder or several), with any number of workers. Each trial
file gets its summary beside it (``trial-<seed>.summary.npz``), what a study commits.
"""
from __future__ import annotations

import sys
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="run a suite's trials in parallel (resumable), then its report",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("suite", metavar="SUITE",
                   help="a suite name (see `hacob-mj list`) or the path of a suite .toml file")
    p.add_argument("--trials", type=int, metavar="N",
                   help="trials per condition instead of the suite's (seeds 0..N-1)")
    p.add_argument("--seeds", metavar="SEEDS",
                   help="run only these of the suite's seeds, a slice: 10-19, 0,5,7 or 0-9,20-29 (after --trials)")
    p.add_argument("--iterations", type=int, metavar="N", help="iterations per trial instead of the suite's")
    p.add_argument("--workers", type=int, metavar="N",
                   help="parallel trials (default: every core here; with Ray: as many as the cluster takes)")
    p.add_argument("--out", metavar="DIR", help="output folder (default: runs/SUITE)")
    p.add_argument("--executor", choices=("process", "ray"), default="process",
                   help="local worker processes (default) or Ray tasks")
    p.add_argument("--address", metavar="ADDR",
                   help="with --executor ray: the cluster to join ('auto', or host:port); default: a local Ray")
    p.add_argument("--overwrite", action="store_true",
                   help="replace complete trial files that belong to another plan (other iterations, parameters), "
                        "and files named as the report's that an earlier report did not write")
    p.add_argument("--skip-summarized", action="append", default=[], metavar="DIR",
                   help="a folder of summaries in a run folder's layout (a study's summaries/ or pending/; "
                        "repeatable): the planned trials whose summaries it holds are not run again (a study "
                        "commits summaries, not trial files); needs --no-report")
    p.add_argument("--no-report", action="store_true", help="do not write the report at the end")
    p.add_argument("--no-figures", action="store_true",
                   help="the report's tables without its figures (most of a report's time), as analyze --no-figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def _report(out: Path, files: list[Path], overwrite: bool, figures: bool) -> int:
    """The report of this suite's trials (not of other files the folder may hold)."""
    from ..analysis.report import analyze
    try:
        analyze(out, files=[f for f in files if f.exists()], overwrite=overwrite, figures=figures)
    except (ValueError, KeyError, FileNotFoundError) as err:
        print(f"report: error: {err}", file=sys.stderr)
        return 1
    from ..run_folder import REPORT_MD
    print(f"report: {out / REPORT_MD}")
    return 0


def main(args) -> int:
    from ..experiment.pool import available_cores
    from ..experiment.suite import run_suite
    from ..experiment.suite_file import load_suite
    from ..seeds import format_seeds, parse_seeds

    if args.address and args.executor != "ray":
        raise ValueError("--address is for --executor ray")
    if args.no_figures and args.no_report:
        raise ValueError("--no-figures is for the report, and --no-report asks for none")
    if args.skip_summarized and not args.no_report:
        raise ValueError("--skip-summarized needs --no-report: the run's report reads the trial files here, and "
                         "the trials skipped for their summaries have none; report the study from its summaries "
                         "(hacob-mj summarize, then hacob-mj analyze)")
    seeds = parse_seeds(args.seeds) if args.seeds is not None else None   # before the suite: a typo first
    suite = load_suite(args.suite)
    if args.trials is not None:
        suite = suite.with_trials(args.trials)
    if seeds is not None:
        suite = suite.with_seeds(seeds)
    if args.iterations is not None:
        suite = suite.with_iterations(args.iterations)
    out = Path(args.out) if args.out else Path("runs") / suite.name
    if not args.no_report:        # the report comes last: its folder is checked first
        from ..analysis.report import REPORT_FILES, owned
        from ..fileio import check_folder, check_replaceable
        check_folder(out, "--out")
        check_replaceable(out, REPORT_FILES, owned(out), "--out (the report)", args.overwrite)
    workers = args.workers
    if workers is None and args.executor == "process":
        workers = available_cores()
    where = f"{workers} worker process(es)" if args.executor == "process" else \
        f"Ray ({args.address or 'local'}{f', {workers} at a time' if workers else ''})"
    n = len(suite.conditions) * len(suite.seeds)
    print(f"{suite.name}: {len(suite.conditions)} conditions x {len(suite.seeds)} trials (seeds "
          f"{format_seeds(suite.seeds)}) x {suite.iterations} iterations on {suite.world} = {n} trials -> {out} ({where})",
          file=sys.stderr)
    try:
        outcome = run_suite(suite, out, workers=workers, executor=args.executor,
                            address=args.address, progress=not args.no_progress,
                            overwrite=args.overwrite, summarised_in=args.skip_summarized)
    except KeyboardInterrupt:
        print(f"interrupted: rerun the same command to resume ({out})", file=sys.stderr)
        return 130
    print(f"{outcome.planned} trials: {outcome.done} run, {outcome.reused} already complete, "
          f"{len(outcome.failed)} failed, in {outcome.wall_time_s:.1f} s; manifest {outcome.manifest}",
          file=sys.stderr)
    for task, result in outcome.failed:
        print(f"  failed: {task.relpath}: {result['error']}", file=sys.stderr)
    if outcome.failed:
        print("rerun the same command to retry the failed trials (tracebacks in the manifest)",
              file=sys.stderr)
    status = 0 if outcome.ok else 1
    if not args.no_report and outcome.done + outcome.reused > 0:
        status = max(status, _report(outcome.out_dir, outcome.files, args.overwrite, not args.no_figures))
    return status
