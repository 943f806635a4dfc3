"""A trial log made into its summary (summary_file.py): the one place where a trial's
measures are taken from its outcomes, whether the report reads trial files or summaries.
Any complete trial has a summary; the report needs trials of at least ``MIN_EPISODES``
(``check_length``).

``summary_of(log)`` needs only the log and its world's spec (no simulator). ``write_summary``
writes the summary of a trial file beside it (or elsewhere), with the wall and CPU time
of its timing sidecar. Between the two sides on purpose: the runner (experiment) writes a
summary after each trial and the analysis makes one from a trial file that has none, each
without importing the other; this module uses the analysis's per-trial measures only.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from . import envs
from . import summary_file as sfile
from . import trial_log
from .analysis import waves
from .analysis.abrupt import trial_abrupt_changes
from .analysis.behaviour import BIN, CATEGORIES, behaviour
from .analysis.exploration import exploration_curves, grid_cells
from .analysis.tools import interests_over_time, tool_choice_map
from .run_folder import summary_path
from .version import __version__

CHECKPOINT = 1000           # episodes between exploration checkpoints (and the last episode)
LATE_FRACTION = 0.2         # "late": the last 20 % of iterations
MIN_EPISODES = 2 * BIN      # the waves rule needs two points of the behaviour curves
BOOTSTRAP_COLUMN = -1       # the babbling module of a bootstrap episode


class UnusableTrial(ValueError):
    """A readable trial file the measures cannot use (too short, unknown world, outcomes
    of another shape): the report names it. Any other error while measuring is a bug and
    is not caught."""


def _per_bin(values: np.ndarray, columns, bins: int) -> np.ndarray:
    """How often each of ``columns`` occurs in each complete bin of BIN values."""
    binned = np.asarray(values)[: bins * BIN].reshape(bins, BIN)
    return np.stack([(binned == c).sum(axis=1) for c in columns], axis=1).astype(np.uint8)


def _histogram(cells: np.ndarray, groups: np.ndarray, n_groups: int) -> tuple[np.ndarray, np.ndarray]:
    """Sparse 2-D histogram: the cells hit, and per cell the count of each group."""
    keys = cells.astype(np.int64) * n_groups + groups
    uniq, counts = np.unique(keys, return_counts=True)
    hit = np.unique(uniq // n_groups)
    table = np.zeros((hit.size, n_groups), dtype=np.int64)
    table[np.searchsorted(hit, uniq // n_groups), uniq % n_groups] = counts
    return hit, table


def summary_of(log: trial_log.TrialLog, path: str | os.PathLike = "<trial>",
               timing: dict | None = None) -> sfile.Summary:
    """The summary of one trial (``path`` names it in errors and in the summary)."""
    path = Path(path)
    meta = log.meta
    for key in ("env", "condition"):
        if key not in meta:
            raise UnusableTrial(f"{path}: trial meta has no {key!r}")
    try:
        spec = envs.spec(meta["env"])
    except (KeyError, ValueError) as err:      # an unknown world, or one that cannot be imported
        raise UnusableTrial(f"{path}: {err.args[0]}") from None
    s = np.asarray(log.s)
    if s.ndim != 2 or s.shape[1] != spec.sensory_dim:
        raise UnusableTrial(f"{path}: outcomes have shape {s.shape}, world {spec.name!r} has {spec.sensory_dim} dims")
    n = log.n
    if n < 1:
        raise UnusableTrial(f"{path}: a trial of no episodes")
    bins = n // BIN
    codes = behaviour(s, spec.behaviour)
    counts = _per_bin(codes, range(len(CATEGORIES)), bins)

    babbling = np.asarray(log.babbling_module)
    numbers = [int(x) for x in meta.get("modules") or sorted(set(np.unique(babbling).tolist()) - {BOOTSTRAP_COLUMN})]
    stray = sorted(set(np.unique(babbling).tolist()) - {BOOTSTRAP_COLUMN, *numbers})
    if stray:
        raise UnusableTrial(f"{path}: babbling modules {stray} are not among the trial's modules {numbers}")
    interests = interests_over_time(log, spec, every=BIN)

    checkpoints = np.unique(np.r_[np.arange(0, n, CHECKPOINT), n]).astype(np.int64)
    curves = exploration_curves(s, spec, checkpoints)
    ix, iy = spec.exploration["object"]
    grid = {"bounds": list(spec.exploration_bounds), "cells": int(spec.exploration_cells)}
    ball = grid_cells(s[:, ix], s[:, iy], spec.exploration_bounds, spec.exploration_cells)
    ball_cells, ball_counts = np.unique(ball, return_counts=True)
    tools = tool_choice_map(log, spec)
    goal = tools["goal"]
    if tools["options"] and goal.ndim == 2 and goal.shape[1] >= 2:
        tool_cells, tool_counts = _histogram(
            grid_cells(goal[:, 0], goal[:, 1], spec.exploration_bounds, spec.exploration_cells),
            tools["tool"], len(tools["options"]))
    else:                                   # a world without tool choice (or 1-D goals)
        tool_cells, tool_counts = np.zeros(0, np.int64), np.zeros((0, len(tools["options"])), np.int64)

    iterations = int(meta.get("iterations", n))
    late = max(1, int(round(iterations * LATE_FRACTION)))
    no_box = np.flatnonzero(np.rint(s[:, spec.box_index]) <= 0) if spec.box_index is not None else np.zeros(0)
    pct = counts.T * (100.0 / BIN)
    centres = (np.arange(bins) + 0.5) * BIN
    trial = {k: v for k, v in meta.items() if k != "complete"}
    trial["file"] = path.name
    trial["n"] = n
    summary_meta = {
        "format": sfile.FORMAT, "format_version": sfile.FORMAT_VERSION, "made_by": __version__,
        "trial": trial,
        "spec": {"bin": BIN, "categories": list(CATEGORIES), "checkpoint": CHECKPOINT, "measures": list(curves),
                 "grid": grid, "module_columns": [BOOTSTRAP_COLUMN] + numbers,
                 "module_names": interests["names"], "tool_options": [int(o) for o in tools["options"]],
                 "interests_every": BIN},
        "late": {"fraction": LATE_FRACTION, "episodes": late,
                 "counts": np.bincount(codes[-late:], minlength=len(CATEGORIES)).tolist()},
        "no_box_first": int(no_box[0]) if no_box.size else None,
        "abrupt_changes": trial_abrupt_changes(pct),
        # None: too short to judge (the report refuses it, check_length)
        "waves": {**waves.criteria(centres, *pct), "rule": waves.rule_parameters()} if bins >= 2 else None,
        "timing": timing,
    }
    arrays = {
        "behaviour": counts,
        "modules": _per_bin(babbling, [BOOTSTRAP_COLUMN] + numbers, bins),
        "interests": interests["interests"][:bins],
        "checkpoints": checkpoints,
        "exploration": np.stack([curves[m] for m in curves], axis=1),
        "ball_cells": ball_cells, "ball_counts": ball_counts,
        "tool_cells": tool_cells, "tool_counts": tool_counts,
    }
    # exactly what save + load give back, so that a report from trial files and one from
    # their summaries see the same values
    return sfile.Summary(meta=json.loads(json.dumps(summary_meta, sort_keys=True)),
                         arrays={k: np.asarray(v, dtype=sfile.DTYPES[k]) for k, v in arrays.items()})


def check_length(n: int, path) -> None:
    """UnusableTrial unless a trial of ``n`` episodes is long enough for the measures."""
    if n < MIN_EPISODES:
        raise UnusableTrial(f"{path}: too short to analyse: {n} episodes, the measures need at least "
                            f"{MIN_EPISODES} (two bins of {BIN} for the behaviour curves)")


def write_summary(trial_file: str | os.PathLike, log: trial_log.TrialLog | None = None,
                  dest: str | os.PathLike | None = None) -> Path:
    """Write the summary of ``trial_file`` (read unless ``log`` is given) to ``dest``
    (default: beside it, ``run_folder.summary_path``)."""
    trial_file = Path(trial_file)
    log = trial_log.load(trial_file) if log is None else log
    summary = summary_of(log, trial_file, timing=trial_log.read_timing(trial_file))
    return sfile.save(summary, summary_path(trial_file) if dest is None else dest)
