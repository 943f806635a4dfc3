"""Atomic file writes: a temporary file in the target's folder, fsync, then rename.

A reader (or a resumed run) sees either the old file or the whole new one, never a part.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Callable, IO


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
    folder = path.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise ValueError(f"{what} {path}: {folder} is a file, not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{what} {path}: cannot write in {folder} (permission denied)")
    return path


def write_json_atomic(path: str | os.PathLike, obj) -> Path:
    data = (json.dumps(obj, indent=2, sort_keys=True) + "\n").encode()
    return write_atomic(path, lambda fh: fh.write(data))
