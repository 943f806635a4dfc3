"""Random motor babbling under each DMP parameter set, against the authors' random-babbling
numbers (docs/authors-data.md, "Random babbling").

    .venv/bin/python scripts/dmp_variants.py [--episodes 1000000] [--seed 0] [--out DIR]
    .venv/bin/python scripts/dmp_variants.py --early H-P-AMB,F-RGB --seeds 8 [--out DIR]

The 2016 code used Forestier's ``pydmps`` fork at a commit no stored copy holds, so its DMP
is not known for certain; ``hacob_mj.dmp`` has the three candidates as named sets
(``forestier2017``, the default, ``pydmps2014`` and ``explauto2016``; docs/model.md). This
measures what each gives on the kinematic world's rules with clipped commands, in blocks
of 100 000 random episodes (one F-RmB trial each): 'stick' and 'object' shares against the
authors' exact mean curves (``hacob_mj/reference/authors.npz``), and the exploration of
each block (median over blocks) against the paper's Fig. 5 values (``published.py``).

One more variant, ``forestier2017-scaled``, is not a world's set: forestier2017's basis
functions with the forcing scaled by (goal - y0), to tell that set's two changes apart.

``--early CONDITIONS`` runs learners instead: seeds 0..n-1 of each condition for 10 000
iterations on the kinematic world of each set, each set's trials compared with the
authors' by ``hacob-mj fidelity`` (its files in ``--out/<variant>``), and prints their mean
'stick' and 'object' shares in its first three windows.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hacob_mj import dmp  # noqa: E402
from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour  # noqa: E402
from hacob_mj.analysis.exploration import exploration  # noqa: E402
from hacob_mj.analysis.fidelity import fidelity  # noqa: E402
from hacob_mj.analysis.published import FIG5_MEDIANS  # noqa: E402
from hacob_mj.envs.kinematic import KinematicPlanarWorld  # noqa: E402
from hacob_mj.experiment.trial import run_trial  # noqa: E402
from hacob_mj.reference.authors import load_reference  # noqa: E402
from hacob_mj.run_folder import trial_relpath  # noqa: E402

BLOCK = 100_000          # episodes of one F-RmB trial
CHUNK = 20_000           # episodes rolled out at once

VARIANTS = {**dmp.DMP_SETS,
            "forestier2017-scaled": replace(dmp.DMP_SETS["forestier2017"], name="forestier2017-scaled",
                                            scaled=True)}


def variant_world(name: str) -> KinematicPlanarWorld:
    """The kinematic world driven by variant ``name`` (a registered world for the library's
    sets: ``planar_tools_kinematic`` and its ``_<set>`` names)."""
    if name in dmp.DMP_SETS:
        from hacob_mj import envs
        return envs.load(envs.dmp_world_name("planar_tools_kinematic", name))
    return KinematicPlanarWorld(name=f"planar_tools_kinematic_{name}", dmp=VARIANTS[name])


WINDOWS = ((1000, 3000), (3000, 5000), (5000, 10000))     # fidelity's first three
EARLY_ITERATIONS = 10_000


def early(names, conditions, seeds: int, out: Path) -> tuple[str, dict]:
    """Seeds 0..seeds-1 of each condition under each variant, saved under
    ``out/<variant>/<condition>/``, compared with the authors by ``hacob-mj fidelity``
    (which also writes its fidelity.md, .json and figures into each variant's folder)."""
    results = {}
    for name in names:
        world = variant_world(name)
        for c in conditions:
            for seed in range(seeds):
                run_trial(world, c, EARLY_ITERATIONS, seed).save(out / name / trial_relpath(c, seed))
        results[name] = fidelity(out / name)
    lines = [f"Learners on the kinematic rules under each DMP, seeds 0-{seeds - 1}, "
             f"{EARLY_ITERATIONS} iterations: mean 'stick' / 'object' % (± standard error).", "",
             "| condition | DMP | " + " | ".join(f"{a // 1000}k-{b // 1000}k" for a, b in WINDOWS) + " |",
             "| --- | --- |" + " ---: |" * len(WINDOWS)]
    for c in conditions:
        rows = {name: {tuple(r["window"]): r for r in results[name][c]["behaviour"]} for name in names}
        first = rows[names[0]]
        if all(first[w]["authors"] for w in WINDOWS):
            lines.append(f"| {c} | authors (exact curves) | " + " | ".join(
                f"{first[w]['authors']['stick']:.1f} / {first[w]['authors']['object']:.1f}" for w in WINDOWS) + " |")
        for name in names:
            lines.append(f"| {c} | {name} | " + " | ".join(
                f"{r['ours']['stick']:.1f} ± {r['sem']['stick']:.1f} / {r['ours']['object']:.1f} ± {r['sem']['object']:.1f}"
                for r in (rows[name][w] for w in WINDOWS)) + " |")
    return "\n".join(lines) + "\n", results


def measure(name: str, episodes: int, seed: int) -> dict:
    """Shares and per-block exploration of ``episodes`` random episodes (a multiple of BLOCK)."""
    world = variant_world(name)
    spec = world.spec
    rng = np.random.default_rng(seed)
    counts = np.zeros(3, dtype=np.int64)
    blocks = []
    for _ in range(episodes // BLOCK):
        s = np.concatenate([world.execute_batch(rng.uniform(-1.0, 1.0, (CHUNK, dmp.N_PARAMS)))
                            for _ in range(BLOCK // CHUNK)])
        counts += np.bincount(behaviour(s, spec.behaviour), minlength=3)
        blocks.append(exploration(s, spec))
    n = int(counts.sum())
    share = {name: 100.0 * counts[k] / n for name, k in (("stick", STICK), ("object", OBJECT))}
    se = {name: 100.0 * np.sqrt(p / 100 * (1 - p / 100) / n) for name, p in share.items()}
    cells = {k: float(np.median([b[k] for b in blocks])) for k in blocks[0]}
    cells["box_authors"] = float(np.median([b["box"] + 1 for b in blocks]))   # "none" counted
    return {"episodes": n, "share": share, "se": se, "cells": cells}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=1_000_000, help=f"a multiple of {BLOCK}")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated names")
    ap.add_argument("--out", type=Path, default=None, help="folder for dmp_variants.md and .json")
    ap.add_argument("--early", default=None, help="comma-separated conditions: run learners instead")
    ap.add_argument("--seeds", type=int, default=8, help="trials per condition and DMP with --early")
    a = ap.parse_args(argv)
    names = [x for x in a.variants.split(",") if x]
    unknown = [x for x in names if x not in VARIANTS]
    if unknown:
        ap.error(f"unknown variant(s) {unknown}; known: {sorted(VARIANTS)}")
    if a.episodes < BLOCK or a.episodes % BLOCK:
        ap.error(f"--episodes must be a positive multiple of {BLOCK}, got {a.episodes}")
    if a.early is not None:
        from hacob_mj.agent.conditions import CONDITIONS
        conditions = [c for c in a.early.split(",") if c]
        bad = [c for c in conditions if c not in CONDITIONS]
        if bad or not conditions or a.seeds < 1:
            ap.error(f"--early needs known conditions (got {bad or conditions}) and --seeds >= 1")
        with tempfile.TemporaryDirectory() as tmp:
            out = a.out if a.out is not None else Path(tmp)
            text, results = early(names, conditions, a.seeds, out)
            print(text)
            if a.out is not None:
                (out / "dmp_variants_early.md").write_text(text)
                (out / "dmp_variants_early.json").write_text(json.dumps(results, indent=1))
        return 0
    ref = load_reference()
    authors = {b: float(np.mean(ref[f"F-RmB/{b}"])) for b in ("stick", "object")}
    paper = {k: FIG5_MEDIANS[k]["F-RmB"] for k in ("stick_1", "stick_2", "object", "box_authors")}
    results = {}
    for name in names:
        results[name] = measure(name, a.episodes, a.seed)
        r = results[name]
        print(f"{name}: stick {r['share']['stick']:.3f} ± {r['se']['stick']:.3f} %, "
              f"object {r['share']['object']:.4f} ± {r['se']['object']:.4f} %, cells {r['cells']}", flush=True)
    lines = [f"Random motor babbling, {a.episodes} episodes per variant (seed {a.seed}), clipped "
             "commands, kinematic rules; exploration: median over blocks of 100 000 episodes.", "",
             "| variant | 'stick' % | 'object' % | stick 1 cells | stick 2 cells | object cells | boxes (authors' count) |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    def cell(v):
        return "-" if v is None else f"{v:g}"
    lines.append(f"| authors (exact curves; Fig. 5) | {authors['stick']:.3f} | {authors['object']:.4f} | "
                 + " | ".join(cell(paper[k]) for k in ("stick_1", "stick_2", "object", "box_authors")) + " |")
    for name, r in results.items():
        lines.append(f"| {name} | {r['share']['stick']:.3f} ± {r['se']['stick']:.3f} | "
                     f"{r['share']['object']:.4f} ± {r['se']['object']:.4f} | "
                     + " | ".join(f"{r['cells'][k]:g}" for k in ("stick_1", "stick_2", "object", "box_authors")) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.out is not None:
        a.out.mkdir(parents=True, exist_ok=True)
        (a.out / "dmp_variants.md").write_text(text)
        (a.out / "dmp_variants.json").write_text(json.dumps({"authors": authors, "paper": paper,
                                                             "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
