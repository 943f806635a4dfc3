"""The same trials as Ray tasks, on an existing cluster (``address``) or a local Ray.

Each task runs ``worker.execute`` on whichever node Ray picks and writes its trial file
straight into the output folder, which must therefore be the same path on every node (a
shared filesystem; a task that cannot see it fails with a message saying so). The driver
keeps the manifest and the progress bar, as with the process pool. Ray is optional:
``pip install 'hacob-mj[ray]'``.
"""
from __future__ import annotations

from pathlib import Path

from ..threads import THREAD_VARS
from .plan import TrialTask
from .worker import DEFAULT_TRIAL, ProgressBatcher, execute

POLL_S = 0.5


def _import_ray():
    try:
        import ray
    except ImportError as err:
        raise ValueError("--executor ray needs Ray: pip install 'hacob-mj[ray]'") from err
    return ray


def _remote_trial(task: TrialTask, out_dir: str, trial_ref: str, sink) -> dict:
    return execute(task, out_dir, trial_ref, ProgressBatcher(lambda n: sink.add.remote(task.relpath, n)))


class _ProgressSink:
    """Collects the episodes the tasks report, for the driver's progress bar."""

    def __init__(self):
        self.counts: dict[str, int] = {}

    def add(self, key: str, n: int) -> None:
        self.counts[key] = self.counts.get(key, 0) + n

    def take(self) -> dict[str, int]:
        counts, self.counts = self.counts, {}
        return counts


def run_ray(tasks: list[TrialTask], out_dir: Path, events, *, address: str | None = None,
            workers: int | None = None, trial_ref: str = DEFAULT_TRIAL) -> None:
    """Run the tasks on Ray (one CPU each); at most ``workers`` in flight when given.
    Without ``address`` and with no Ray already initialised, a local Ray is started (with
    ``workers`` CPUs) and shut down afterwards."""
    ray = _import_ray()
    started_here = False
    if not ray.is_initialized():
        env = {"env_vars": {var: "1" for var in THREAD_VARS}}
        if address:
            ray.init(address=address, runtime_env=env)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, runtime_env=env)
        started_here = True
    try:
        remote = ray.remote(num_cpus=1)(_remote_trial)
        sink = ray.remote(num_cpus=0)(_ProgressSink).remote()
        by_key = {t.relpath: t for t in tasks}
        queue = list(reversed(tasks))
        in_flight: dict = {}
        limit = workers or len(tasks)

        def drain_progress():
            for key, n in ray.get(sink.take.remote()).items():
                events.progress(by_key[key], n)

        while queue or in_flight:
            while queue and len(in_flight) < limit:
                task = queue.pop()
                in_flight[remote.remote(task, str(out_dir), trial_ref, sink)] = task
                events.started(task)
            done, _ = ray.wait(list(in_flight), num_returns=1, timeout=POLL_S)
            drain_progress()
            for ref in done:
                task = in_flight.pop(ref)
                try:
                    result = ray.get(ref)
                except Exception as err:  # noqa: BLE001 - a lost worker or node
                    result = {"status": "failed", "wall_time_s": None, "host": None,
                              "error": f"Ray task failed: {type(err).__name__}: {err}"}
                events.finished(task, result)
    finally:
        if started_here:
            ray.shutdown()
