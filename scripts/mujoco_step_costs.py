"""What one MuJoCo step of ``planar_tools`` costs, and what does not change it
(docs/speed.md, latest stage).

    .venv/bin/python scripts/mujoco_step_costs.py

Prints, on the ball-moving episodes of ``bench.world.search_episodes(kinematic, 0, 100)``:
MuJoCo's own timers per call (``data.timer``: step, forward, position stage and its parts,
constraint), the Newton iterations of every held step (``data.solver_niter``), and a
rollout of 3 000 steps from rest with random commands, with and without the world body's
static geoms (floor, boxes, base), best of 15 in turn.
"""
from __future__ import annotations

import collections
import re
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs  # noqa: E402
from hacob_mj.bench.world import search_episodes  # noqa: E402
from hacob_mj.paths import model_path  # noqa: E402


def main() -> int:
    _, moving = search_episodes(envs.load("planar_tools_kinematic"), 0, 100)
    world = envs.load("planar_tools")
    niter = collections.Counter()
    step = world._control_step

    def counted(t):
        step(t)
        if world.rules.n_held:
            niter[int(world.data.solver_niter[0])] += 1
    world._control_step = counted
    for m in moving:
        world.execute(m)
    timers = [n for n in dir(mujoco.mjtTimer) if n.startswith("mjTIMER_")]
    for name in timers:                 # the timers count since the last reset: the last episode's
        t = world.data.timer[int(getattr(mujoco.mjtTimer, name))]
        if t.number:
            print(f"{name:24s} {1e6 * t.duration / t.number:6.2f} us per call ({t.number} calls)")
    print("Newton iterations of the held steps:", dict(sorted(niter.items())))
    text = model_path("planar_tools.xml").read_text()
    models = {"as it is": mujoco.MjModel.from_xml_string(text),
              "without the world's geoms": mujoco.MjModel.from_xml_string(
                  re.sub(r'\n    <geom name="(floor|box\d+|base)"[^\n]*', "", text))}
    rng, n, best = np.random.default_rng(0), 3000, {k: np.inf for k in models}
    for _ in range(15):
        for key, model in models.items():
            data = mujoco.MjData(model)
            state = np.empty((1, mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)))
            mujoco.mj_getState(model, data, state[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
            ctrl = rng.uniform(-1, 1, (1, n, model.nu))
            t = time.perf_counter()
            rollout.rollout(model, data, state, ctrl)
            best[key] = min(best[key], (time.perf_counter() - t) / n)
    for key, model in models.items():
        print(f"rollout, {key} ({model.ngeom} geoms): {1e6 * best[key]:.2f} us per step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
