"""Following a run: the manifest file and the progress bar, kept up to date from the
executor's events (started, progress, finished).

The manifest ``DIR/manifest.json`` (``run_folder.MANIFEST``; ``hacob_mj_version``,
``suite``, ``source``, ``world``, ``iterations``, ``seeds``, ``conditions``, ``executor``,
``workers``, ``started_at``, ``updated_at``, ``finished``: every trial attempted;
``counts`` by status; ``trials``: per trial ``file``, ``label``, ``condition``, ``seed``,
``status`` (pending, running, done, failed), ``reused`` (complete from an earlier run),
``wall_time_s``, ``cpu_time_s``, ``host``, ``error`` and ``traceback``) is for people and
tools that follow a run; it is rewritten atomically as trials finish. Resume never reads
it (plan.py).
"""
from __future__ import annotations

import contextlib
import json
import sys
import time
from pathlib import Path
from typing import Callable

from ..version import __version__
from ..fileio import write_json_atomic
from ..run_folder import MANIFEST, timing_path
from .plan import DONE, TrialTask
from .suite_file import Suite


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


class Tracker:
    """Keeps the manifest and the overall progress bar up to date."""

    def __init__(self, suite: Suite, tasks, states, out_dir: Path, *, executor: str,
                 workers, progress: bool, echo: Callable[[str], None]):
        self.out_dir = out_dir
        self.path = out_dir / MANIFEST
        self.echo = echo
        self.entries = {}
        for task in tasks:
            state, why = states[task.relpath]
            entry = {"file": task.relpath, "label": task.label, "condition": task.condition,
                     "seed": task.seed, "status": "done" if state in DONE else "pending"}
            if state == "summarised":           # its summary elsewhere; no file here
                entry.update({"reused": True, "summarised_in": why})
            elif state == "done":
                entry["reused"] = True
                timing = timing_path(out_dir / task.relpath)
                with contextlib.suppress(OSError, ValueError, KeyError, TypeError):
                    recorded = json.loads(timing.read_text())
                    entry.update({k: recorded[k] for k in ("wall_time_s", "cpu_time_s", "host")
                                  if k in recorded})
            self.entries[task.relpath] = entry
        self.head = {
            "hacob_mj_version": __version__, "suite": suite.name, "source": str(suite.path),
            "world": suite.world, "iterations": suite.iterations, "seeds": list(suite.seeds),
            "conditions": [c.as_dict() for c in suite.conditions], "executor": executor,
            "workers": workers, "started_at": _now(),
        }
        todo = [t for t in tasks if states[t.relpath][0] not in DONE]
        self.n_todo = len(todo)
        self.n_finished = 0
        self.failed: list[tuple[TrialTask, dict]] = []
        self.credited: dict[str, int] = {}
        self.bar = None
        if progress and todo:
            from tqdm import tqdm
            # in a log file (not a terminal) one line every 30 s rather than a stream of them
            interval = 0.5 if sys.stderr.isatty() else 30.0
            self.bar = tqdm(total=sum(t.episodes for t in todo), unit="it", unit_scale=True,
                            desc=suite.name, dynamic_ncols=True, smoothing=0.1,
                            mininterval=interval, maxinterval=max(10.0, interval))
            self._postfix()
        self.write(finished=False)

    def say(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text)
        else:
            self.echo(text)

    def _postfix(self) -> None:
        if self.bar is not None:
            text = f"trials {self.n_finished}/{self.n_todo}"
            if self.failed:
                text += f", {len(self.failed)} failed"
            self.bar.set_postfix_str(text, refresh=False)

    def started(self, task: TrialTask) -> None:
        self.entries[task.relpath]["status"] = "running"

    def progress(self, task: TrialTask, n: int) -> None:
        n = max(0, min(int(n), task.episodes - self.credited.get(task.relpath, 0)))
        self.credited[task.relpath] = self.credited.get(task.relpath, 0) + n
        if self.bar is not None and n:
            self.bar.update(n)

    def finished(self, task: TrialTask, result: dict) -> None:
        self.progress(task, task.episodes)  # the rest of the trial, whatever was reported
        self.n_finished += 1
        entry = self.entries[task.relpath]
        entry.update({k: v for k, v in result.items() if k != "traceback"})
        entry["reused"] = False
        if result["status"] != "done":
            entry["traceback"] = result.get("traceback", "")
            self.failed.append((task, result))
            self.say(f"FAILED {task.relpath} ({task.condition}, seed {task.seed}): {result['error']}")
        self._postfix()
        self.write(finished=False)

    def write(self, finished: bool) -> None:
        counts = {}
        for entry in self.entries.values():
            counts[entry["status"]] = counts.get(entry["status"], 0) + 1
        doc = dict(self.head, updated_at=_now(), finished=finished, counts=counts,
                   trials=list(self.entries.values()))
        write_json_atomic(self.path, doc)

    def close(self) -> None:
        for entry in self.entries.values():
            if entry["status"] == "running":  # interrupted
                entry["status"] = "pending"
        if self.bar is not None:
            self.bar.close()
        # finished: every planned trial was attempted (an interrupted run is not)
        self.write(finished=all(e["status"] != "pending" for e in self.entries.values()))
