"""``hacob-mj trial``: run one trial and write its file, its timing sidecar and its summary
beside it; an existing file at any of the three is refused unless ``--overwrite``.

The number of iterations is at least 1, as in a suite, and the trial's log must fit in
memory (checked before anything runs)."""
from __future__ import annotations

import tomllib


def parse_set(items: list[str] | None) -> dict:
    """``key=value`` pairs; values read as TOML (``0.05``, ``20``, ``true``), else as text."""
    out = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ValueError(f"--set expects key=value; got {item!r}")
        try:
            out[key] = tomllib.loads(f"v = {value.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            out[key] = value.strip()
    return out


def add_parser(sub) -> None:
    p = sub.add_parser("trial", help="run one trial (bootstrap + iterations) to an .npz file",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="planar_tools", help="world name (default: planar_tools)")
    from ..agent.conditions import CONDITIONS
    p.add_argument("--condition", required=True, help=f"one of {', '.join(CONDITIONS)}")
    p.add_argument("--iterations", type=int, default=100000,
                   help="iterations after the bootstrap, at least 1 as in a suite (default 100000)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True,
                   help="the .npz to write (its .timing.json and .summary.npz go beside it)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a condition field, e.g. --set nn_tie_rule=random, or a parameter of "
                        "its curiosity rule, --set model_babbling.epsilon=0.2 (repeatable)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace --out (and its .timing.json and .summary.npz) if they exist (default: refuse)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def main(args) -> int:
    from .. import envs
    from ..agent.conditions import make_condition
    from ..experiment.memory import check_trial_memory
    from ..experiment.suite_file import positive_int
    from ..experiment.trial import run_trial
    from ..fileio import check_new_files, check_writable
    from ..run_folder import summary_path, timing_path
    from ..trial_summary import write_summary
    positive_int(args.iterations, "--iterations")      # as a suite's: a trial learns something
    check_writable(args.out, "--out")        # before the trial, not after it
    summary = summary_path(args.out)         # ValueError unless a .npz name
    check_writable(timing_path(args.out), "--out's timing file")
    check_writable(summary, "--out's summary")
    check_new_files([args.out, timing_path(args.out), summary], "--out", overwrite=args.overwrite)
    overrides = parse_set(args.set)
    check_trial_memory(envs.spec(args.env), make_condition(args.condition, overrides), args.iterations)
    trial = run_trial(args.env, args.condition, args.iterations, args.seed,
                      overrides=overrides, progress=not args.no_progress)
    path = trial.save(args.out)
    write_summary(path)
    print(f"{path}: {trial.log.n} episodes in {trial.wall_time_s:.1f} s; summary {summary}")
    return 0
