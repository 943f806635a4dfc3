"""The learner's nearest-neighbour indexes on a real trial's outcomes, and why F-RGB's
interest k-NN cannot skip much of its data.

    .venv/bin/python scripts/bench_index.py runs/study_kin/F-RGB/trial-0.npz

1. The hand module's 9 outcome values and the flat learner's 15, from the trial file,
   each distinct outcome once: ``ExactIndex`` (the scan) against ``GroupedIndex`` (grouped
   by the gripper's exact values and, for the flat learner, by whether stick 1 is at
   rest: the learner's index), for goals uniform in the bounds and for queries near a
   stored outcome with its exact gripper values. Both must give the same answers; the
   script checks that, then prints microseconds per query.
2. Uniform goals in F-RGB's 15-value goal bounds (what its interest model stores): the
   share of points that a partial distance over the h widest coordinates cannot rule out
   of the 20 nearest, for h = 4, 6, 8, 10.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs  # noqa: E402
from hacob_mj.agent.grouped_index import GroupedIndex  # noqa: E402
from hacob_mj.agent.modules import discrete_outputs, rest_blocks  # noqa: E402
from hacob_mj.agent.nn_index import ExactIndex  # noqa: E402


def timed(index, queries) -> tuple[list, float]:
    start = time.perf_counter()
    answers = [index.nearest(q) for q in queries]
    return answers, 1e6 * (time.perf_counter() - start) / len(queries)


def indexes(path: Path) -> None:
    spec = envs.spec("planar_tools_kinematic")
    outcomes = np.load(path)["s"].astype(float)
    rng = np.random.default_rng(1)
    for name, cols in (("hand module, 9 values", spec.spaces["hand"].slice), ("F-RGB, 15 values", slice(0, 15))):
        _, first = np.unique(outcomes[:, cols], axis=0, return_index=True)
        S = outcomes[np.sort(first), cols]                     # each once, in the trial's order
        dim = S.shape[1]
        discrete = list(discrete_outputs(spec, cols))
        lo, hi = spec.sensory_low[cols], spec.sensory_high[cols]
        uniform = lo + (hi - lo) * rng.random((300, dim))
        near = S[rng.integers(0, len(S), 300)] + rng.normal(0, 0.01, (300, dim))
        near[:, discrete] = S[rng.integers(0, len(S), 300)][:, discrete]
        exact = ExactIndex(dim, use_tree=False)
        grouped = GroupedIndex(dim, discrete, blocks=rest_blocks(spec, cols))     # the learner's
        for p in S:
            exact.add(p)
            grouped.add(p)
        for label, Q in (("uniform goals", uniform), ("near a stored outcome", near)):
            a, ta = timed(exact, Q)
            b, tb = timed(grouped, Q)
            same = all(np.array_equal(x[0], y[0]) and x[1] == y[1] for x, y in zip(a, b))
            if not same:
                raise SystemExit(f"{name}, {label}: the grouped index's answers differ")
            print(f"{name} ({len(S)} distinct), {label}: scan {ta:.0f} us, grouped {tb:.0f} us "
                  f"({ta / tb:.2f}x), same answers")


def pruning(n: int = 100_000, k: int = 20) -> None:
    spec = envs.spec("planar_tools_kinematic")
    lo, hi = spec.sensory_low[:15], spec.sensory_high[:15]
    rng = np.random.default_rng(0)
    G = lo + (hi - lo) * rng.random((n, 15))
    Q = lo + (hi - lo) * rng.random((50, 15))
    widest = np.argsort(-(hi - lo), kind="stable")
    for h in (4, 6, 8, 10):
        dims = widest[:h]
        kept = []
        for q in Q:
            full = ((G - q) ** 2).sum(1)
            part = ((G[:, dims] - q[dims]) ** 2).sum(1)
            bound = np.sort(full[np.argsort(part)[:k]])[k - 1]     # an upper bound of the k-th distance
            kept.append(np.mean(part <= bound))
        print(f"F-RGB goals, {n} uniform: after {h} of 15 coordinates, {100 * np.mean(kept):.0f} % "
              f"of the points may still be among the {k} nearest")


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_file():
        raise SystemExit("usage: scripts/bench_index.py TRIAL_FILE.npz (a kinematic F-RGB trial, e.g. "
                         "runs/study_kin/F-RGB/trial-0.npz)")
    indexes(Path(sys.argv[1]))
    pruning()
