"""What runs one trial, in a pool worker process or a Ray task: the worker protocol.

``execute(task, out_dir, trial_ref, on_progress)`` runs the trial function named by
``trial_ref`` and writes the trial file, its timing sidecar and its summary (read back from
the file written, so that it is the summary of the file's float32 values); it never raises for a
failing trial, it returns a result dict (``status`` 'done' or 'failed', ``wall_time_s``,
``cpu_time_s``, ``host``, ``mujoco_warnings`` for a ``Trial``, ``error``, ``traceback``)
that the driver records. The trial
function is named as "module:function" so that another process, or another machine, can
import it.
"""
from __future__ import annotations

import os
import socket
import time
import traceback
from pathlib import Path
from typing import Callable

from .. import trial_log
from ..imports import resolve
from .plan import TrialTask

#: the trial function the executors call. Signature: ``fn(task, on_progress) -> trial``,
#: a ``TrialLog`` or a ``Trial`` (whose ``log`` is saved and whose wall time is recorded);
#: ``on_progress(n)`` reports n more finished episodes.
DEFAULT_TRIAL = "hacob_mj.experiment.worker:learner_trial"
PROGRESS_INTERVAL_S = 0.25


def learner_trial(task: TrialTask, on_progress: Callable[[int], None]):
    """The real trial: ``run_trial`` on the task, its cumulative progress turned into
    increments."""
    from .. import envs
    from .memory import check_trial_memory
    from .trial import run_trial
    # here too, not only in the driver: a Ray node has its own memory
    check_trial_memory(envs.spec(task.world), task.config, task.iterations, "iterations")
    done_so_far = [0]

    def report(done: int, total: int) -> None:
        on_progress(done - done_so_far[0])
        done_so_far[0] = done

    trial = run_trial(task.world, task.condition, task.iterations, task.seed,
                      overrides=dict(task.overrides) or None, on_progress=report)
    if task.label != task.condition:  # a relabelled condition (same name, other overrides)
        trial.log.meta["label"] = task.label
    return trial


def resolve_trial_fn(ref: str) -> Callable:
    return resolve(ref, "trial function")


class ProgressBatcher:
    """Sums the episodes a trial reports and passes them on at most every
    ``PROGRESS_INTERVAL_S`` (a message per episode would cost more than the episode)."""

    def __init__(self, send: Callable[[int], None]):
        self.send, self.pending, self.last = send, 0, time.monotonic()

    def __call__(self, n: int) -> None:
        self.pending += int(n)
        now = time.monotonic()
        if now - self.last >= PROGRESS_INTERVAL_S:
            self.send(self.pending)
            self.pending, self.last = 0, now


def execute(task: TrialTask, out_dir: str | os.PathLike, trial_ref: str,
            on_progress: Callable[[int], None] | None = None) -> dict:
    """Run the trial and write its file; never raises for a failing trial (the error is in
    the result)."""
    t0, cpu0 = time.perf_counter(), time.process_time()
    path = Path(out_dir) / task.relpath
    try:
        if not Path(out_dir).is_dir():
            raise FileNotFoundError(f"output folder {out_dir} is not visible on host "
                                    f"{socket.gethostname()} (a cluster needs a shared filesystem)")
        trial = resolve_trial_fn(trial_ref)(task, on_progress or (lambda n: None))
        # the learner's own time if it measured it, else ours (the sidecar, not the npz)
        wall = float(getattr(trial, "wall_time_s", time.perf_counter() - t0))
        # CPU time: what the trial costs, whatever else the machine was doing meanwhile
        cpu = time.process_time() - cpu0
        getattr(trial, "log", trial).save(path)
        # MuJoCo's warning messages, counted (every one in an episode the world ran again)
        warned = {"mujoco_warnings": int(trial.mujoco_warnings)} if hasattr(trial, "mujoco_warnings") else {}
        trial_log.save_timing(path, wall, cpu_time_s=cpu, host=socket.gethostname(),
                              episodes=task.episodes, **warned)
        # last: a trial is complete with its summary (imported here: it loads scipy)
        from ..trial_summary import write_summary
        write_summary(path)
        return {"status": "done", "wall_time_s": wall, "cpu_time_s": cpu, "host": socket.gethostname(), **warned}
    except Exception as err:  # noqa: BLE001 - reported, the suite goes on
        return {"status": "failed", "wall_time_s": time.perf_counter() - t0,
                "host": socket.gethostname(), "error": f"{type(err).__name__}: {err}",
                "traceback": traceback.format_exc()}
