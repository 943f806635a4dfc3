"""Planning a suite and resuming it: its (condition, seed) trials, and which of them the
output folder already holds.

Resume relies only on the trial files, never on the manifest: a trial is done when its
file is complete (``trial_log.load`` reads it), its meta says it is the planned trial
(world, condition, label, seed, iterations, configuration) and its summary beside it is
the summary of that trial (``summary_file.up_to_date``). A planned trial whose summary is
missing or stale (a run killed between the two files, or trials run before summaries
existed) is 'unsummarised': its summary is written from the file, the trial is not run again. A
complete file of a *different* plan (say, other iterations) is a 'conflict', for the
caller to refuse or overwrite. Files are only ever written whole (temp + rename, see
fileio.py), so a killed run leaves complete trials or no file, plus temporaries that
``clean_stale_temporaries`` removes.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .. import trial_log
from ..fileio import TEMPORARY_GLOB
from ..run_folder import summary_path, trial_relpath
from ..summary_file import load as load_summary, up_to_date
from .suite_file import Suite

# the states of a planned trial that a run does not run (inspect_trial, inspect_summary)
DONE = ("done", "summarised")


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
    revision: int = 1      # the world's revision (WorldSpec.revision)

    @property
    def relpath(self) -> str:
        return trial_relpath(self.label, self.seed)


def planned_config(condition: str, overrides: dict) -> dict:
    """The full configuration the learner will record in the trial's meta."""
    from ..agent.conditions import make_condition
    return make_condition(condition, dict(overrides)).as_dict()


def planned_revision(world: str) -> int:
    """The revision of the world its trials will record."""
    from ..envs import spec
    return spec(world).revision


def plan(suite: Suite, config_of: Callable[[str, dict], dict] = planned_config,
         revision_of: Callable[[str], int] | None = None) -> list[TrialTask]:
    """Every (condition, seed) trial of the suite, seed-major so that a partial run has
    trials of every condition."""
    configs = {c.label: config_of(c.name, c.overrides) for c in suite.conditions}
    revision = (revision_of or planned_revision)(suite.world)
    tasks = []
    for seed in suite.seeds:
        for c in suite.conditions:
            config = configs[c.label]
            bootstrap = int(config.get("bootstrap", 0))
            tasks.append(TrialTask(label=c.label, condition=c.name, overrides=dict(c.overrides),
                                   world=suite.world, seed=seed, iterations=suite.iterations,
                                   episodes=bootstrap + suite.iterations, config=config,
                                   revision=revision))
    return tasks


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True)


def _mismatch(meta: dict, task: TrialTask) -> str:
    """How a trial's meta differs from the planned trial's ('' if it is that trial)."""
    planned = {"env": task.world, "world_revision": task.revision, "condition": task.condition,
               "label": task.label, "seed": task.seed, "iterations": task.iterations, "config": task.config}
    meta = {**meta, "label": meta.get("label", meta.get("condition")), "world_revision": trial_log.world_revision(meta)}
    for key, want in planned.items():
        have = meta.get(key)
        if _canonical(have) != _canonical(want):
            return f"its {key} is {_canonical(have)[:200]}, planned {_canonical(want)[:200]}"
    return ""


def inspect_summary(task: TrialTask, folder: Path) -> tuple[str, str]:
    """('summarised' | 'missing' | 'conflict', why) for a planned trial in ``folder``, a
    folder of summaries in a run folder's layout (a study's ``summaries/`` or ``pending/``):
    'summarised' (why: the summary's path) when it holds this trial's summary, 'conflict'
    when it holds another trial's or a file that is not a summary at that place. A study
    commits its summaries, not its trial files, so a run that resumes a study in a fresh
    checkout need not run again the trials whose summaries are already committed."""
    path = Path(folder) / summary_path(task.relpath)
    if not path.exists():
        return "missing", ""
    try:
        meta = load_summary(path).meta["trial"]
    except ValueError as err:                # names the file
        return "conflict", str(err)
    mismatch = _mismatch(meta, task)
    return ("conflict", f"{path}: {mismatch}") if mismatch else ("summarised", str(path))


def inspect_trial(task: TrialTask, out_dir: Path) -> tuple[str, str]:
    """('done' | 'unsummarised' | 'missing' | 'broken' | 'conflict', why). 'conflict' is a
    complete trial of another plan; 'unsummarised' a planned trial without its summary."""
    path = Path(out_dir) / task.relpath
    if not path.exists():
        return "missing", ""
    try:
        meta = trial_log.load(path).meta
    except (ValueError, FileNotFoundError) as err:
        why = str(err)
        return "broken", why if why.startswith(str(path)) else f"{path}: {why}"
    mismatch = _mismatch(meta, task)
    if mismatch:
        return "conflict", f"{path}: {mismatch}"
    if not up_to_date(summary_path(path), meta):
        return "unsummarised", f"{summary_path(path)}: missing, unreadable or not the summary of {path.name}"
    return "done", ""


def clean_stale_temporaries(out_dir: Path, labels) -> list[Path]:
    """Remove the temporary files (``.<name>.*.tmp``, see fileio.py) that a killed run left."""
    removed = []
    for folder in [out_dir, *(out_dir / label for label in labels)]:
        if not folder.is_dir():
            continue
        for tmp in folder.glob(TEMPORARY_GLOB):
            if tmp.is_file():
                tmp.unlink()
                removed.append(tmp)
    return removed
