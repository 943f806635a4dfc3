"""Finding trial files under a run directory and reducing each to what the report needs.

A trial log of the paper's scale holds 100 100 outcomes; a suite holds hundreds of them.
Each file is read once and reduced to its measures (a few kilobytes); the bulky arrays
that single-trial figures need (ball positions, tool choices, interests) are kept only
for one trial per condition, the one those figures show (``_detail_rank``).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import envs
from ..experiment import log as trial_log
from .abrupt import trial_abrupt_changes
from .behaviour import BIN, OBJECT, behaviour, behaviour_curves, late_percentages
from .exploration import exploration_curves
from .tools import interests_over_time, tool_choice_map
from .waves import criteria

PATTERN = "trial-*.npz"
CURVE_POINTS = 101   # exploration-vs-iterations checkpoints (0 %, 1 %, .., 100 % of episodes)
MIN_EPISODES = 2 * BIN   # the waves rule needs two points of the behaviour curves


class UnusableTrial(ValueError):
    """A readable trial file the measures cannot use (too short, unknown world, outcomes
    of another shape): the report names it. Any other error while measuring is a bug and
    is not caught."""


@dataclass
class TrialSummary:
    path: Path
    env: str
    condition: str                 # the suite's label (the condition name unless relabelled)
    base_condition: str            # the learner's condition name
    seed: int
    iterations: int
    bootstrap: int
    n: int
    centres: np.ndarray            # behaviour-curve bin centres (episodes)
    pct: np.ndarray                # (3, bins) hand / stick / object %
    abrupt_changes: int
    waves: dict
    exploration: dict[str, int]
    exploration_at: np.ndarray     # episodes
    exploration_curve: dict[str, np.ndarray]
    late_pct: dict[str, float]
    detail: dict = field(default_factory=dict)   # bulky arrays, for the figure trial only


def find_trial_files(run_dir: str | os.PathLike) -> list[Path]:
    """Every ``trial-*.npz`` under ``run_dir``, recursively, in a stable order (timing
    sidecars and manifests are other names and are not matched)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist or is not a directory")
    return sorted(p for p in run_dir.rglob(PATTERN) if p.is_file())


def summarize(log: trial_log.TrialLog, path: Path, keep_detail: bool = False) -> TrialSummary:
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
    if log.n < MIN_EPISODES:
        raise UnusableTrial(f"{path}: too short to analyse: {log.n} episodes, the measures need at least "
                            f"{MIN_EPISODES} (two bins of {BIN} for the behaviour curves)")
    codes = behaviour(s, spec.behaviour)
    centres, pct = behaviour_curves(codes)
    iterations = int(meta.get("iterations", log.n))
    at = np.unique(np.linspace(0, log.n, CURVE_POINTS).round().astype(np.int64))   # ends at n
    curves = exploration_curves(s, spec, at)
    summary = TrialSummary(
        path=path, env=spec.name, condition=str(meta.get("label", meta["condition"])),
        base_condition=str(meta["condition"]), seed=int(meta.get("seed", -1)),
        iterations=iterations, bootstrap=int(meta.get("bootstrap", 0)), n=log.n,
        centres=centres, pct=pct, abrupt_changes=trial_abrupt_changes(pct),
        waves=criteria(centres, *pct), exploration={name: int(c[-1]) for name, c in curves.items()},
        exploration_at=at, exploration_curve=curves,
        late_pct=late_percentages(codes, iterations),
    )
    if keep_detail:
        ix, iy = spec.exploration["object"]
        summary.detail = {"object": s[:, [ix, iy]].astype(np.float32),
                          "object_moved": codes == OBJECT,
                          "interests": interests_over_time(log, spec),
                          "tools": tool_choice_map(log, spec),
                          "bounds": spec.exploration_bounds}
    return summary


def _detail_rank(s: TrialSummary) -> tuple:
    """The single-trial figures show the trial that moved the ball most (lowest seed on
    ties): the paper's Fig. 3 and 6 illustrate object exploration and tool choice."""
    return (-int(s.detail["object_moved"].sum()), s.seed, str(s.path))


def load_summaries(files: list[Path], skip_bad: bool = False) -> tuple[list[TrialSummary], list[str]]:
    """Summaries of the readable trials and the names of the others (with why).

    Unless ``skip_bad``, any unreadable, incomplete or unusable file (``UnusableTrial``:
    too short, say) is an error naming all of them.
    """
    summaries: list[TrialSummary] = []
    bad: list[str] = []
    best: dict[str, TrialSummary] = {}
    for path in files:
        try:
            log = trial_log.load(path)          # ValueError naming the file: not a whole trial log
        except ValueError as err:
            bad.append(str(err))
            continue
        try:
            summary = summarize(log, path, keep_detail=True)
        except UnusableTrial as err:            # any other error of a measure is a bug: raised
            bad.append(str(err))
            continue
        held = best.get(summary.condition)
        if held is None or _detail_rank(summary) < _detail_rank(held):
            if held is not None:
                held.detail = {}
            best[summary.condition] = summary
        else:
            summary.detail = {}
        summaries.append(summary)
    if bad and not skip_bad:
        raise ValueError(f"{len(bad)} trial file(s) cannot be analysed (unreadable, incomplete or too short):\n  "
                         + "\n  ".join(bad))
    return summaries, bad


def check_comparable(summaries: list[TrialSummary]) -> None:
    """Refuse trials of different lengths or worlds, naming them."""
    for attr, what in (("n", "lengths (episodes)"), ("env", "worlds")):
        groups: dict = {}
        for s in summaries:
            groups.setdefault(getattr(s, attr), []).append(str(s.path))
        if len(groups) > 1:
            lines = [f"{key}: {', '.join(names)}" for key, names in sorted(groups.items(), key=lambda kv: str(kv[0]))]
            raise ValueError(f"trials of different {what} cannot be compared in one report:\n  " + "\n  ".join(lines))
