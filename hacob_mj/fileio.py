"""Generic file IO, for every writer and reader of the package: atomic writes (a temporary
file in the target's folder, fsync, then rename), reads that never unpickle, and the checks
the commands make before any long work.

Atomic, so that a reader (or a resumed run) sees either the old file or the whole new one,
never a part; a killed writer leaves only a temporary (``TEMPORARY_GLOB``). The checks say
whether an output can be written where it was asked for, and that it replaces nothing a
user owns. A leaf: it knows no file format and no folder layout.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Callable, IO

import numpy as np

TEMPORARY_GLOB = ".*.tmp"   # what write_atomic leaves if killed: .<name>.<random>.tmp

def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_MODE = 0o666 & ~_umask()   # what open() would give; mkstemp alone gives 0600


def write_atomic(path: str | os.PathLike, write: Callable[[IO[bytes]], None]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _MODE)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def check_writable(path: str | os.PathLike, what: str = "output") -> Path:
    """Raise ValueError, before any long work, if ``write_atomic`` could not write a file at
    ``path``: it is a folder, a parent is a file, or the nearest existing folder is not
    writable. (A missing folder is fine: write_atomic creates it.)"""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{what} {path} is a folder; give a file name")
    _check_nearest_folder(path, path.parent, what)
    return path


def _check_nearest_folder(path: Path, folder: Path, what: str) -> None:
    """The nearest existing folder at or above ``folder`` is a folder we may write in."""
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise ValueError(f"{what} {path}: {folder} is a file, not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{what} {path}: cannot write in {folder} (permission denied)")


def check_folder(path: str | os.PathLike, what: str = "output folder") -> Path:
    """Raise ValueError, before any long work, if a folder cannot be made or written at
    ``path``: it is a file, a parent is a file, or the nearest existing folder is not
    writable (bad input, not a file-system failure: the user named the wrong place)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{what} {path} is a file, not a folder")
    _check_nearest_folder(path, path, what)
    return path


def check_new_files(paths, what: str = "--out", overwrite: bool = False) -> None:
    """Refuse (ValueError) to replace any existing file of ``paths`` unless ``overwrite``:
    a file a user asked for may hold something of theirs. Called before any long work."""
    if overwrite:
        return
    there = [Path(p) for p in paths if Path(p).exists()]
    if there:
        raise ValueError(f"{what}: {', '.join(map(str, there))} already exist{'s' if len(there) == 1 else ''}; "
                         "hacob-mj does not replace a file unless asked: give another name, or --overwrite")


def check_replaceable(folder: str | os.PathLike, names, owned, what: str, overwrite: bool = False) -> None:
    """Refuse (ValueError) to write any file ``names`` into ``folder`` where a file of that
    name exists and is not in ``owned`` (the files an earlier output of this command there
    recorded as its own, which are regenerated freely), unless ``overwrite``."""
    if overwrite:
        return
    folder = Path(folder)
    foreign = sorted(name for name in names if name not in owned and (folder / name).exists())
    if foreign:
        one = len(foreign) == 1
        raise ValueError(f"{what} {folder}: {', '.join(foreign)} already exist{'s' if one else ''} and hacob-mj "
                         f"did not write {'it' if one else 'them'} there (no earlier output of this command lists "
                         f"{'it' if one else 'them'}); give another folder, or --overwrite to replace "
                         f"{'it' if one else 'them'}")


def read_json_dict(path: str | os.PathLike) -> dict | None:
    """The JSON object in ``path``, or None if there is none readable (missing, not JSON,
    not an object)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def write_json_atomic(path: str | os.PathLike, obj) -> Path:
    data = (json.dumps(obj, indent=2, sort_keys=True) + "\n").encode()
    return write_atomic(path, lambda fh: fh.write(data))


def open_npz(path: Path, what: str = "trial file"):
    """``np.load`` of an .npz archive without pickle; ValueError naming the file for
    anything else (numpy's own messages name none, and suggest unpickling)."""
    try:
        data = np.load(path, allow_pickle=False)
    except ValueError as err:
        if "pickle" not in str(err):
            raise ValueError(f"{path}: not a {what} ({err})") from err
        raise ValueError(f"{path}: not a {what}: not an .npz archive (numpy could only try to read it "
                         "as a pickle, which hacob-mj never does)") from err
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise ValueError(f"{path}: not a {what}: a single .npy array, not an .npz archive")
    return data
