"""``hacob-mj bench trial``: the wall time of one whole H-P-AMB trial on the MuJoCo world
(target: under 180 s for 100 000 iterations on one core; the 2016 code took ~1800 s)."""
from __future__ import annotations

import time


def add_arguments(parser) -> None:
    g = parser.add_argument_group("trial section")
    g.add_argument("--trial-iterations", type=int, default=100000,
                   help="iterations of the timed H-P-AMB trial (default 100000)")
    g.add_argument("--trial-env", default="planar_tools", help="world of the timed trial (default planar_tools)")


def run(args) -> dict:
    from ..experiment.trial import run_trial
    iterations = int(getattr(args, "trial_iterations", 100000))
    env = getattr(args, "trial_env", "planar_tools")
    start = time.perf_counter()
    trial = run_trial(env, "H-P-AMB", iterations, seed=0, progress=True)
    total = time.perf_counter() - start
    per = 1e3 * trial.wall_time_s / trial.log.n
    print(f"H-P-AMB on {env}, {iterations} iterations (+{trial.log.meta['bootstrap']} bootstrap): "
          f"{trial.wall_time_s:.1f} s ({per:.3f} ms/iteration; {total:.1f} s with set-up)", flush=True)
    return {"env": env, "condition": "H-P-AMB", "iterations": iterations,
            "wall_time_s": trial.wall_time_s, "ms_per_iteration": per, "total_s": total}
