"""``summarize(run_dir, out)`` (``hacob-mj summarize``): the summaries of every trial file
under a folder, written beside them or into another folder with the same layout
(``results/<study>/summaries``).

Idempotent: a summary already there for the same trial is left as it is; one beside its
trial file is copied rather than recomputed. Everything is checked before anything is
written: a summary in ``out`` of a *different* trial at the same place (another world,
other iterations), or a file there that is not a summary at all, is refused unless
``overwrite`` (a summary of the same trial in another format version is rewritten). Summaries under ``run_dir`` whose
trial file is absent are copied too, so folders of summaries can be merged.

Several run folders (the slices of one study run into separate folders, one per core) go
into one ``out``; the same trial found twice is taken once, two different trials at one
place are refused. With ``whole_seeds``, a study's summaries hold only seeds that every
condition has finished (a report of whole seeds compares the conditions on the same seeds):
the summaries of the other seeds go to ``pending`` if given, and move from there into
``out`` once their seed is whole.
"""
from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from . import summary_file as sfile
from . import trial_log
from .fileio import open_npz, write_atomic
from .run_folder import SUMMARY_SUFFIX, TRIAL_GLOB, find_inputs, is_summary, label_seed, summary_path
from .trial_summary import write_summary


@dataclass
class SummarizeOutcome:
    written: list[Path] = field(default_factory=list)     # reduced from trial files
    copied: list[Path] = field(default_factory=list)      # summaries copied as they were
    kept: list[Path] = field(default_factory=list)        # already up to date
    bad: list[str] = field(default_factory=list)          # unreadable or incomplete trial files
    held: dict[int, list[str]] = field(default_factory=dict)   # whole_seeds: seed -> its finished conditions
    promoted: list[Path] = field(default_factory=list)    # whole_seeds: in ``out`` now, off ``pending``
    empty: list[Path] = field(default_factory=list)       # run folders with nothing to summarise


def _label_seed(rel: Path) -> tuple[str, int]:
    try:
        return label_seed(rel)
    except ValueError as err:
        raise ValueError(f"whole seeds need a suite's layout: {err}") from None


def _summaries_in(folder: Path) -> set[tuple[str, int]]:
    if not folder.is_dir():
        return set()
    return {_label_seed(p.relative_to(folder)) for p in folder.glob("*/trial-*" + SUMMARY_SUFFIX)}


def _identity(path: Path) -> str | None:
    """The identity of the summary at ``path``, or None if there is none readable."""
    try:
        return sfile.identity(sfile.load(path).meta["trial"])
    except (ValueError, FileNotFoundError):
        return None


def _same_trial_other_version(path: Path, want: str) -> bool:
    """Whether ``path`` is a summary of the trial ``want`` that this version does not read
    (another format version): rewriting it from the trial file loses nothing."""
    try:
        with open_npz(path, "trial summary") as data:
            meta = json.loads(str(data["meta"])) if "meta" in data.files else None
    except (ValueError, OSError, zipfile.BadZipFile, EOFError, KeyError):
        return False
    return (isinstance(meta, dict) and meta.get("format") == sfile.FORMAT and isinstance(meta.get("trial"), dict)
            and sfile.identity(meta["trial"]) == want)


def summarize(run_dir: str | os.PathLike | list, out: str | os.PathLike | None = None, *, overwrite: bool = False,
              progress: bool = True, whole_seeds: bool = False,
              pending: str | os.PathLike | None = None) -> SummarizeOutcome:
    """Summaries of the trials under ``run_dir`` (a folder, or a list of them) into ``out``
    (default: beside the trial files; needed with several folders or ``whole_seeds``)."""
    run_dirs = [Path(d) for d in (run_dir if isinstance(run_dir, (list, tuple)) else [run_dir])]
    if not run_dirs:
        raise ValueError("no run folder given")
    if out is None and (len(run_dirs) > 1 or whole_seeds):
        raise ValueError("--out is needed with several run folders or with --whole-seeds")
    if pending is not None and not whole_seeds:
        raise ValueError("--pending goes with --whole-seeds")
    out = Path(out) if out is not None else run_dirs[0]
    pending = Path(pending) if pending is not None else None
    for folder, what in ((out, "--out"), (pending, "--pending")):
        if folder is not None and folder.exists() and not folder.is_dir():
            raise ValueError(f"{what} {folder} is a file; summaries go into a folder")
    items = []                           # (input path, its place relative to its folder, from pending)
    result = SummarizeOutcome()
    for d in run_dirs:
        found = find_inputs(d)           # FileNotFoundError naming a missing folder
        if not found:
            result.empty.append(d)       # (a slice's folder before its first trial ends)
        items += [(path, path.relative_to(d), False) for path in found]
    if not items:
        raise ValueError(f"no trial files ({TRIAL_GLOB}) or summaries under {', '.join(map(str, run_dirs))}")
    if pending is not None and pending.is_dir():
        items += [(path, path.relative_to(pending), True) for path in find_inputs(pending)]
    readable = []                        # (path, rel, from pending, the trial it is)
    for path, rel, from_pending in items:
        if is_summary(path):
            want = _identity(path)
            if want is None:
                result.bad.append(f"{path}: unreadable summary, or of another format version")
                continue
        else:
            try:
                want = sfile.identity(trial_log.read_meta(path))
            except ValueError as err:
                result.bad.append(str(err))
                continue
        readable.append((path, rel, from_pending, want))
    root_of = {}                         # input -> where its summary goes (out or pending), or None
    if whole_seeds:                      # an unreadable file finishes no seed
        finished = {_label_seed(rel) for _, rel, _, _ in readable} | _summaries_in(out)
        labels = {label for label, _ in finished}
        for seed in sorted({s for _, s in finished}):
            have = sorted(label for label in labels if (label, seed) in finished)
            if len(have) < len(labels):
                result.held[seed] = have
        for path, rel, _, _ in readable:
            root_of[path] = pending if _label_seed(rel)[1] in result.held else out
    plan, conflicts, planned, promoted = [], [], {}, []
    for path, rel, from_pending, want in readable:
        root = root_of.get(path, out)
        if root is None:
            continue                     # a seed not yet whole, and no --pending: not written
        if is_summary(path):
            dest, source = root / rel, path            # copied as it is
            if dest.resolve() == path.resolve():
                continue                              # a summary in its own folder: nothing to do
        else:
            dest = root / summary_path(rel)
            beside = summary_path(path)         # copied if it is this trial's, else reduced
            source = beside if beside != dest and _identity(beside) == want else None
        if from_pending:
            promoted.append((path, dest, want))
        if dest in planned:                     # the same place from two folders
            if planned[dest] != want:
                conflicts.append(f"{dest} would summarise two different trials ({planned[dest]}; {path})")
            continue
        planned[dest] = want
        have = _identity(dest) if dest.exists() else None
        if have == want and have is not None:
            result.kept.append(dest)
        elif not dest.exists() or overwrite or _same_trial_other_version(dest, want):
            plan.append((path, source, dest))
        elif have is not None:
            conflicts.append(f"{dest} summarises another trial than {path}")
        else:
            conflicts.append(f"{dest} is not a trial summary (a file of someone else's, or a broken one)")
    if conflicts:
        raise ValueError(f"{len(conflicts)} summary file(s) in {out} belong to other trials or are not summaries: "
                         + "; ".join(conflicts[:3]) + ("; ..." if len(conflicts) > 3 else "")
                         + "; use another --out, or --overwrite to replace them")
    bar = None
    if progress and plan:
        from tqdm import tqdm
        bar = tqdm(total=len(plan), unit="trial", desc="summaries")
    try:
        for path, source, dest in plan:
            try:
                if source is not None:
                    data = source.read_bytes()
                    write_atomic(dest, lambda fh: fh.write(data))
                    result.copied.append(dest)
                else:
                    write_summary(path, dest=dest)
                    result.written.append(dest)
            except ValueError as err:       # a trial file whose meta reads but whose arrays do not
                result.bad.append(str(err))
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    for path, dest, want in promoted:   # off pending once its copy in out is there and is this trial
        if _identity(dest) == want:
            path.unlink()
            result.promoted.append(dest)
            if not any(path.parent.iterdir()):
                path.parent.rmdir()
    return result
