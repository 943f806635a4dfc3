"""``hacob-mj bench``: speed measurements, one section per part of the project.

Each section is a module ``hacob_mj.bench.<name>`` with ``add_arguments(parser)`` (optional)
and ``run(args) -> dict``; it prints its own lines and returns its figures, which
``--json`` writes to a file. Sections run one after the other on one core (the ``hacob-mj`` entry point sets one BLAS
thread before numpy is imported).
"""
from __future__ import annotations

import importlib
import json

SECTIONS = ("world", "learner", "trial", "render")


def _load(name):
    return importlib.import_module(f"hacob_mj.bench.{name}")


def add_parser(sub) -> None:
    p = sub.add_parser("bench", help="measure speed: worlds, learner, a whole trial")
    p.add_argument("sections", nargs="*", metavar="SECTION", help=f"which to run (default: all of {', '.join(SECTIONS)})")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    for name in SECTIONS:
        module = _load(name)
        if hasattr(module, "add_arguments"):
            module.add_arguments(p)
    p.set_defaults(func=main)


def main(args) -> int:
    unknown = [name for name in args.sections if name not in SECTIONS]
    if unknown:
        raise ValueError(f"unknown bench section(s) {', '.join(unknown)}; known: {', '.join(SECTIONS)}")
    sections = list(args.sections or SECTIONS)
    if "render" in sections:
        # the back end must be chosen before any section imports mujoco
        from ..render.backend import RenderBackendError, ensure_backend
        try:
            ensure_backend()
        except RenderBackendError as err:
            print(f"[render] skipped: {err}")
            sections.remove("render")
    results = {}
    for name in sections:
        print(f"== {name} ==")
        results[name] = _load(name).run(args)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)
    return 0
