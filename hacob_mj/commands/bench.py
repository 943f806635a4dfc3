"""``hacob-mj bench``: speed measurements, one section per part of the project.

Each section is a module ``hacob_mj.bench.<name>`` with ``add_arguments(parser)`` (optional)
and ``run(args) -> dict``; it prints its own lines and returns its figures, which
``--json`` writes to a file. Sections run one after the other on one core (the ``hacob-mj`` entry point sets one BLAS
thread before numpy is imported).
"""
from __future__ import annotations

import importlib

SECTIONS = ("world", "learner", "trial", "render")
# the sections' counts: each must be at least 1 (a zero is a division by zero, or no timing)
POSITIVE = ("world_episodes", "world_kinematic_episodes", "world_repeats", "learner_iterations",
            "trial_iterations", "render_size", "render_frames", "render_repeats")


def _load(name):
    return importlib.import_module(f"hacob_mj.bench.{name}")


def add_parser(sub) -> None:
    p = sub.add_parser("bench", help="measure speed: worlds, learner, a whole trial",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("sections", nargs="*", metavar="SECTION", help=f"which to run (default: all of {', '.join(SECTIONS)})")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.add_argument("--overwrite", action="store_true", help="replace --json FILE if it exists (default: refuse)")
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
    check_arguments(args, sections)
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
        from ..fileio import write_json_atomic
        write_json_atomic(args.json, results)
    return 0


def check_arguments(args, sections) -> None:
    """Every count at least 1, the sizes a list of them, and --json writable, before any
    section runs (ValueError naming the option)."""
    for dest in POSITIVE:
        value = getattr(args, dest, None)
        if value is not None and value < 1:
            raise ValueError(f"--{dest.replace('_', '-')} must be a positive integer; got {value}")
    sizes = getattr(args, "learner_sizes", None)
    if sizes is not None:
        items = [x for x in str(sizes).split(",") if x]
        try:
            ok = bool(items) and all(int(x) >= 1 for x in items)
        except ValueError:
            ok = False
        if not ok:
            raise ValueError(f"--learner-sizes must be positive integers separated by commas; got {sizes!r}")
    if args.json:
        from ..fileio import check_new_files, check_writable
        check_writable(args.json, "--json")
        check_new_files([args.json], "--json", overwrite=args.overwrite)
    if "trial" in sections and getattr(args, "trial_iterations", None) is not None:
        from .. import envs
        from ..agent.conditions import make_condition
        from ..experiment.memory import check_trial_memory
        cond = make_condition(args.trial_condition)
        check_trial_memory(envs.spec(args.trial_env), cond, args.trial_iterations, "--trial-iterations")
