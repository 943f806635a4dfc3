"""``hacob-mj bench trial``: the wall time and peak memory of one whole trial (default:
H-P-AMB on the MuJoCo world, 100 000 iterations; the 2016 code took ~1800 s).

The peak resident set size is the process's (``getrusage``): run this section alone
(``hacob-mj bench trial``) for the trial's own figure.
"""
from __future__ import annotations

import resource
import sys
import time


def add_arguments(parser) -> None:
    g = parser.add_argument_group("trial section")
    g.add_argument("--trial-iterations", type=int, default=100000,
                   help="iterations of the timed trial (default 100000)")
    g.add_argument("--trial-env", default="planar_tools", help="world of the timed trial (default planar_tools)")
    g.add_argument("--trial-condition", default="H-P-AMB", help="condition of the timed trial (default H-P-AMB)")


def peak_rss_mib() -> float:
    """Peak resident set size of this process so far, MiB (ru_maxrss: KiB on Linux, bytes on macOS)."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / (1024.0 ** 2 if sys.platform == "darwin" else 1024.0)


def run(args) -> dict:
    from ..experiment.trial import run_trial
    iterations = int(getattr(args, "trial_iterations", 100000))
    env = getattr(args, "trial_env", "planar_tools")
    condition = getattr(args, "trial_condition", "H-P-AMB")
    start = time.perf_counter()
    trial = run_trial(env, condition, iterations, seed=0, progress=True)
    total = time.perf_counter() - start
    per = 1e3 * trial.wall_time_s / trial.log.n
    rss = peak_rss_mib()
    print(f"{condition} on {env}, {iterations} iterations (+{trial.log.meta['bootstrap']} bootstrap): "
          f"{trial.wall_time_s:.1f} s ({per:.3f} ms/iteration; {total:.1f} s with set-up); "
          f"peak RSS of the process {rss:.0f} MiB", flush=True)
    return {"env": env, "condition": condition, "iterations": iterations,
            "wall_time_s": trial.wall_time_s, "ms_per_iteration": per, "total_s": total,
            "peak_rss_mib": rss}
