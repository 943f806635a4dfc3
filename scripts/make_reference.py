"""Build hacob_mj/reference/authors.npz, the compact copy of the authors' data the package
ships (the fidelity comparison, ``hacob-mj fidelity``), from shared/reference/:

- the exact mean behaviour curves of F-RmB, F-RGB and H-P-AMB (authors_mean_curves.npz),
  unchanged: ``iterations`` and ``CONDITION/behaviour``;
- of the per-trial module interests of H-P-AMB and H-RMB (authors_interests.npz, 100 trials
  x 6 modules x 1000 points), per condition the mean over trials, the quartiles and the
  number of trials drawn at each point: ``interests/iterations`` and
  ``interests/CONDITION/{mean,q25,q75,n}`` (6 x 1000, float32).

    .venv/bin/python scripts/make_reference.py [--shared ../shared]
"""
from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--shared", type=Path, default=ROOT.parent / "shared")
    args = p.parse_args()
    ref = args.shared / "reference"
    out: dict[str, np.ndarray] = {}
    with np.load(ref / "authors_mean_curves.npz", allow_pickle=False) as d:
        for key in d.files:
            out[key] = d[key]
    with np.load(ref / "authors_interests.npz", allow_pickle=False) as d:
        out["interests/iterations"] = d["iterations"]
        for cond in ("H-P-AMB", "H-RMB"):
            x = d[cond].astype(np.float64)                  # (trials, 6, points)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)   # all-NaN points
                out[f"interests/{cond}/mean"] = np.nanmean(x, axis=0).astype(np.float32)
                out[f"interests/{cond}/q25"] = np.nanpercentile(x, 25, axis=0).astype(np.float32)
                out[f"interests/{cond}/q75"] = np.nanpercentile(x, 75, axis=0).astype(np.float32)
            out[f"interests/{cond}/n"] = np.isfinite(x).sum(axis=0).astype(np.int16)
    dest = ROOT / "hacob_mj" / "reference" / "authors.npz"
    np.savez_compressed(dest, **out)
    print(f"{dest}: {dest.stat().st_size / 1024:.0f} kB, {len(out)} arrays")


if __name__ == "__main__":
    main()
