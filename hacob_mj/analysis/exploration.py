"""Exploration measures (docs/model.md#measures): cells of a grid reached by final positions,
and the number of distinct boxes reached; totals and as a function of iterations.

The positions' indices in the outcome, the grid's bounds and size come from the world's
spec, so a 3-D world (other indices, a grid over its table) is measured by the same code.
"""
from __future__ import annotations

import numpy as np

from ..envs.spec import WorldSpec

BOX = "box"


def grid_cells(x: np.ndarray, y: np.ndarray, bounds, cells: int) -> np.ndarray:
    """Flat cell index of each point in a ``cells`` x ``cells`` grid over ``bounds``
    (xmin, xmax, ymin, ymax). Points on or past an edge count in the edge cell (outcomes
    are clipped to the bounds, so the upper edge is reachable)."""
    xmin, xmax, ymin, ymax = bounds
    if not (xmax > xmin and ymax > ymin) or cells < 1:
        raise ValueError(f"grid_cells: bad grid bounds {bounds} or size {cells}")
    ix = np.clip(np.floor((np.asarray(x, float) - xmin) / (xmax - xmin) * cells), 0, cells - 1)
    iy = np.clip(np.floor((np.asarray(y, float) - ymin) / (ymax - ymin) * cells), 0, cells - 1)
    return (ix * cells + iy).astype(np.int64)


def _first_visits(keys: np.ndarray) -> np.ndarray:
    """Sorted episode indices at which a key is seen for the first time."""
    _, first = np.unique(keys, return_index=True)
    return np.sort(first)


def _keys(s: np.ndarray, spec: WorldSpec) -> dict[str, np.ndarray | None]:
    keys: dict[str, np.ndarray | None] = {}
    for name, (ix, iy) in spec.exploration.items():
        keys[name] = grid_cells(s[:, ix], s[:, iy], spec.exploration_bounds, spec.exploration_cells)
    if spec.box_index is not None:
        box = np.rint(s[:, spec.box_index]).astype(np.int64)
        keys[BOX] = np.where(box > 0, box, -1)   # -1: no box; not counted
    return keys


def exploration(s: np.ndarray, spec: WorldSpec) -> dict[str, int]:
    """Total exploration of a trial's outcomes ``s`` (n, d): cells per position, boxes
    (the last point of ``exploration_curves``)."""
    return {name: int(c[-1]) for name, c in exploration_curves(s, spec, [len(s)]).items()}


def exploration_curves(s: np.ndarray, spec: WorldSpec, at: np.ndarray) -> dict[str, np.ndarray]:
    """Exploration reached within the first ``at[j]`` episodes, for each measure."""
    s = np.asarray(s)
    at = np.asarray(at)
    out = {}
    for name, keys in _keys(s, spec).items():
        first = _first_visits(keys)
        if name == BOX:
            first = first[keys[first] >= 0]
        out[name] = np.searchsorted(first, at, side="left").astype(np.int64)
    return out
