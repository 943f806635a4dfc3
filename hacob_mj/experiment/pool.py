"""The process-pool executor: trials in local worker processes, one at a time each.

Workers are started with 'spawn' (MuJoCo and fork do not mix), with one BLAS thread each
(a worker per core already fills the machine). The driver sends a task down a pipe, the
worker answers ('progress', n) messages and one ('done', result) (``worker.execute``). A
worker that dies (a crash, the OOM killer) fails only its own trial and is replaced; a
worker whose driver is gone (killed with SIGKILL) exits by itself.
"""
from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import socket
import threading
import time
from collections import deque
from multiprocessing.connection import wait as mp_wait
from pathlib import Path

from ..threads import THREAD_VARS
from .plan import TrialTask
from .worker import DEFAULT_TRIAL, ProgressBatcher, execute


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


@contextlib.contextmanager
def single_thread_blas():
    """Children started inside inherit one BLAS thread each (a worker per core already
    fills the machine; more threads would only contend)."""
    saved = {var: os.environ.get(var) for var in THREAD_VARS}
    os.environ.update({var: "1" for var in THREAD_VARS})
    try:
        yield
    finally:
        for var, value in saved.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value


def _watch_parent(parent: int) -> None:
    """Exit when the process that started us is gone (killed with SIGKILL, say): an
    orphaned worker would otherwise wait for work forever."""
    while True:
        if os.getppid() != parent:
            os._exit(1)
        time.sleep(0.5)


def _worker_main(conn, out_dir: str, trial_ref: str, parent: int) -> None:
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    try:
        conn.send(("ready", None))           # the main module was imported again: see _startup_failure
        while True:
            task = conn.recv()
            if task is None:
                return
            progress = ProgressBatcher(lambda n: conn.send(("progress", n)))
            conn.send(("done", execute(task, out_dir, trial_ref, progress)))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        return


def _startup_failure(exitcode) -> str:
    """Why a worker died before it could take a trial. A 'spawn' worker first imports the
    parent's main module again; a script that starts a suite at its top level (no
    ``if __name__ == "__main__":``) starts it again there, and the worker dies."""
    import __main__
    script = getattr(__main__, "__file__", None)
    text = f"worker process died while starting, before running any trial (exit code {exitcode})"
    if script:
        text += (f": worker processes start by importing the main module {script} again ('spawn'); if it "
                 "runs a suite, or anything else, at its top level, put that under "
                 "`if __name__ == \"__main__\":` (docs/extending.md); the worker's own error is on stderr")
    return text


class _Worker:
    def __init__(self, ctx, out_dir: Path, trial_ref: str):
        self.conn, child = ctx.Pipe(duplex=True)
        with single_thread_blas():
            self.proc = ctx.Process(target=_worker_main, name="hacob-mj-worker", daemon=True,
                                    args=(child, str(out_dir), trial_ref, os.getpid()))
            self.proc.start()
        child.close()
        self.task: TrialTask | None = None
        self.ready = False                   # it said so: it got past importing the main module

    def stop(self) -> None:
        with contextlib.suppress(OSError):
            self.conn.send(None)
        self.proc.join(timeout=5)
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(timeout=5)
        self.conn.close()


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
                        if kind == "ready":
                            w.ready = True
                        elif kind == "progress":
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
                        error = f"worker process died (exit code {w.proc.exitcode})" if w.ready else \
                            _startup_failure(w.proc.exitcode)
                        events.finished(w.task, {
                            "status": "failed", "wall_time_s": None, "host": socket.gethostname(),
                            "error": error})
                        w.task = None
                    live.remove(w)
                    w.conn.close()
                    if queue:
                        add_worker()
    finally:
        for w in live:
            w.stop()
