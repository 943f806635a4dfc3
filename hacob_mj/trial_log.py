"""The trial log: one ``.npz`` per trial, written atomically, read without pickle.

Arrays (n = bootstrap + iterations, one row per episode):

- ``m`` (n, motor_dim) float32, ``s`` (n, sensory_dim) float32: what was executed and seen;
- ``babbling_module`` (n,) int16: the module that chose the goal (-1 for the bootstrap;
  1-6 as in docs/model.md#hierarchy; 1 for the flat conditions' single module);
- ``interests`` (n, n_modules) float32: every module's interest after the iteration;
- ``tool_iteration`` (k,) int32, ``tool_goal`` (k, d) float32, ``tool_choice`` (k,) int16:
  each tool choice (2D: by module 4, between modules 3 and 6): the iteration, the goal in
  the chooser's input space (S_object) and the module chosen;
- ``meta``: a JSON string: version, env, condition, seed, iterations, bootstrap,
  config, n, n_tool_choices, complete.

The file is a pure function of (env, condition, seed, iterations, config): it holds no
wall time, host or date, so reruns, resumed suites and any number of workers give the
same bytes. How long a trial took goes beside it, in ``<name>.timing.json``
(``save_timing``, ``read_timing``), and in a suite's manifest.

A file is complete when it loads, its meta says ``complete`` and every array has the
length its meta announces; ``is_complete`` checks exactly that (resume relies on it).

Outside ``hacob_mj.experiment``, which writes trial logs, because trial_summary.py and the
analysis read them too; it imports only fileio.py and run_folder.py.
"""
from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fileio import open_npz, write_atomic, write_json_atomic
from .run_folder import timing_path

ARRAYS = ("m", "s", "babbling_module", "interests", "tool_iteration", "tool_goal", "tool_choice")
# a trial's world revision (``WorldSpec.revision``) is in its meta from 2 on: absent, it is
# the first, which every trial made before revisions were recorded ran on (their bytes stay)
FIRST_REVISION = 1


def world_revision(meta: dict) -> int:
    """The revision of the world a trial's meta says it ran on."""
    return int(meta.get("world_revision", FIRST_REVISION))


def record_world_revision(meta: dict, revision: int) -> None:
    """Note ``revision`` in a trial's meta (nothing for the first: see ``world_revision``)."""
    if revision != FIRST_REVISION:
        meta["world_revision"] = int(revision)


@dataclass
class TrialLog:
    m: np.ndarray
    s: np.ndarray
    babbling_module: np.ndarray
    interests: np.ndarray
    tool_iteration: np.ndarray
    tool_goal: np.ndarray
    tool_choice: np.ndarray
    meta: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.m.shape[0])

    def arrays(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name) for name in ARRAYS}

    def save(self, path: str | os.PathLike) -> Path:
        return save(self, path)


def _normalise(log: TrialLog) -> dict[str, np.ndarray]:
    out = {
        "m": np.asarray(log.m, dtype=np.float32),
        "s": np.asarray(log.s, dtype=np.float32),
        "babbling_module": np.asarray(log.babbling_module, dtype=np.int16),
        "interests": np.asarray(log.interests, dtype=np.float32),
        "tool_iteration": np.asarray(log.tool_iteration, dtype=np.int32),
        "tool_goal": np.asarray(log.tool_goal, dtype=np.float32),
        "tool_choice": np.asarray(log.tool_choice, dtype=np.int16),
    }
    n = out["m"].shape[0]
    for name in ("s", "babbling_module", "interests"):
        if out[name].shape[0] != n:
            raise ValueError(f"trial log: {name} has {out[name].shape[0]} rows, m has {n}")
    k = out["tool_iteration"].shape[0]
    for name in ("tool_goal", "tool_choice"):
        if out[name].shape[0] != k:
            raise ValueError(f"trial log: {name} has {out[name].shape[0]} rows, tool_iteration has {k}")
    return out


def save(log: TrialLog, path: str | os.PathLike) -> Path:
    """Write atomically (temp file + fsync + rename). The bytes depend only on the arrays and the meta (zip timestamps are fixed by numpy's
    writer), so equal trials give equal files.
    """
    arrays = _normalise(log)
    meta = dict(log.meta)
    meta["n"] = int(arrays["m"].shape[0])
    meta["n_tool_choices"] = int(arrays["tool_iteration"].shape[0])
    meta.setdefault("complete", True)
    arrays["meta"] = np.array(json.dumps(meta, sort_keys=True))
    return write_atomic(path, lambda fh: np.savez_compressed(fh, **arrays))


def save_timing(path: str | os.PathLike, wall_time_s: float, **extra) -> Path:
    """Record how long the trial at ``path`` took, beside it (not inside: see above)."""
    return write_json_atomic(timing_path(path), {"wall_time_s": float(wall_time_s), **extra})


def read_timing(trial_file: str | os.PathLike) -> dict | None:
    """Wall and CPU time and host from a trial's timing sidecar (None if it has none)."""
    path = timing_path(trial_file)
    try:
        recorded = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(recorded, dict):
        return None
    return {k: recorded.get(k) for k in ("wall_time_s", "cpu_time_s", "host")}


def load(path: str | os.PathLike) -> TrialLog:
    """Read a trial file (no pickle). Raises ValueError naming the file if it is not a
    complete trial log."""
    path = Path(path)
    try:
        with open_npz(path) as data:
            missing = [name for name in (*ARRAYS, "meta") if name not in data.files]
            if missing:
                raise ValueError(f"{path}: not a trial log (missing {', '.join(missing)})")
            arrays = {name: data[name] for name in ARRAYS}
            meta = json.loads(str(data["meta"]))
    except (OSError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: unreadable trial file ({err})") from err
    log = TrialLog(**arrays, meta=meta)
    if not meta.get("complete", False):
        raise ValueError(f"{path}: trial log is marked incomplete")
    if log.n != meta.get("n") or log.tool_iteration.shape[0] != meta.get("n_tool_choices"):
        raise ValueError(f"{path}: trial log arrays do not have the lengths its meta announces")
    expected = meta.get("bootstrap", 0) + meta.get("iterations", log.n)
    if log.n != expected:
        raise ValueError(f"{path}: {log.n} episodes, expected bootstrap + iterations = {expected}")
    return log


def read_meta(path: str | os.PathLike) -> dict:
    """The meta of a trial file, without reading its arrays (ValueError if unreadable)."""
    path = Path(path)
    try:
        with open_npz(path) as data:
            if "meta" not in data.files:
                raise ValueError(f"{path}: not a trial log (missing meta)")
            return json.loads(str(data["meta"]))
    except (OSError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: unreadable trial file ({err})") from err


def is_complete(path: str | os.PathLike) -> bool:
    try:
        load(path)
    except (ValueError, FileNotFoundError):
        return False
    return True
