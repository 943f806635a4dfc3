"""``hacob-mj summarize RUN_DIR [--out DIR]``: the compact summary of every trial file under
RUN_DIR (``trial-<seed>.summary.npz``, tens of kB: what a study commits and the report reads),
beside the trial files or into DIR with the same layout. Rerunning it does nothing new."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("summarize", help="write the compact summaries of the trial files under a folder",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR", help="folder searched recursively for trial-*.npz")
    p.add_argument("--out", metavar="DIR",
                   help="where the summaries go, as RUN_DIR's layout (default: beside the trial files)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace summaries in DIR that belong to other trials (another world, other iterations)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..summarize_folder import summarize
    result = summarize(args.run_dir, args.out, overwrite=args.overwrite, progress=not args.no_progress)
    print(f"{len(result.written)} summaries written from trial files, {len(result.copied)} copied, "
          f"{len(result.kept)} already up to date, in {Path(args.out or args.run_dir)}")
    for bad in result.bad:
        print(f"skipped: {bad}")
    return 1 if result.bad else 0
