"""How closely a MuJoCo world follows its kinematic twin (docs/model.md, "The MuJoCo
world"): behaviour categories and the largest hand, magnet and ball errors, on random
motor parameters and on the episodes that grasp a stick, move the ball and put it in a box
(``bench.world.search_episodes``, as tests/test_fidelity.py builds them).

    .venv/bin/python scripts/twin_agreement.py [--episodes 200000] [--world planar_tools]
        [--seed 0] [--out DIR]

``--world`` is any planar MuJoCo world; its twin is the kinematic world of the same DMP set
(``planar_tools_pydmps2014`` -> ``planar_tools_kinematic_pydmps2014``). Prints a table and
writes ``twin_agreement.json`` (and ``.md``) into ``--out``; the disagreeing episodes' motor
parameters go into the JSON, so that each can be replayed.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import envs  # noqa: E402
from hacob_mj.analysis.behaviour import CATEGORIES, behaviour  # noqa: E402
from hacob_mj.bench.world import boxed_episodes, search_episodes  # noqa: E402
from hacob_mj.envs import planar_spec as P  # noqa: E402

L = P.LAYOUT
HAND = L.span("hand_x", "hand_y")
MAGNETS = L.span("stick1_x", "stick2_y")
BALL = L.span("ball_x", "ball_y")
BOX = L.index("box")
CHUNK = 5000


def twin_of(world: str) -> str:
    """The kinematic world of ``world``'s DMP set: every planar magnet world in MuJoCo
    (``envs.tagged("planar", "mujoco", "magnets")``) has the same twin
    (``planar_tools_fast_pydmps2014`` -> ``planar_tools_kinematic_pydmps2014``)."""
    worlds = envs.tagged("planar", "mujoco", "magnets")
    if world not in worlds:
        raise SystemExit(f"world {world!r} is not a planar magnet world in MuJoCo; those are: {worlds}")
    return envs.dmp_world_name("planar_tools_kinematic", envs.split_dmp_world_name(world)[1])


def compare(mj, kin, M: np.ndarray, progress: bool = False) -> dict:
    """Categories and errors of the episodes of motor parameters M in both worlds."""
    rule = kin.spec.behaviour
    agree, worst = 0, {"hand": 0.0, "magnets": 0.0, "ball": 0.0}
    box_differs, bad = 0, []
    chunks = range(0, len(M), CHUNK)
    if progress:
        from tqdm import tqdm
        chunks = tqdm(chunks, desc="episodes", unit_scale=CHUNK, mininterval=2)
    for start in chunks:
        part = M[start:start + CHUNK]
        S, R = mj.execute_batch(part), kin.execute_batch(part)
        same = behaviour(S, rule) == behaviour(R, rule)
        agree += int(same.sum())
        bad.extend(part[~same].tolist())
        worst["hand"] = max(worst["hand"], float(np.abs(S[:, HAND] - R[:, HAND]).max()))
        worst["magnets"] = max(worst["magnets"], float(np.abs(S[:, MAGNETS] - R[:, MAGNETS]).max()))
        worst["ball"] = max(worst["ball"], float(np.linalg.norm(S[:, BALL] - R[:, BALL], axis=1).max()))
        box_differs += int((S[:, BOX] != R[:, BOX]).sum())
    kin_cats = np.bincount(behaviour(kin.execute_batch(M), rule), minlength=len(CATEGORIES))
    return {"episodes": int(len(M)), "same_category": agree, "agreement_pct": 100.0 * agree / len(M),
            "max_error": worst, "box_differs": box_differs,
            "kinematic_categories": dict(zip(CATEGORIES, kin_cats.tolist())), "disagreeing_m": bad}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=200_000, help="random episodes (default 200 000)")
    ap.add_argument("--world", default="planar_tools", help="a planar MuJoCo world (default planar_tools)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None)
    a = ap.parse_args(argv)
    if a.episodes < 1:
        ap.error(f"--episodes must be positive, got {a.episodes}")
    twin = twin_of(a.world)
    mj, kin = envs.load(a.world), envs.load(twin)
    stick, obj = search_episodes(kin, 120, 120, seed=2016)
    boxed = boxed_episodes(kin, obj)                 # the boxed set of tests/test_fidelity.py
    sets = {"grasping": stick, "ball-moving": obj, "ball in a box": boxed,
            "random": np.random.default_rng(a.seed).uniform(-1, 1, (a.episodes, mj.motor_dim))}
    results = {name: compare(mj, kin, M, progress=name == "random") for name, M in sets.items()}
    lines = [f"`{a.world}` against `{twin}` (DMP set {mj.spec.dmp}); random: seed {a.seed}.", "",
             "| episodes | n | same category | agreement | max hand error | max magnet error | max ball error | box differs |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for name, r in results.items():
        e = r["max_error"]
        lines.append(f"| {name} | {r['episodes']} | {r['same_category']} | {r['agreement_pct']:.3f} % | "
                     f"{e['hand']:.2e} | {e['magnets']:.2e} | {e['ball']:.2e} | {r['box_differs']} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.out is not None:
        a.out.mkdir(parents=True, exist_ok=True)
        (a.out / "twin_agreement.md").write_text(text)
        (a.out / "twin_agreement.json").write_text(json.dumps({"world": a.world, "twin": twin, "seed": a.seed,
                                                               "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
