"""The trial summary file format: everything the report needs from one trial, in kilobytes.

A trial file of the paper's length is 6.9-8.7 MB, its summary 5-40 kB (measured on seed 15
of the six conditions, 100 000 iterations of the kinematic world on the forestier2017 DMP:
H-P-AMB 8.6 MB and 39 kB), so a study's trial files stay out of git; their summaries are
committed instead (``results/<study>/summaries``) and the report is regenerated from them
alone. A summary is one ``.npz`` of small arrays plus a JSON ``meta``, read with
``allow_pickle=False`` and written atomically, named after its trial
(``run_folder.summary_path``). This module reads and writes the format; trial_summary.py
makes a summary from a trial log. Arrays (bins = episodes // 100, the incomplete last bin
left out as the behaviour curves leave it):

- ``behaviour`` (bins, 3) uint8: hand / stick / object episodes per 100-episode bin;
- ``modules`` (bins, 1 + modules) uint8: the babbling module per bin, column 0 the
  bootstrap (-1), then ``meta["spec"]["module_columns"][1:]``;
- ``interests`` (bins, modules) float32: every module's interest after episode 100 b + 100;
- ``checkpoints`` (c,) int64, ``exploration`` (c, measures) int32: each exploration measure
  (``meta["spec"]["measures"]``) within the first ``checkpoints[j]`` episodes (every 1 000
  episodes, and the last);
- ``ball_cells`` (k,) int32, ``ball_counts`` (k,) int32: final ball positions binned on the
  exploration grid (flat cell index, ``exploration.grid_cells``), Fig. 3;
- ``tool_cells`` (k,) int32, ``tool_counts`` (k, options) int32: the tool-choice map
  binned on the same grid, per option of ``meta["spec"]["tool_options"]``, Fig. 6.

``meta``: ``format``, ``format_version``; ``made_by`` (the package version that wrote the
summary); ``trial``: the trial file's name and its meta (version, world and its revision,
condition, label, seed, iterations, bootstrap, configuration: the trial's identity,
``identity``); ``spec``:
the bin, categories, measures, grid, module columns and names, tool options; ``late``:
the behaviour counts of the last 20 % of iterations; ``no_box_first``: the first episode
whose ball reached no box (the authors' box count includes "none"); ``abrupt_changes`` and
``waves`` (the verdict and the rule's parameters: informative only, the report recomputes
both from ``behaviour``, so a changed rule needs no new summaries); ``timing``: wall and CPU
time and host, from the trial's timing sidecar (null if it had none).
"""
from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fileio import open_npz, write_atomic
from .trial_log import world_revision

FORMAT = "hacob-mj trial summary"
FORMAT_VERSION = 1
ARRAYS = ("behaviour", "modules", "interests", "checkpoints", "exploration", "ball_cells", "ball_counts",
          "tool_cells", "tool_counts")
DTYPES = {"behaviour": np.uint8, "modules": np.uint8, "interests": np.float32, "checkpoints": np.int64,
          "exploration": np.int32, "ball_cells": np.int32, "ball_counts": np.int32, "tool_cells": np.int32,
          "tool_counts": np.int32}
# what makes two trials the same trial (a trial is a pure function of these)
IDENTITY = ("version", "env", "world_revision", "dmp", "condition", "label", "seed", "iterations", "bootstrap",
            "config")


@dataclass
class Summary:
    meta: dict
    arrays: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]


def identity(trial_meta: dict) -> str:
    """The trial's identity as canonical JSON (an absent label is the condition, an absent
    world revision the first: ``trial_log.world_revision``)."""
    meta = dict(trial_meta)
    meta.setdefault("label", meta.get("condition"))
    meta["world_revision"] = world_revision(meta)
    return json.dumps({k: meta.get(k) for k in IDENTITY}, sort_keys=True)


def save(summary: Summary, path: str | os.PathLike) -> Path:
    """Write atomically; the bytes depend only on the arrays and the meta."""
    arrays = {name: np.ascontiguousarray(summary.arrays[name], dtype=DTYPES[name]) for name in ARRAYS}
    arrays["meta"] = np.array(json.dumps(summary.meta, sort_keys=True))
    _check(arrays, summary.meta, Path(path))
    return write_atomic(path, lambda fh: np.savez_compressed(fh, **arrays))


def load(path: str | os.PathLike) -> Summary:
    """Read a summary (no pickle); ValueError naming the file if it is not a whole
    summary of a version this package reads."""
    path = Path(path)
    try:
        with open_npz(path, "trial summary") as data:
            if "meta" not in data.files:
                raise ValueError(f"{path}: not a trial summary (no meta)")
            meta = json.loads(str(data["meta"]))
            if not isinstance(meta, dict) or meta.get("format") != FORMAT:
                raise ValueError(f"{path}: not a trial summary (format {meta.get('format') if isinstance(meta, dict) else meta!r})")
            if meta.get("format_version") != FORMAT_VERSION:
                raise ValueError(f"{path}: summary format version {meta.get('format_version')!r}; this package "
                                 f"reads version {FORMAT_VERSION} (hacob-mj summarize rewrites it from the trial file)")
            missing = [name for name in ARRAYS if name not in data.files]
            if missing:
                raise ValueError(f"{path}: summary lacks {', '.join(missing)}")
            arrays = {name: data[name] for name in ARRAYS}
    except (OSError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: unreadable summary file ({err})") from err
    _check(arrays, meta, path)
    return Summary(meta=meta, arrays=arrays)


def up_to_date(summary_file: str | os.PathLike, trial_meta: dict) -> bool:
    """Whether ``summary_file`` is a readable summary of the trial whose meta is given."""
    try:
        summary = load(summary_file)
    except (ValueError, FileNotFoundError):
        return False
    return identity(summary.meta["trial"]) == identity(trial_meta)


def _check(arrays: dict, meta: dict, path: Path) -> None:
    """Shapes agree with each other and with the meta."""
    try:
        n, spec = int(meta["trial"]["n"]), meta["spec"]
        bins = n // int(spec["bin"])
        want = {"behaviour": (bins, len(spec["categories"])), "modules": (bins, len(spec["module_columns"])),
                "interests": (bins, len(spec["module_names"])),
                "exploration": (arrays["checkpoints"].shape[0], len(spec["measures"])),
                "tool_counts": (arrays["tool_cells"].shape[0], len(spec["tool_options"])),
                "ball_counts": arrays["ball_cells"].shape}
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f"{path}: summary meta is incomplete ({err!r})") from None
    for name, shape in want.items():
        if tuple(arrays[name].shape) != tuple(shape):
            raise ValueError(f"{path}: summary array {name} has shape {arrays[name].shape}, its meta says {shape}")
    cp = arrays["checkpoints"]
    if cp.ndim != 1 or cp.size == 0 or cp[-1] != n or np.any(np.diff(cp) <= 0):
        raise ValueError(f"{path}: summary checkpoints must increase to the trial's {n} episodes")
