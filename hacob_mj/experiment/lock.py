"""One run at a time per output folder: an advisory lock that dies with its process."""
from __future__ import annotations

import contextlib
from pathlib import Path

LOCK = ".hacob-mj.lock"


@contextlib.contextmanager
def exclusive_lock(out_dir: Path):
    """Hold the folder's lock (created with the folder) or raise ValueError at once if
    another run holds it; the lock is released even on SIGKILL (the kernel drops it)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        yield
        return
    fh = open(out_dir / LOCK, "a")
    try:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise ValueError(f"{out_dir}: another hacob-mj run is writing here") from None
        yield
    finally:
        fh.close()
