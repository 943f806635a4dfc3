"""``hacob-mj compare A B --out DIR``: two studies' reports side by side (say the kinematic
world and MuJoCo), with tests between them (compare.md, compare.json)."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("compare", help="two reports side by side (e.g. the kinematic and MuJoCo studies)",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("a", metavar="A", help="a report folder (or its report.json), hacob-mj analyze's output")
    p.add_argument("b", metavar="B", help="the other report folder (or report.json)")
    p.add_argument("--out", metavar="DIR", required=True, help="where compare.md and compare.json go")
    p.add_argument("--overwrite", action="store_true",
                   help="replace a compare.md or compare.json in DIR that an earlier comparison did not write "
                        "(default: refuse; an earlier comparison's are replaced)")
    p.set_defaults(func=main)


def main(args) -> int:
    from pathlib import Path

    from ..analysis.compare import markdown, write
    result = write(args.a, args.b, args.out, overwrite=args.overwrite)
    print(markdown(result), end="")
    print(f"wrote {Path(args.out) / 'compare.md'} and compare.json")
    return 0
