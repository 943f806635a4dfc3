"""Finding the trials under a folder, as trial files or their summaries, and reading each
as a ``TrialSummary``: the measures the report and the figures use.

Every trial goes through its compact summary (summary.py): a trial file is reduced to one
(reduce.py), a summary file is read as it is. The report therefore sees the same values
from trial files, from summaries alone, or from a mix. A trial file whose summary lies
beside it is not read when the summary is of that trial (same identity: world, condition,
label, seed, iterations, configuration, version), only its meta is.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..experiment import log as trial_log
from . import summary as sfile
from .reduce import UnusableTrial, check_length, read_timing, reduce
from .waves import criteria
from .abrupt import trial_abrupt_changes

PATTERN = "trial-*.npz"
BOX, BOX_AUTHORS = "box", "box_authors"

__all__ = ["PATTERN", "TrialSummary", "UnusableTrial", "check_comparable", "find_inputs", "find_trial_files",
           "from_summary", "load_summaries"]


@dataclass
class TrialSummary:
    path: Path                     # the trial file (which a summary may stand in for: then absent)
    source: Path                   # the file read: the trial file or its summary
    summary: sfile.Summary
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
    exploration: dict[str, int]    # at the end of the trial
    exploration_at: np.ndarray     # checkpoints (episodes)
    exploration_curve: dict[str, np.ndarray]
    late_pct: dict[str, float]
    timing: dict | None

    @property
    def meta(self) -> dict:
        return self.summary.meta

    @property
    def config(self) -> dict:
        return self.summary.meta["trial"].get("config", {})


def from_summary(summary: sfile.Summary, path: Path, source: Path) -> TrialSummary:
    """The measures of one trial, from its summary alone (the waves verdict and abrupt
    changes are recomputed from the behaviour counts: the rule as it is now).
    UnusableTrial if the trial is too short for the measures."""
    meta, spec, trial = summary.meta, summary.meta["spec"], summary.meta["trial"]
    check_length(int(trial["n"]), path)
    counts = summary["behaviour"]
    bins, bin_size = counts.shape[0], int(spec["bin"])
    pct = counts.T.astype(float) * (100.0 / bin_size)
    centres = (np.arange(bins) + 0.5) * bin_size
    at = summary["checkpoints"]
    curves = {m: summary["exploration"][:, j].astype(np.int64) for j, m in enumerate(spec["measures"])}
    if BOX in curves:   # the authors counted "no box" among the boxes reached (issue 12)
        first = meta.get("no_box_first")
        curves[BOX_AUTHORS] = curves[BOX] + (at > first if first is not None else np.zeros(at.shape, bool))
    late = meta["late"]
    late_counts = np.asarray(late["counts"], dtype=float)
    return TrialSummary(
        path=path, source=source, summary=summary, env=trial["env"],
        condition=str(trial.get("label", trial["condition"])), base_condition=str(trial["condition"]),
        seed=int(trial.get("seed", -1)), iterations=int(trial.get("iterations", trial["n"])),
        bootstrap=int(trial.get("bootstrap", 0)), n=int(trial["n"]), centres=centres, pct=pct,
        abrupt_changes=trial_abrupt_changes(pct), waves=criteria(centres, *pct),
        exploration={m: int(c[-1]) for m, c in curves.items()}, exploration_at=at, exploration_curve=curves,
        late_pct={name: float(late_counts[k] / late["episodes"] * 100.0) for k, name in enumerate(spec["categories"])},
        timing=meta.get("timing"),
    )


def find_trial_files(run_dir: str | os.PathLike) -> list[Path]:
    """Every trial file ``trial-*.npz`` under ``run_dir``, recursively, in a stable order
    (summaries, timing sidecars and manifests are not matched)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist or is not a directory")
    return sorted(p for p in run_dir.rglob(PATTERN) if p.is_file() and not sfile.is_summary(p))


def find_inputs(run_dir: str | os.PathLike) -> list[Path]:
    """Every trial under ``run_dir``: its trial file, or its summary where the trial file
    is absent (a folder of committed summaries)."""
    trials = find_trial_files(run_dir)
    have = set(trials)
    alone = [p for p in Path(run_dir).rglob("trial-*" + sfile.SUFFIX)
             if p.is_file() and sfile.trial_path(p) not in have]
    return sorted(trials + alone)


def _read(path: Path) -> tuple[sfile.Summary | trial_log.TrialLog, Path, Path]:
    """(the summary, or the trial log to reduce; the trial path; the file read) of one
    input. ValueError: unreadable or incomplete."""
    if sfile.is_summary(path):
        return sfile.load(path), sfile.trial_path(path), path
    beside = sfile.summary_path(path)
    if beside.is_file():
        meta = trial_log.read_meta(path)
        try:
            summary = sfile.load(beside)
        except ValueError:
            summary = None         # unreadable or of another version: the trial file is read
        if summary is not None and sfile.identity(summary.meta["trial"]) == sfile.identity(meta):
            return summary, path, beside
    return trial_log.load(path), path, path


def load_summaries(files: list[Path], skip_bad: bool = False) -> tuple[list[TrialSummary], list[str]]:
    """The trials of ``files`` (trial files or summaries) and the names of the others
    (with why).

    Unless ``skip_bad``, any unreadable, incomplete or unusable file (``UnusableTrial``:
    too short, say), or a trial given twice (two summaries of one trial), is an error
    naming all of them.
    """
    out: list[TrialSummary] = []
    bad: list[str] = []
    seen: dict[str, Path] = {}
    for path in files:
        path = Path(path)
        try:
            summary, trial, source = _read(path)
        except ValueError as err:
            bad.append(str(err))
            continue
        try:                                # any other error of a measure is a bug: raised
            if isinstance(summary, trial_log.TrialLog):
                summary = reduce(summary, trial, timing=read_timing(trial))
            t = from_summary(summary, trial, source)
        except UnusableTrial as err:
            bad.append(str(err))
            continue
        key = sfile.identity(t.meta["trial"])
        if key in seen:
            bad.append(f"{path}: the same trial as {seen[key]} (world, condition, seed, iterations, configuration)")
            continue
        seen[key] = path
        out.append(t)
    if bad and not skip_bad:
        raise ValueError(f"{len(bad)} trial file(s) cannot be analysed (unreadable, incomplete, too short or "
                         "repeated):\n  " + "\n  ".join(bad))
    return out, bad


def check_comparable(summaries: list[TrialSummary]) -> None:
    """Refuse trials of different lengths or worlds, naming them."""
    for attr, what in (("n", "lengths (episodes)"), ("env", "worlds")):
        groups: dict = {}
        for s in summaries:
            groups.setdefault(getattr(s, attr), []).append(str(s.path))
        if len(groups) > 1:
            lines = [f"{key}: {', '.join(names)}" for key, names in sorted(groups.items(), key=lambda kv: str(kv[0]))]
            raise ValueError(f"trials of different {what} cannot be compared in one report:\n  " + "\n  ".join(lines))
