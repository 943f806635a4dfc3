"""The layout of a run folder: the one place where the names of its files are spelt.

    DIR/manifest.json                       what a run planned and how it went (experiment/manifest.py)
    DIR/<label>/trial-<seed>.npz            the trial log (trial_log.py)
    DIR/<label>/trial-<seed>.timing.json    how long it took, and where (beside it: the log holds no time)
    DIR/<label>/trial-<seed>.summary.npz    what the report needs of it (summary_file.py)
    OUT/report.json, OUT/report.md          the report (analysis/report.py; OUT is DIR unless given)

The runner writes these files, the summarizer and the report find and read them, and a
study's committed summaries keep the same layout without the trial files. Paths only: a
leaf that every side imports.
"""
from __future__ import annotations

import os
from pathlib import Path

TRIAL_GLOB = "trial-*.npz"                  # matches the summaries too: is_summary tells them apart
SUMMARY_SUFFIX = ".summary.npz"
TIMING_SUFFIX = ".timing.json"
MANIFEST = "manifest.json"
REPORT_JSON = "report.json"
REPORT_MD = "report.md"


def trial_relpath(label: str, seed: int) -> str:
    """Where a suite's trial lies in its run folder: ``<label>/trial-<seed>.npz``."""
    return f"{label}/trial-{seed}.npz"


def label_seed(relpath: str | os.PathLike) -> tuple[str, int]:
    """``trial_relpath`` backwards: (label, seed) of ``<label>/trial-<seed>.npz`` or of its
    summary; ValueError for another layout."""
    rel = Path(relpath)
    name = rel.name[: -len(SUMMARY_SUFFIX)] if is_summary(rel) else rel.stem
    seed = name[len("trial-"):]
    if len(rel.parts) != 2 or not name.startswith("trial-") or not seed.isdigit():
        raise ValueError(f"{rel}: not a suite's layout, <condition>/trial-<seed>.npz")
    return rel.parts[0], int(seed)


def is_summary(path: str | os.PathLike) -> bool:
    return Path(path).name.endswith(SUMMARY_SUFFIX)


def summary_path(trial_path: str | os.PathLike) -> Path:
    """``.../trial-7.npz`` -> ``.../trial-7.summary.npz``."""
    path = Path(trial_path)
    if not path.name.endswith(".npz") or is_summary(path):
        raise ValueError(f"{path}: a trial file's name ends in .npz (and not in {SUMMARY_SUFFIX})")
    return path.with_name(path.name[: -len(".npz")] + SUMMARY_SUFFIX)


def trial_path(summary_file: str | os.PathLike) -> Path:
    """The trial file a summary stands for (whether or not it exists)."""
    path = Path(summary_file)
    if not path.name.endswith(SUMMARY_SUFFIX):
        raise ValueError(f"{path}: a summary file name ends in {SUMMARY_SUFFIX}")
    return path.with_name(path.name[: -len(SUMMARY_SUFFIX)] + ".npz")


def timing_path(trial_path: str | os.PathLike) -> Path:
    """``.../trial-7.npz`` -> ``.../trial-7.timing.json``."""
    path = Path(trial_path)
    return path.with_name(path.stem + TIMING_SUFFIX)


def find_trial_files(run_dir: str | os.PathLike) -> list[Path]:
    """Every trial file ``trial-*.npz`` under ``run_dir``, recursively, in a stable order
    (summaries, timing sidecars and manifests are not matched)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist or is not a directory")
    return sorted(p for p in run_dir.rglob(TRIAL_GLOB) if p.is_file() and not is_summary(p))


def find_inputs(run_dir: str | os.PathLike) -> list[Path]:
    """Every trial under ``run_dir``: its trial file, or its summary where the trial file
    is absent (a folder of committed summaries)."""
    trials = find_trial_files(run_dir)
    have = set(trials)
    alone = [p for p in Path(run_dir).rglob("trial-*" + SUMMARY_SUFFIX)
             if p.is_file() and trial_path(p) not in have]
    return sorted(trials + alone)
