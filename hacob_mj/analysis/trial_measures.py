"""The trials under a folder, as trial files or their summaries, each read as a
``TrialSummary``: the measures the report, the figures and the comparisons use, and the
report's rows (``by_configuration``).

Every trial goes through its compact summary (summary_file.py): a trial file is made into
one (trial_summary.py), a summary file is read as it is. The report therefore sees the same
values from trial files, from summaries alone, or from a mix. A trial file whose summary
lies beside it is not read when the summary is of that trial (same identity: world,
condition, label, seed, iterations, configuration, version), only its meta is.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .. import summary_file as sfile
from .. import trial_log
from ..run_folder import is_summary, summary_path, trial_path
from ..trial_summary import UnusableTrial, check_length, summary_of
from .abrupt import trial_abrupt_changes
from .waves import criteria

BOX, BOX_AUTHORS = "box", "box_authors"

__all__ = ["TrialSummary", "UnusableTrial", "by_configuration", "check_comparable", "config_changes",
           "from_summary", "load_summaries", "row_name"]


@dataclass
class TrialSummary:
    path: Path                     # the trial file (which a summary may stand in for: then absent)
    source: Path                   # the file read: the trial file or its summary
    summary: sfile.Summary
    env: str
    condition: str                 # the row: the label as read; by_configuration renames it after the
                                   # configuration (the condition, plus what it changes: H-P-AMB+k=5)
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
    label: str = ""                # the suite's label as recorded (the condition name unless relabelled)

    @property
    def meta(self) -> dict:
        return self.summary.meta

    @property
    def config(self) -> dict:
        return self.summary.meta["trial"].get("config", {})

    @property
    def dmp(self) -> str | None:
        """The DMP parameter set of the trial's world (None: recorded before the sets existed)."""
        return self.summary.meta["trial"].get("dmp")

    @property
    def world_revision(self) -> int:
        """The revision of the trial's world (``trial_log.world_revision``)."""
        return trial_log.world_revision(self.summary.meta["trial"])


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
    if BOX in curves:   # the authors counted "no box" among the boxes reached (docs/model.md#exploration)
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
        timing=meta.get("timing"), label=str(trial.get("label", trial["condition"])),
    )


def _read(path: Path) -> tuple[sfile.Summary | trial_log.TrialLog, Path, Path]:
    """(the summary, or the trial log to summarise; the trial path; the file read) of one
    input. ValueError: unreadable or incomplete."""
    if is_summary(path):
        return sfile.load(path), trial_path(path), path
    beside = summary_path(path)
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
                summary = summary_of(summary, trial, timing=trial_log.read_timing(trial))
            t = from_summary(summary, trial, source)
        except UnusableTrial as err:
            bad.append(str(err))
            continue
        key = same_trial_key(t.meta["trial"])
        if key in seen:
            bad.append(f"{path}: the same trial as {seen[key]} (world, seed, iterations, configuration; "
                       "a label does not make another trial)")
            continue
        seen[key] = path
        out.append(t)
    if bad and not skip_bad:
        raise ValueError(f"{len(bad)} trial file(s) cannot be analysed (unreadable, incomplete, too short or "
                         "repeated):\n  " + "\n  ".join(bad))
    return out, bad


def check_comparable(summaries: list[TrialSummary]) -> None:
    """Refuse trials of different lengths, worlds or revisions of a world, naming them."""
    for attr, what in (("n", "lengths (episodes)"), ("env", "worlds"), ("world_revision", "revisions of their world")):
        groups: dict = {}
        for s in summaries:
            groups.setdefault(getattr(s, attr), []).append(str(s.path))
        if len(groups) > 1:
            lines = [f"{key}: {', '.join(names)}" for key, names in sorted(groups.items(), key=lambda kv: str(kv[0]))]
            raise ValueError(f"trials of different {what} cannot be compared in one report:\n  " + "\n  ".join(lines))


def same_trial_key(trial_meta: dict) -> str:
    """What makes two trials one trial in a report: the trial's identity but its label and
    the package version (a trial is a pure function of world, configuration, seed and
    iterations; one run under two labels is still one trial)."""
    meta = {k: v for k, v in json.loads(sfile.identity(trial_meta)).items() if k not in ("label", "version")}
    return json.dumps(meta, sort_keys=True)


def _canonical(value) -> str:
    return json.dumps(value, sort_keys=True)


def config_changes(config: dict, reference: dict | None) -> dict:
    """The fields of ``config`` that differ from ``reference`` (its condition's defaults),
    in key order; ``name`` is not a field that changes anything."""
    if reference is None:
        return {}
    return {k: v for k, v in sorted(config.items())
            if k != "name" and _canonical(v) != _canonical(reference.get(k))}


def row_name(condition: str, changes: dict) -> str:
    """``H-P-AMB`` or ``H-P-AMB+k=5+epsilon=0.3``: the condition and what it changes, as
    the sensitivity suites label their variants."""
    return condition + "".join(f"+{k}={v if isinstance(v, str) else _canonical(v)}" for k, v in changes.items())


def _defaults(condition: str) -> dict | None:
    """The configuration of the named condition without overrides, or None where this
    process cannot build it (a Condition made in a script, say)."""
    from ..agent.conditions import CONDITIONS, make_condition
    if condition in CONDITIONS:
        return CONDITIONS[condition].as_dict()
    try:
        return make_condition(condition).as_dict()
    except (KeyError, ValueError, TypeError):
        return None


def by_configuration(summaries: list[TrialSummary]) -> tuple[list[TrialSummary], dict[str, dict]]:
    """One row per recorded configuration (a report compares trials of one world and one
    length: ``check_comparable``), whatever the labels say: each trial renamed after its
    row (``row_name``: the condition, plus the fields its configuration changes from the
    condition's defaults), and per row what it holds (condition, changes, configuration,
    labels). Where a condition's defaults are unknown here, its most common configuration
    stands for them."""
    configs: dict[str, dict[str, list[TrialSummary]]] = {}
    for t in summaries:
        configs.setdefault(t.base_condition, {}).setdefault(_canonical(t.config), []).append(t)
    named: dict[str, str] = {}             # canonical configuration -> row
    rows: dict[str, dict] = {}
    for condition, groups in configs.items():
        reference = _defaults(condition)
        if reference is None:
            reference = json.loads(min(groups, key=lambda c: (-len(groups[c]), c)))
        by_name: dict[str, list[str]] = {}
        for key in sorted(groups, key=lambda c: (-len(groups[c]), c)):     # the largest first
            by_name.setdefault(row_name(condition, config_changes(groups[key][0].config, reference)), []).append(key)
        for name, keys in by_name.items():
            first = json.loads(keys[0])
            for i, key in enumerate(keys):
                # configurations that differ only in fields one of them lacks (recorded by another
                # version, say): the later ones are named by what they change from the first
                config = groups[key][0].config
                changes = config_changes(config, reference)
                row = name
                if i:
                    extra = {k: config.get(k) for k in sorted(set(config) | set(first))
                             if k != "name" and _canonical(config.get(k)) != _canonical(first.get(k))}
                    row = row_name(name, extra)
                    changes = {**changes, **extra}
                    while row in rows or row in by_name:
                        row += f"#{i + 1}"
                named[key] = row
                trials = groups[key]
                rows[row] = {"condition": condition, "changes": changes, "config": config,
                             "labels": sorted({t.label for t in trials}), "trials": len(trials),
                             "seeds": sorted(t.seed for t in trials)}
    renamed = [replace(t, condition=named[_canonical(t.config)]) for t in summaries]
    return renamed, rows
