"""``hacob-mj bench learner``: the learner's own cost per iteration at a given model size.

Each sensorimotor model is filled with N random-motor episodes of the kinematic world (as
after N iterations in which every module learned) and each interest model with its share
of N scored goals; then iterations are timed without the world's episode (plan + learn).
A learner that scores its goals late (``Learner.defers_interest``: F-RGB) does so once
the iterations are timed; that time is shared out over them, so the mean includes it.
"""
from __future__ import annotations

import time

import numpy as np

CONDITIONS = ("H-P-AMB", "F-RGB")


def add_arguments(parser) -> None:
    g = parser.add_argument_group("learner section")
    g.add_argument("--learner-sizes", default="10000,50000,100000",
                   help="stored points at which to time (comma-separated; default 10000,50000,100000)")
    g.add_argument("--learner-iterations", type=int, default=300,
                   help="timed iterations per size (default 300)")


def filled_learner(condition: str, M: np.ndarray, S: np.ndarray, rng: np.random.Generator):
    from ..agent import Learner, make_condition
    from .. import envs
    spec = envs.spec("planar_tools_kinematic")
    learner = Learner(spec, make_condition(condition))
    every = learner.plan_bootstrap(rng)
    for m, s in zip(M, S):
        learner.learn(every, m, s)
    share = len(M) // learner.n_modules
    for mod in learner.modules:
        for _ in range(share):
            goal = mod.interest.sample(rng)
            mod.interest.add(goal, -float(rng.uniform(0.0, 0.5)))
        mod.interest.interest = float(rng.uniform(0.01, 0.05))
    return learner


def time_iterations(learner, world, rng, iterations: int) -> np.ndarray:
    """Seconds of plan + learn for each of ``iterations`` iterations (episode excluded),
    the deferred scoring of their goals shared out over them."""
    out = np.empty(iterations)
    for i in range(iterations):
        t0 = time.perf_counter()
        plan = learner.plan(rng)
        t1 = time.perf_counter()
        s = world.execute(plan.m)
        t2 = time.perf_counter()
        learner.learn(plan, plan.m, s)
        out[i] = (t1 - t0) + (time.perf_counter() - t2)
    t0 = time.perf_counter()
    learner.interests()                   # a deferring learner scores its goals now
    return out + (time.perf_counter() - t0) / iterations


def run(args) -> dict:
    from .. import envs
    sizes = [int(x) for x in str(getattr(args, "learner_sizes", "10000,50000,100000")).split(",") if x]
    iterations = int(getattr(args, "learner_iterations", 300))
    world = envs.load("planar_tools_kinematic")
    rng = np.random.default_rng(0)
    M = rng.uniform(-1.0, 1.0, (max(sizes), world.motor_dim))
    S = world.execute_batch(M)
    results = {}
    for condition in CONDITIONS:
        for n in sizes:
            learner = filled_learner(condition, M[:n], S[:n], np.random.default_rng(1))
            t = time_iterations(learner, world, np.random.default_rng(2), iterations)
            row = {"mean_ms": 1e3 * float(t.mean()), "median_ms": 1e3 * float(np.median(t)),
                   "p90_ms": 1e3 * float(np.quantile(t, 0.9))}
            results[f"{condition}@{n}"] = row
            print(f"{condition:8s} {n:7d} stored points: {row['mean_ms']:.3f} ms/iteration mean, "
                  f"{row['median_ms']:.3f} median, {row['p90_ms']:.3f} p90 (plan + learn, no episode)",
                  flush=True)
    return results
