"""Compare early dynamics with the authors' own trials (shared/reference, or tests/data).

Measures, for the kinematic planar world with DESIGN's clipped commands and for the
unclipped variant: the behaviour rates of random motor parameters, and over N seeds of
5 000-iteration trials of H-P-AMB and F-RGB, the share of trials that moved the ball in
more than 1 % of iterations 3 000-5 000 and the median object share there; next to the
same figures read from the authors' curves. Prints a markdown table.

    .venv/bin/python scripts/authors_data.py --seeds 20 --workers 2
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
from pathlib import Path

import numpy as np

WORLDS = ("planar_tools_kinematic", "planar_tools_kinematic_unclipped")
CONDITIONS = ("H-P-AMB", "F-RGB")
ROOT = Path(__file__).resolve().parents[1]


def early_object_share(job) -> tuple[str, str, int, float]:
    world, condition, seed = job
    import hacob_mj
    from hacob_mj import envs
    from hacob_mj.analysis.behaviour import OBJECT, behaviour
    log = hacob_mj.run_trial(world, condition, 5000, seed).log
    cat = behaviour(log.s, envs.spec(world).behaviour)
    b = log.meta["bootstrap"]
    return world, condition, seed, 100.0 * float(np.mean(cat[b + 3000: b + 5000] == OBJECT))


def random_rates(world: str, n: int = 200_000) -> tuple[float, float]:
    from hacob_mj import envs
    from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour
    w = envs.load(world)
    cat = behaviour(w.execute_batch(np.random.default_rng(0).uniform(-1, 1, (n, w.motor_dim))), w.spec.behaviour)
    return 100.0 * float(np.mean(cat == STICK)), 100.0 * float(np.mean(cat == OBJECT))


def reference(path: Path) -> dict:
    """The same figures from the authors' digitised curves (hidden parts filled as the
    waves calibration does, ``analysis.waves.fill_hidden``)."""
    from hacob_mj.analysis.waves import fill_hidden
    d = np.load(path, allow_pickle=False)
    it, cond = d["iterations"], d["condition"]
    cols = (it > 3000) & (it < 5000)
    filled = {c: np.array([fill_hidden(d["hand"][i], d["stick"][i], d["object"][i], it)
                           for i in np.flatnonzero(cond == c)]) for c in ("F-RmB", *CONDITIONS)}
    out = {"F-RmB stick": float(filled["F-RmB"][:, 1].mean())}
    for c in CONDITIONS:
        mean = filled[c][:, 2][:, cols].mean(axis=1)
        out[c] = (float(np.mean(mean > 1.0)), float(np.median(mean)), int(len(mean)))
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--reference", type=Path, default=None)
    args = p.parse_args()
    ref_path = args.reference or next(q for q in (ROOT.parent / "shared/reference/waves_calibration.npz",
                                                   ROOT / "tests/data/waves_calibration.npz") if q.exists())
    ref = reference(ref_path)
    jobs = [(w, c, s) for w in WORLDS for c in CONDITIONS for s in range(args.seeds)]
    with mp.get_context("spawn").Pool(args.workers) as pool:
        shares = pool.map(early_object_share, jobs, chunksize=1)
    print(f"| measure | authors (reference curves) | {' | '.join(WORLDS)} |")
    print("| --- | ---: | " + " | ".join("---:" for _ in WORLDS) + " |")
    rates = [random_rates(w) for w in WORLDS]
    print(f"| random m: % stick | {ref['F-RmB stick']:.2f} (F-RmB curves) | "
          + " | ".join(f"{r[0]:.2f}" for r in rates) + " |")
    print("| random m: % object | hidden in the plots | " + " | ".join(f"{r[1]:.3f}" for r in rates) + " |")
    for c in CONDITIONS:
        frac, med, n = ref[c]
        cells = []
        for w in WORLDS:
            v = np.array([x for (ww, cc, _, x) in shares if ww == w and cc == c])
            cells.append(f"{np.mean(v > 1.0):.0%} / {np.median(v):.1f} % (n={len(v)})")
        print(f"| {c}: trials with > 1 % object in 3k-5k / median object % | {frac:.0%} / {med:.1f} % (n={n}) | "
              + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
