"""``hacob-mj summarize RUN_DIR [RUN_DIR ...] [--out DIR]``: the compact summary of every trial
file under RUN_DIR (``trial-<seed>.summary.npz``, tens of kB: what a study commits and the
report reads), beside the trial files or into DIR with the same layout. Rerunning it does
nothing new.

``--whole-seeds --pending P``: into DIR only the seeds every condition has finished (what a
study commits), the others into P until they are whole."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("summarize", help="write the compact summaries of the trial files under a folder",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR", nargs="+",
                   help="folder searched recursively for trial-*.npz (several: one study's slices, --out needed)")
    p.add_argument("--out", metavar="DIR",
                   help="where the summaries go, as RUN_DIR's layout (default: beside the trial files)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace summaries in DIR that belong to other trials (another world, other iterations)")
    p.add_argument("--whole-seeds", action="store_true",
                   help="into DIR only the seeds that every condition (a folder of RUN_DIR or DIR) has finished")
    p.add_argument("--pending", metavar="P",
                   help="with --whole-seeds: where the other seeds' summaries wait; they move into DIR once whole")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..summarize_folder import summarize
    result = summarize(args.run_dir, args.out, overwrite=args.overwrite, progress=not args.no_progress,
                       whole_seeds=args.whole_seeds, pending=args.pending)
    out = Path(args.out or args.run_dir[0])

    def there(paths):                    # those in --pending are counted apart
        return sum(1 for p in paths if not (args.pending and p.is_relative_to(args.pending)))
    print(f"{there(result.written)} summaries written from trial files, {there(result.copied)} copied, "
          f"{there(result.kept)} already up to date, in {out}")
    if result.promoted:
        print(f"{len(result.promoted)} of them moved from {args.pending}, their seeds now whole")
    if result.held:
        new = len(result.written) + len(result.copied) - there(result.written) - there(result.copied)
        where = (f"their summaries in {args.pending} ({new} new)" if args.pending
                 else "not written (no --pending)")
        print(f"seeds not yet whole, {where}: " + "; ".join(
            f"{seed} (finished: {', '.join(labels)})" for seed, labels in result.held.items()))
    for folder in result.empty:
        print(f"no trial files or summaries under {folder}: nothing from it")
    for bad in result.bad:
        print(f"skipped: {bad}")
    return 1 if result.bad else 0
