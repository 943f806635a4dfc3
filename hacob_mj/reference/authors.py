"""Reading the packaged copy of the authors' data (authors.npz), for the fidelity
comparison and the report's overlays."""
from __future__ import annotations

from importlib import resources

import numpy as np


def load_reference() -> dict[str, np.ndarray]:
    """The packaged copy of the authors' data, as a dict of arrays (no pickle)."""
    with resources.files("hacob_mj").joinpath("reference/authors.npz").open("rb") as f:
        with np.load(f, allow_pickle=False) as d:
            return {k: d[k] for k in d.files}
