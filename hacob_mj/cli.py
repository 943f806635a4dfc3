"""The ``hacob-mj`` command. Each sub-command lives in ``hacob_mj.commands.<name>`` and
defines ``add_parser(subparsers)`` (which sets ``func``); this module only dispatches, so
sub-commands are added without touching the others.

Exit codes: 0 success; 1 a suite with failed trials, or a report that lacks planned
trials (analyze); 2 bad input (arguments, names, files, suites, output paths, an existing
file without --overwrite, a trial too big for memory: the message names the problem);
3 no off-screen rendering back end (render); 4 a file-system error (disk full,
permissions); 5 an unstable simulation (``SimulationError``); 130 a suite run interrupted
(run).
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from hacob_mj.threads import THREAD_VARS  # noqa: E402 (no numpy import there)

# One BLAS thread (multi-threaded BLAS on small products was measured 10-20x slower on a
# busy machine); it must be set before numpy is first imported, hence here. A value the
# user set is kept.
for _var in THREAD_VARS:
    os.environ.setdefault(_var, "1")

COMMANDS = ("list", "trial", "run", "summarize", "analyze", "compare", "fidelity", "render", "bench")
EXIT_BAD_INPUT, EXIT_OS_ERROR, EXIT_SIMULATION = 2, 4, 5


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hacob-mj",
        description="HACOB (Forestier & Oudeyer, CogSci 2016) in MuJoCo: curiosity-driven tool use.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"hacob_mj.commands.{name}").add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)

    def error(msg, code: int) -> int:
        print(f"hacob-mj {args.command}: error: {msg}", file=sys.stderr)
        return code

    try:
        return int(args.func(args) or 0)
    except (ValueError, KeyError, FileNotFoundError) as err:
        return error(err.args[0] if isinstance(err, KeyError) and err.args else err, EXIT_BAD_INPUT)
    except OSError as err:
        where = f": {err.filename}" if err.filename else ""
        return error(f"{err.strerror or err}{where}", EXIT_OS_ERROR)
    except RuntimeError as err:
        from .envs.base import SimulationError
        if not isinstance(err, SimulationError):
            raise
        return error(f"the simulation is unstable: {err}", EXIT_SIMULATION)


if __name__ == "__main__":
    sys.exit(main())
