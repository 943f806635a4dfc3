"""The contact world's coarse steps against the same world fine all along
(``MujocoContactWorld(coarse_until_grasp=False)``): the world as it is (coarse until the
first grasp, and after it wherever a step is clear of the ball) and coarse until the first
grasp only (``coarse_clear_of_ball=False``). How close the outcomes are on grasping and
ball-moving episodes, and the CPU time per episode on a learner's motor vectors.

    .venv/bin/python scripts/contact_coarse.py [--trial runs/.../trial-35.npz] [--json FILE]

Prints the numbers docs/contact.md#coarse-until-the-first-grasp and
docs/contact.md#fine-only-near-the-ball quote. The grasping and
ball-moving episodes are ``bench.world.search_episodes(kinematic, 300, 100, seed=3,
scan=40000)``. The cost: per range of the trial's iterations, every 100th motor vector,
the worlds timed by ``time.process_time`` in turn, 50 episodes at a time, each episode
through ``World.execute`` (the learner's path).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs, trial_log  # noqa: E402
from hacob_mj.analysis.behaviour import CATEGORIES, behaviour  # noqa: E402
from hacob_mj.bench.world import search_episodes  # noqa: E402
from hacob_mj.envs import planar_spec as P  # noqa: E402
from hacob_mj.envs.planar_contact import MujocoContactWorld  # noqa: E402

SPANS = {"hand": P.LAYOUT.span("hand_x", "gripper"), "stick": P.LAYOUT.span("stick1_x", "stick2_y"),
         "ball": P.LAYOUT.span("ball_x", "ball_y")}
RANGES = ((100, 20100), (40100, 60100), (80100, 100100))
TRIAL = "runs/study_kin_35_49/H-P-AMB/trial-35.npz"


def agreement(coarse, fine, M) -> dict:
    """Same category share and the largest differences, coarse against fine, on M."""
    S, R = coarse.execute_batch(M), fine.execute_batch(M)
    rule = coarse.spec.behaviour
    cs, cr = behaviour(S, rule), behaviour(R, rule)
    out = {"episodes": len(M), "same_category": float((cs == cr).mean()),
           "categories_fine": {CATEGORIES[k]: int((cr == k).sum()) for k in range(len(CATEGORIES))}}
    out.update({f"max_{k}": float(np.abs(S[:, s] - R[:, s]).max()) for k, s in SPANS.items()})
    return out


def cost(worlds: dict, M, chunk: int = 50) -> dict:
    """CPU ms per episode of each world on M, timed in turn, chunk by chunk; the episodes
    that grasp, and the share of their control steps after the grasp that ran fine (in
    the world named "clear")."""
    spent = dict.fromkeys(worlds, 0.0)
    grasped = after = fine_after = 0
    for start in range(0, len(M), chunk):
        for name, world in worlds.items():
            t = time.process_time()
            for m in M[start:start + chunk]:
                world.execute(m)
                if name == "clear" and world.grasp_step >= 0:
                    grasped += 1
                    later = world.step_substeps[world.grasp_step + 1:]
                    after += len(later)
                    fine_after += int((later == world.substeps).sum())
            spent[name] += time.process_time() - t
    return {"episodes": len(M), "grasped": int(grasped), "fine_share_after_grasp": fine_after / max(after, 1),
            **{f"{k}_ms": 1e3 * v / len(M) for k, v in spent.items()}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trial", default=TRIAL)
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    fine = MujocoContactWorld(coarse_until_grasp=False)
    worlds = {"fine": fine, "grasp": MujocoContactWorld(coarse_clear_of_ball=False), "clear": MujocoContactWorld()}
    stick, obj = search_episodes(envs.load("planar_tools_kinematic"), 300, 100, seed=3, scan=40000)
    res = {}
    for name in ("grasp", "clear"):
        for k, M in (("grasping", stick), ("ball_moving", obj)):
            res[f"{name}_{k}"] = a = agreement(worlds[name], fine, M)
            print(f"{name} against fine, {k}:", json.dumps(a))
    m = np.asarray(trial_log.load(args.trial).m)
    res["cost"] = {}
    for lo, hi in RANGES:
        res["cost"][f"{lo}-{hi}"] = c = cost(worlds, m[lo:hi:100])
        print(f"iterations {lo}-{hi}:", json.dumps(c))
    total = {k: sum(c[k] for c in res["cost"].values()) / len(RANGES) for k in (f"{w}_ms" for w in worlds)}
    res["trial_100k_min"] = {k[:-3]: v * 1e5 / 1e3 / 60 for k, v in total.items()}
    print("a 100k trial's episodes, minutes:", json.dumps(res["trial_100k_min"]))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
