"""``hacob-mj fidelity RUN_DIR [--out DIR]``: our mean behaviour curves and module
interests beside the authors' own trials (fidelity.md, fidelity.json, two figures)."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("fidelity", help="compare the trials under a run directory with the authors' own data")
    p.add_argument("run_dir", metavar="RUN_DIR", help="directory searched recursively for trial-*.npz or their summaries")
    p.add_argument("--out", metavar="DIR", help="where to write fidelity.md/.json and figures (default: RUN_DIR)")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..analysis.fidelity import fidelity, markdown
    result = fidelity(args.run_dir, args.out)
    print(markdown(result), end="")
    print(f"wrote {Path(args.out or args.run_dir) / 'fidelity.md'} and fidelity.json, figures")
    return 0
