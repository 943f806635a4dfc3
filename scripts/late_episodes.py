"""What a learner's late episodes cost a MuJoCo world: the motor vectors of a trial file's
last iterations replayed on a MuJoCo world, with how many of their 50 control steps hold
a stick, how many of those also hold the ball, and the time per episode.

    .venv/bin/hacob-mj trial --env planar_tools_kinematic --condition H-P-AMB --iterations 100000 \
        --seed 0 --out /tmp/hpamb.npz
    .venv/bin/python scripts/late_episodes.py /tmp/hpamb.npz --world planar_tools_fast

The held steps are the ones a MuJoCo world runs one Python step at a time at the MJCF's
three substeps (docs/model.md#the-fast-mujoco-world); those that also hold the ball are the
ones no rule can act in before the next gripper change (docs/speed.md).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs, trial_log  # noqa: E402


def late_steps(world, M: np.ndarray) -> dict:
    """Per episode of motor vectors ``M`` on ``world``: held steps, held steps that also
    hold the ball, the share of episodes that hold the ball, and ms per ``execute(m)``."""
    held = caught = with_ball = 0
    for m in M:
        rec = world.run_episode(m)
        holding = np.asarray(rec["held"]).any(axis=-1)
        ball = np.asarray(rec["caught_by"]) >= 0
        held += int(holding.sum())
        caught += int((holding & ball).sum())
        with_ball += int(ball.any())
    start = time.perf_counter()
    for m in M:
        world.execute(m)
    n = len(M)
    return {"held": held / n, "held_with_ball": caught / n, "ball_pct": 100 * with_ball / n,
            "ms_per_episode": 1e3 * (time.perf_counter() - start) / n}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trial", help="a trial file (any world with the planar layout)")
    parser.add_argument("--world", default="planar_tools_fast", help="the MuJoCo world to replay on")
    parser.add_argument("--last", type=int, default=20000, help="draw from this many last iterations")
    parser.add_argument("--episodes", type=int, default=1000, help="how many of them (seed 0)")
    args = parser.parse_args(argv)
    M = trial_log.load(args.trial).m
    if args.last < 1 or args.episodes < 1 or args.episodes > min(args.last, len(M)):
        parser.error(f"--episodes must lie in 1..min(--last, {len(M)} episodes of the trial)")
    world = envs.load(args.world)
    if world.motor_dim != M.shape[1]:
        parser.error(f"world {args.world!r} takes {world.motor_dim} motor parameters, the trial has {M.shape[1]}")
    late = M[-args.last:]
    late = late[np.random.default_rng(0).choice(len(late), args.episodes, replace=False)]
    r = late_steps(world, late)
    print(f"{len(late)} of the last {args.last} episodes of {args.trial} on {args.world}: per episode "
          f"{r['held']:.2f} held steps of 50, {r['held_with_ball']:.2f} of them holding the ball; "
          f"{r['ball_pct']:.1f} % of the episodes hold the ball; {r['ms_per_episode']:.3f} ms per execute(m)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
