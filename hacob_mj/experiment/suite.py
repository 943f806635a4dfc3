"""Running a suite: plan its (condition, seed) trials, skip those already done, run the
rest in parallel, keep a manifest.

Layout of a run folder ``DIR``: ``DIR/<label>/trial-<seed>.npz`` (the trial log, a pure
function of its inputs), ``DIR/<label>/trial-<seed>.timing.json`` (wall time, host) and
``DIR/manifest.json`` (the plan and each trial's status, rewritten atomically as trials
finish).

The manifest (``hacob_mj_version``, ``suite``, ``source``, ``world``, ``iterations``,
``seeds``, ``conditions``, ``executor``, ``workers``, ``started_at``, ``updated_at``,
``finished``: every trial attempted; ``counts`` by status; ``trials``: per trial ``file``,
``label``, ``condition``, ``seed``, ``status`` (pending, running, done, failed),
``reused`` (complete from an earlier run), ``wall_time_s``, ``host``, ``error`` and
``traceback``) is for people and tools that follow a run.

Resume relies only on the trial files, never on the manifest: a trial is done when its
file is complete (``log.is_complete``) and its meta says it is the planned trial (world,
condition, seed, iterations, configuration). Files are only ever written whole (temp +
rename), so a run killed at any moment, even with SIGKILL, leaves complete trials or no
file; the temporary files of trials in flight are removed by the next run. A complete file
of a *different* plan (say, other iterations) is never overwritten silently: that is an
error unless ``overwrite`` is given.

Trials run in worker processes started with 'spawn' (MuJoCo and fork do not mix), one BLAS
thread each, or as Ray tasks (``ray_executor``). A trial that raises is reported with its
error and the others go on; a worker that dies (a crash, the OOM killer) fails only its
own trial and is replaced.
"""
from __future__ import annotations

import contextlib
import importlib
import json
import multiprocessing as mp
import os
import socket
import sys
import threading
import time
import traceback
from collections import deque
from dataclasses import dataclass, field
from multiprocessing.connection import wait as mp_wait
from pathlib import Path
from typing import Any, Callable

from .. import THREAD_VARS, __version__
from ..registry import Suite
from . import log as trial_log
from .atomic import write_json_atomic

#: the trial function the executors call, as "module:function" so that it can be named in
#: another process or on another machine. Signature: ``fn(task, on_progress) -> trial``,
#: a ``TrialLog`` or a ``Trial`` (whose ``log`` is saved and whose wall time is recorded);
#: ``on_progress(n)`` reports n more finished episodes.
DEFAULT_TRIAL = "hacob_mj.experiment.suite:learner_trial"

BLAS_VARS = THREAD_VARS
MANIFEST = "manifest.json"
LOCK = ".hacob-mj.lock"
PROGRESS_INTERVAL_S = 0.25


@dataclass(frozen=True)
class TrialTask:
    """One planned trial: everything a worker needs, and nothing else."""
    label: str
    condition: str
    overrides: dict[str, Any]
    world: str
    seed: int
    iterations: int
    episodes: int          # bootstrap + iterations: the rows of the trial log
    config: dict[str, Any] = field(default_factory=dict)  # the condition's full parameters

    @property
    def relpath(self) -> str:
        return f"{self.label}/trial-{self.seed}.npz"


# --- the learner's side -----------------------------------------------------------------

def planned_config(condition: str, overrides: dict) -> dict:
    """The full configuration the learner will record in the trial's meta."""
    from ..agent.conditions import make_condition
    return make_condition(condition, dict(overrides)).as_dict()


def learner_trial(task: TrialTask, on_progress: Callable[[int], None]):
    """The real trial: ``run_trial`` on the task, its cumulative progress turned into
    increments."""
    from .trial import run_trial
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
    module, _, name = ref.partition(":")
    if not module or not name:
        raise ValueError(f"trial function {ref!r}: expected 'module:function'")
    return getattr(importlib.import_module(module), name)


# --- planning and resume -----------------------------------------------------------------

def plan(suite: Suite, config_of: Callable[[str, dict], dict] = planned_config) -> list[TrialTask]:
    """Every (condition, seed) trial of the suite, seed-major so that a partial run has
    trials of every condition."""
    configs = {c.label: config_of(c.name, c.overrides) for c in suite.conditions}
    tasks = []
    for seed in suite.seeds:
        for c in suite.conditions:
            config = configs[c.label]
            bootstrap = int(config.get("bootstrap", 0))
            tasks.append(TrialTask(label=c.label, condition=c.name, overrides=dict(c.overrides),
                                   world=suite.world, seed=seed, iterations=suite.iterations,
                                   episodes=bootstrap + suite.iterations, config=config))
    return tasks


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True)


def inspect_trial(task: TrialTask, out_dir: Path) -> tuple[str, str]:
    """('done' | 'missing' | 'broken' | 'conflict', why). 'conflict' is a complete trial of
    another plan."""
    path = Path(out_dir) / task.relpath
    if not path.exists():
        return "missing", ""
    try:
        meta = trial_log.load(path).meta
    except (ValueError, FileNotFoundError) as err:
        return "broken", str(err)
    planned = {"env": task.world, "condition": task.condition, "label": task.label,
               "seed": task.seed, "iterations": task.iterations, "config": task.config}
    for key, want in planned.items():
        have = meta.get(key, meta.get("condition")) if key == "label" else meta.get(key)
        if _canonical(have) != _canonical(want):
            return "conflict", f"{path}: its {key} is {_canonical(have)[:200]}, planned {_canonical(want)[:200]}"
    return "done", ""


def clean_stale_temporaries(out_dir: Path, labels) -> list[Path]:
    """Remove the temporary files (``.<name>.*.tmp``, see atomic.py) that a killed run left."""
    removed = []
    for folder in [out_dir, *(out_dir / label for label in labels)]:
        if not folder.is_dir():
            continue
        for tmp in folder.glob(".*.tmp"):
            if tmp.is_file():
                tmp.unlink()
                removed.append(tmp)
    return removed


@contextlib.contextmanager
def exclusive_lock(out_dir: Path):
    """One run at a time per output folder (the lock dies with the process, even on
    SIGKILL)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        yield
        return
    fh = open(out_dir / LOCK, "a")
    try:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise ValueError(f"{out_dir}: another hacob-mj run is writing here") from None
        yield
    finally:
        fh.close()


# --- running one trial (in a worker process or a Ray task) -------------------------------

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
        trial_log.save_timing(path, wall, cpu_time_s=cpu, host=socket.gethostname(),
                              episodes=task.episodes)
        return {"status": "done", "wall_time_s": wall, "cpu_time_s": cpu, "host": socket.gethostname()}
    except Exception as err:  # noqa: BLE001 - reported, the suite goes on
        return {"status": "failed", "wall_time_s": time.perf_counter() - t0,
                "host": socket.gethostname(), "error": f"{type(err).__name__}: {err}",
                "traceback": traceback.format_exc()}


def _watch_parent(parent: int) -> None:
    """Exit when the process that started us is gone (killed with SIGKILL, say): an
    orphaned worker would otherwise wait for work forever."""
    while True:
        if os.getppid() != parent:
            os._exit(1)
        time.sleep(0.5)


def _worker_main(conn, out_dir: str, trial_ref: str, parent: int) -> None:
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    state = {"pending": 0, "last": time.monotonic()}

    def on_progress(n: int) -> None:
        state["pending"] += int(n)
        now = time.monotonic()
        if now - state["last"] >= PROGRESS_INTERVAL_S:
            conn.send(("progress", state["pending"]))
            state["pending"], state["last"] = 0, now

    try:
        while True:
            task = conn.recv()
            if task is None:
                return
            state["pending"] = 0
            conn.send(("done", execute(task, out_dir, trial_ref, on_progress)))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        return


# --- the process-pool executor -----------------------------------------------------------

@contextlib.contextmanager
def single_thread_blas():
    """Children started inside inherit one BLAS thread each (a worker per core already
    fills the machine; more threads would only contend)."""
    saved = {var: os.environ.get(var) for var in BLAS_VARS}
    os.environ.update({var: "1" for var in BLAS_VARS})
    try:
        yield
    finally:
        for var, value in saved.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value


class _Worker:
    def __init__(self, ctx, out_dir: Path, trial_ref: str):
        self.conn, child = ctx.Pipe(duplex=True)
        with single_thread_blas():
            self.proc = ctx.Process(target=_worker_main, name="hacob-mj-worker", daemon=True,
                                    args=(child, str(out_dir), trial_ref, os.getpid()))
            self.proc.start()
        child.close()
        self.task: TrialTask | None = None

    def stop(self) -> None:
        with contextlib.suppress(OSError):
            self.conn.send(None)
        self.proc.join(timeout=5)
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(timeout=5)
        self.conn.close()


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def run_processes(tasks: list[TrialTask], out_dir: Path, events, *, workers: int,
                  trial_ref: str = DEFAULT_TRIAL, context: str = "spawn") -> None:
    """Run the tasks in ``workers`` processes; ``events`` gets started(task),
    progress(task, n) and finished(task, result) in this thread."""
    ctx = mp.get_context(context)
    queue = deque(tasks)
    live: list[_Worker] = []

    def give(w: _Worker) -> bool:
        w.task = queue.popleft() if queue else None
        try:
            w.conn.send(w.task)
        except OSError:  # died between two tasks: the task goes back to the queue
            if w.task is not None:
                queue.appendleft(w.task)
            w.task = None
            return False
        if w.task is not None:
            events.started(w.task)
        return True

    def add_worker() -> None:
        w = _Worker(ctx, out_dir, trial_ref)
        live.append(w)
        give(w)

    try:
        for _ in range(max(1, min(workers, len(queue)))):
            add_worker()
        while True:
            busy = [w for w in live if w.task is not None]
            if not busy:
                if not queue:
                    break
                add_worker()
                continue
            ready = mp_wait([w.conn for w in busy] + [w.proc.sentinel for w in busy])
            for w in busy:
                dead = False
                try:
                    while w.task is not None and w.conn.poll():
                        kind, payload = w.conn.recv()
                        if kind == "progress":
                            events.progress(w.task, payload)
                        else:
                            events.finished(w.task, payload)
                            if not give(w):
                                dead = True
                except (EOFError, OSError):
                    dead = True
                if w.proc.sentinel in ready or dead:
                    w.proc.join(timeout=5)
                    if w.proc.is_alive():
                        continue
                    if w.task is not None:
                        events.finished(w.task, {
                            "status": "failed", "wall_time_s": None, "host": socket.gethostname(),
                            "error": f"worker process died (exit code {w.proc.exitcode})"})
                        w.task = None
                    live.remove(w)
                    w.conn.close()
                    if queue:
                        add_worker()
    finally:
        for w in live:
            w.stop()


# --- a whole suite -----------------------------------------------------------------------

def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


@dataclass
class SuiteOutcome:
    out_dir: Path
    manifest: Path
    planned: int
    reused: int
    done: int
    failed: list[tuple[TrialTask, dict]]
    wall_time_s: float
    files: list[Path]          # the planned trial files (the report covers these, no others)

    @property
    def ok(self) -> bool:
        return not self.failed and self.reused + self.done == self.planned


class _Tracker:
    """Keeps the manifest and the overall progress bar up to date."""

    def __init__(self, suite: Suite, tasks, states, out_dir: Path, *, executor: str,
                 workers, progress: bool, echo: Callable[[str], None]):
        self.out_dir = out_dir
        self.path = out_dir / MANIFEST
        self.echo = echo
        self.entries = {}
        for task in tasks:
            state, _ = states[task.relpath]
            entry = {"file": task.relpath, "label": task.label, "condition": task.condition,
                     "seed": task.seed, "status": "done" if state == "done" else "pending"}
            if state == "done":
                entry["reused"] = True
                timing = trial_log.timing_path(out_dir / task.relpath)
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
        todo = [t for t in tasks if states[t.relpath][0] != "done"]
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


def run_suite(suite: Suite, out_dir: str | os.PathLike, *, workers: int | None = None,
              executor: str = "process", address: str | None = None,
              trial_ref: str | None = None, progress: bool = True, overwrite: bool = False,
              config_of: Callable[[str, dict], dict] = planned_config,
              echo: Callable[[str], None] | None = None) -> SuiteOutcome:
    """Run what is left of the suite into ``out_dir``. Raises ValueError before running
    anything if the folder holds complete trials of another plan (unless ``overwrite``)."""
    echo = echo or (lambda text: print(text, file=sys.stderr))
    trial_ref = trial_ref or DEFAULT_TRIAL
    if executor not in ("process", "ray"):
        raise ValueError(f"unknown executor {executor!r} (process or ray)")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"--workers must be a positive integer, got {workers!r}")
    out_dir = Path(out_dir).resolve()
    tasks = plan(suite, config_of)
    t0 = time.perf_counter()
    with exclusive_lock(out_dir):
        clean_stale_temporaries(out_dir, [c.label for c in suite.conditions])
        states = {t.relpath: inspect_trial(t, out_dir) for t in tasks}
        conflicts = [why for state, why in states.values() if state == "conflict"]
        if conflicts and not overwrite:
            raise ValueError(f"{out_dir}: {len(conflicts)} complete trial file(s) of another plan, "
                             f"e.g. {conflicts[0]}; use another --out, or --overwrite to replace them")
        broken = [why for state, why in states.values() if state == "broken"]
        if broken:
            echo(f"{len(broken)} broken trial file(s) will be rerun, e.g. {broken[0]}")
        todo = [t for t in tasks if states[t.relpath][0] != "done"]
        reused = len(tasks) - len(todo)
        if reused:
            echo(f"{reused} of {len(tasks)} trials already complete in {out_dir}: skipped")
        n_workers = workers if workers is not None else (None if executor == "ray" else available_cores())
        tracker = _Tracker(suite, tasks, states, out_dir, executor=executor, workers=n_workers,
                           progress=progress, echo=echo)
        try:
            if todo and executor == "process":
                run_processes(todo, out_dir, tracker, workers=n_workers, trial_ref=trial_ref)
            elif todo:
                from .ray_executor import run_ray
                run_ray(todo, out_dir, tracker, address=address, workers=n_workers, trial_ref=trial_ref)
        finally:
            tracker.close()
    done = tracker.n_finished - len(tracker.failed)
    return SuiteOutcome(out_dir=out_dir, manifest=tracker.path, planned=len(tasks), reused=reused,
                        done=done, failed=tracker.failed, wall_time_s=time.perf_counter() - t0,
                        files=[out_dir / t.relpath for t in tasks])
