"""``summarize(run_dir, out)`` (``hacob-mj summarize``): the summaries of every trial file
under a folder, written beside them or into another folder with the same layout
(``results/<study>/summaries``).

Idempotent: a summary already there for the same trial is left as it is; one beside its
trial file is copied rather than recomputed. Everything is checked before anything is
written: a summary in ``out`` of a *different* trial at the same place (another world,
other iterations), or a file there that is not a summary at all, is refused unless
``overwrite`` (a summary of the same trial in another format version is rewritten). Summaries under ``run_dir`` whose
trial file is absent are copied too, so folders of summaries can be merged.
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
from .run_folder import TRIAL_GLOB, find_inputs, is_summary, summary_path
from .trial_summary import write_summary


@dataclass
class SummarizeOutcome:
    written: list[Path] = field(default_factory=list)     # reduced from trial files
    copied: list[Path] = field(default_factory=list)      # summaries copied as they were
    kept: list[Path] = field(default_factory=list)        # already up to date
    bad: list[str] = field(default_factory=list)          # unreadable or incomplete trial files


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


def summarize(run_dir: str | os.PathLike, out: str | os.PathLike | None = None, *, overwrite: bool = False,
              progress: bool = True) -> SummarizeOutcome:
    run_dir = Path(run_dir)
    out = Path(out) if out is not None else run_dir
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file; summaries go into a folder")
    inputs = find_inputs(run_dir)      # FileNotFoundError naming a missing run_dir
    if not inputs:
        raise ValueError(f"no trial files ({TRIAL_GLOB}) or summaries under {run_dir}")
    result = SummarizeOutcome()
    plan, conflicts = [], []
    for path in inputs:
        rel = path.relative_to(run_dir)
        if is_summary(path):
            dest, source = out / rel, path            # copied as it is
            if dest.resolve() == path.resolve():
                continue                              # a summary in its own folder: nothing to do
            want = _identity(path)
            if want is None:
                result.bad.append(f"{path}: unreadable summary, or of another format version")
                continue
        else:
            dest = out / summary_path(rel)
            try:
                want = sfile.identity(trial_log.read_meta(path))
            except ValueError as err:
                result.bad.append(str(err))
                continue
            beside = summary_path(path)         # copied if it is this trial's, else reduced
            source = beside if beside != dest and _identity(beside) == want else None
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
    return result
