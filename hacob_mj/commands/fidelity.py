"""``hacob-mj fidelity RUN_DIR [--out DIR]``: our mean behaviour curves and module
interests beside the authors' own trials (fidelity.md, fidelity.json, two figures).

One row per configuration, named as ``hacob-mj analyze`` names them. Where no trial has
anything to compare (all shorter than the first window, or of conditions the authors did
not publish), nothing is written and the exit code is 2. An earlier comparison in DIR is
replaced; any other file of the same name is refused unless ``--overwrite``."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("fidelity", help="compare the trials under a run directory with the authors' own data",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR", help="directory searched recursively for trial-*.npz or their summaries")
    p.add_argument("--out", metavar="DIR", help="where to write fidelity.md/.json and figures (default: RUN_DIR)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace files in DIR named as the comparison's that an earlier comparison there did not "
                        "write (default: refuse)")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..analysis.fidelity import fidelity, markdown
    result = fidelity(args.run_dir, args.out, overwrite=args.overwrite)
    print(markdown(result), end="")
    print(f"wrote {Path(args.out or args.run_dir) / 'fidelity.md'} and fidelity.json, figures")
    return 0
