"""Running a suite: plan its (condition, seed) trials, skip those already done, run the
rest in parallel, keep a manifest.

The files a run writes into its folder, and their names: run_folder.py.

The pieces, one job each: ``plan`` (the trials, and which are done: resume relies on the
files only), ``lock`` (one run per folder), ``worker`` (what runs one trial and writes its
file), ``pool`` and ``ray_executor`` (where trials run), ``manifest`` (the manifest and
the progress bar). A trial that raises is reported with its error and the others go on;
a killed run loses at most the trials in flight, and the next run skips what is complete.
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from .. import envs
from ..fileio import check_folder
from .lock import exclusive_lock
from .manifest import Tracker
from .plan import DONE, TrialTask, clean_stale_temporaries, inspect_summary, inspect_trial, plan, planned_config
from .pool import available_cores, run_processes
from .suite_file import Suite
from .worker import DEFAULT_TRIAL


def _summarise(tasks, states, out_dir: Path, progress: bool, echo) -> None:
    """Write the summaries of the complete trials that lack one (a run killed between a
    trial file and its summary; trials run before summaries existed). A summary that cannot
    be written leaves its trial to run again, where its error is reported."""
    todo = [t for t in tasks if states[t.relpath][0] == "unsummarised"]
    if not todo:
        return
    from ..trial_summary import write_summary    # lazily, as worker.py
    echo(f"{len(todo)} complete trial(s) without their summary: writing the summaries from the trial files")
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), unit="trial", desc="summaries")
    try:
        for task in todo:
            try:
                write_summary(out_dir / task.relpath)
                states[task.relpath] = ("done", "")
            except ValueError as err:
                echo(f"cannot summarise {task.relpath} ({err}): it runs again")
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()


def _summarised_elsewhere(tasks, states, folders) -> int:
    """Mark the planned trials missing here whose summaries ``folders`` hold as
    'summarised' (``plan.inspect_summary``); refuse one whose place holds another trial's
    summary. Returns how many."""
    conflicts, n = [], 0
    for task in tasks:
        if states[task.relpath][0] != "missing":
            continue
        for folder in folders:
            state, why = inspect_summary(task, Path(folder))
            if state == "conflict":
                conflicts.append(why)
            elif state == "summarised":
                states[task.relpath] = (state, why)
                n += 1
                break
    if conflicts:
        raise ValueError(f"{len(conflicts)} summary file(s) in --skip-summarized folders are not of this plan's "
                         f"trials, e.g. {conflicts[0]}; run without --skip-summarized, or name the study's own folders")
    return n


def _check_memory(suite: Suite, todo, workers: int) -> None:
    """Refuse before any trial starts if the trials that run at once cannot have their
    logs in memory here (each would fail alone, after its setup)."""
    from .memory import check_trial_memory, log_bytes
    spec = envs.spec(suite.world)
    biggest = max(todo, key=lambda t: log_bytes(spec, t.episodes, t.config.get("architecture") == "flat"))
    check_trial_memory(spec, biggest.config, biggest.iterations, "iterations", at_once=min(workers, len(todo)))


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


def run_suite(suite: Suite, out_dir: str | os.PathLike, *, workers: int | None = None,
              executor: str = "process", address: str | None = None,
              trial_ref: str | None = None, progress: bool = True, overwrite: bool = False,
              config_of: Callable[[str, dict], dict] = planned_config,
              echo: Callable[[str], None] | None = None,
              summarised_in: Sequence[str | os.PathLike] = ()) -> SuiteOutcome:
    """Run what is left of the suite into ``out_dir``. Raises ValueError before running
    anything if the folder holds complete trials of another plan (unless ``overwrite``).
    ``summarised_in``: folders of summaries (a study's ``summaries/``, ``pending/``); a
    trial missing from ``out_dir`` whose summary one of them holds is not run (it counts
    as reused; the run folder gets no file of it), and a summary there of another plan at
    a planned trial's place is refused, ``overwrite`` or not."""
    echo = echo or (lambda text: print(text, file=sys.stderr))
    trial_ref = trial_ref or DEFAULT_TRIAL
    if executor not in ("process", "ray"):
        raise ValueError(f"unknown executor {executor!r} (process or ray)")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"--workers must be a positive integer, got {workers!r}")
    if not envs.portable(suite.world):
        raise ValueError(f"world {suite.world!r} was registered in this process (envs.register); the trials "
                         "run in worker processes, which start afresh and do not know it: name its factory by "
                         "import path in the suite, world = 'package.module:name' (docs/extending.md)")
    check_folder(out_dir, "--out")        # a file there is bad input, not a file-system failure
    out_dir = Path(out_dir).resolve()
    for folder in summarised_in:
        if not Path(folder).is_dir():
            raise ValueError(f"--skip-summarized {folder}: {'not a folder' if Path(folder).exists() else 'no such folder'}")
    tasks = plan(suite, config_of)
    t0 = time.perf_counter()
    with exclusive_lock(out_dir):
        clean_stale_temporaries(out_dir, [c.label for c in suite.conditions])
        states = {t.relpath: inspect_trial(t, out_dir) for t in tasks}
        conflicts = [why for state, why in states.values() if state == "conflict"]
        if conflicts and not overwrite:
            raise ValueError(f"{out_dir}: {len(conflicts)} complete trial file(s) of another plan, "
                             f"e.g. {conflicts[0]}; use another --out, or --overwrite to replace them")
        summarised = _summarised_elsewhere(tasks, states, summarised_in)
        _summarise(tasks, states, out_dir, progress, echo)
        broken = [why for state, why in states.values() if state == "broken"]
        if broken:
            echo(f"{len(broken)} broken trial file(s) will be rerun:\n  " + "\n  ".join(broken))
        todo = [t for t in tasks if states[t.relpath][0] not in DONE]
        n_workers = workers if workers is not None else (None if executor == "ray" else available_cores())
        if executor == "process" and trial_ref == DEFAULT_TRIAL and todo:
            _check_memory(suite, todo, n_workers)
        reused = len(tasks) - len(todo)
        if reused - summarised:
            echo(f"{reused - summarised} of {len(tasks)} trials already complete in {out_dir}: skipped")
        if summarised:
            echo(f"{summarised} of {len(tasks)} trials already summarised in "
                 f"{', '.join(map(str, summarised_in))}: skipped")
        tracker = Tracker(suite, tasks, states, out_dir, executor=executor, workers=n_workers,
                          progress=progress, echo=echo)
        try:
            if todo and executor == "process":
                run_processes(todo, out_dir, tracker, workers=n_workers, trial_ref=trial_ref)
            elif todo:
                from .ray_executor import run_ray   # Ray is optional
                run_ray(todo, out_dir, tracker, address=address, workers=n_workers, trial_ref=trial_ref)
        finally:
            tracker.close()
    done = tracker.n_finished - len(tracker.failed)
    return SuiteOutcome(out_dir=out_dir, manifest=tracker.path, planned=len(tasks), reused=reused,
                        done=done, failed=tracker.failed, wall_time_s=time.perf_counter() - t0,
                        files=[out_dir / t.relpath for t in tasks])
