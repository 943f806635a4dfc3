"""Where the time of a MuJoCo episode and of F-RGB's late scoring goes, on one core.

    .venv/bin/python scripts/bench_parts.py

1. 1 000 random episodes of the MuJoCo world, per episode: their physics alone (all in one
   ``mujoco.rollout`` call), one rollout call per episode, the world's episode loop on
   precomputed commands (rules, samples, its rollout calls), and ``execute``; then
   episodes that grasp a stick (found with the kinematic world) against random ones.
2. The late scoring of 100 000 uniform goals in 15 dimensions (F-RGB's interest model):
   ``prefix_knn`` over all of them, and per goal at 50 000-100 000 stored goals.
3. One ``cKDTree`` query (as the interest models' trees are built) of 20 000 uniform
   points, k = 1 and k = 21, in 2 and 6 dimensions: scipy's cost per call.
Each figure is the best of ``--repeats`` timings.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")      # one core, as a trial runs
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402


def best(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def episode_parts(repeats: int, episodes: int = 1000, sticks: int = 200) -> dict:
    import mujoco
    import mujoco.rollout
    from hacob_mj import envs
    from hacob_mj.bench.world import search_episodes
    world = envs.load("planar_tools")
    model, data = world.model, world.data
    M = np.random.default_rng(0).uniform(-1, 1, (episodes, world.motor_dim))
    ctrl = world.actuator_commands(M)
    controls = np.ascontiguousarray(np.repeat(ctrl, world.substeps, axis=1))
    full, only_ctrl = mujoco.mjtState.mjSTATE_FULLPHYSICS.value, mujoco.mjtState.mjSTATE_CTRL.value
    world.reset()
    state0 = np.empty((1, mujoco.mj_stateSize(model, full)))
    mujoco.mj_getState(model, data, state0[0], full)
    pool, nstep, out = mujoco.rollout.Rollout(nthread=0), controls.shape[1], np.empty((len(M), world.sensory_dim))

    def each_episode_one_call():
        for e in range(len(M)):
            mujoco.mj_resetData(model, data)
            pool.rollout_.rollout([model], [data], nstep, only_ctrl, state0, None, controls[e:e + 1], None, None, None)

    parts = {
        "physics alone, all episodes in one mujoco.rollout call": lambda: pool.rollout_.rollout(
            [model] * len(M), [data], nstep, only_ctrl, np.repeat(state0, len(M), 0), None, controls, None, None, None),
        "one mujoco.rollout call per episode": each_episode_one_call,
        "the world's episode loop (rules, samples, rollouts)": lambda: [world._episode(ctrl[e], out[e], e)
                                                                       for e in range(len(M))],
        "execute(m)": lambda: [world.execute(m) for m in M],
    }
    us = {}
    for label, fn in parts.items():
        us[label] = 1e6 * best(fn, repeats) / len(M)
        print(f"{label:58s} {us[label]:7.1f} us per episode", flush=True)
    stick, _ = search_episodes(envs.load("planar_tools_kinematic"), sticks, 0)
    held = np.mean([world.run_episode(m)["held"].any(axis=1).sum() for m in stick])
    t_stick = best(lambda: [world.execute(m) for m in stick], repeats) / len(stick)
    t_random = best(lambda: [world.execute(m) for m in M[:len(stick)]], repeats) / len(stick)
    print(f"{'execute(m), episodes that grasp a stick':58s} {1e6 * t_stick:7.1f} us per episode "
          f"({held:.1f} of 50 steps held; random m: {1e6 * t_random:.1f})", flush=True)
    us["stick"], us["random"] = 1e6 * t_stick, 1e6 * t_random
    return us


def scoring_parts(repeats: int, goals: int = 100_000) -> dict:
    from hacob_mj.agent.prefix_knn import prefix_knn
    n = goals
    goals = np.random.default_rng(0).uniform(-1, 1, (n, 15))
    whole = best(lambda: prefix_knn(goals, np.arange(21, n), 20), 1)
    print(f"{f'late scoring of {n} uniform 15-D goals, k = 20':58s} {whole:7.1f} s", flush=True)
    some = np.arange(n // 2, n, 2)
    per = best(lambda: prefix_knn(goals, some, 20), repeats) / len(some)
    print(f"{f'  per goal at {n // 2}-{n} stored goals':58s} {1e6 * per:7.1f} us", flush=True)
    return {"whole_s": whole, "per_goal_us": 1e6 * per}


def tree_parts(repeats: int, points: int = 20_000) -> dict:
    from scipy.spatial import cKDTree
    rng, us = np.random.default_rng(0), {}
    for dim in (2, 6):
        tree = cKDTree(rng.uniform(-1, 1, (points, dim)), balanced_tree=False, compact_nodes=False)
        x = rng.uniform(-1, 1, dim)
        for k in (1, 21):
            us[(dim, k)] = 1e6 * best(lambda: [tree.query(x, k=k) for _ in range(2000)], repeats) / 2000
            print(f"{f'cKDTree query, {points} points in {dim}-D, k = {k}':58s} {us[(dim, k)]:7.1f} us", flush=True)
    return us


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=3, help="timings per figure, best kept (default 3)")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    episode_parts(args.repeats)
    scoring_parts(args.repeats)
    tree_parts(args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
