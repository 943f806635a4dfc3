"""MuJoCo's warning messages during a trial, counted instead of printed.

By default MuJoCo prints each warning it meets ("Nan, Inf or huge value in QACC at DOF 13.
The simulation is unstable.") and appends it to ``./MUJOCO_LOG.TXT``. In our worlds a
warning is never left unhandled: MuJoCo also counts it in ``MjData.warning``, and the world
either runs that episode again (the planar worlds' regrasp of the stick that holds the ball,
docs/model.md#the-mujoco-world) or raises ``SimulationError`` naming it
(``mujoco_world.check_warnings``). A long trial can meet hundreds of the handled kind, and
their messages in a run's log read as failures. ``counted_warnings()`` counts them for the
thread that runs the trial, which reports the count (the trial's timing sidecar and the
run's manifest: ``mujoco_warnings``).

MuJoCo's handler is one per process: the first ``counted_warnings`` to enter installs ours
and the last to leave puts back what was there; a message is counted for the thread whose
MuJoCo call raised it (our worlds step in the calling thread), and passed to the handler
that was there before (dm_control, once imported, installs one that logs) or printed when
that thread is not counting.
"""
from __future__ import annotations

import ctypes
import sys
import threading
from contextlib import contextmanager
from typing import Iterator

import mujoco

_lock = threading.Lock()
_local = threading.local()
_users = 0
_previous = None


class WarningCount:
    """The warning messages one ``counted_warnings`` block met: ``count``, and the first
    ``KEEP`` of them in ``first``."""
    KEEP = 3

    def __init__(self) -> None:
        self.count = 0
        self.first: list[str] = []

    def add(self, message: str) -> None:
        self.count += 1
        if len(self.first) < self.KEEP:
            self.first.append(message)


def _handler(message: str) -> None:
    counts = getattr(_local, "counts", None)
    if counts:
        counts[-1].add(message)
    elif isinstance(_previous, ctypes._CFuncPtr):     # a C callback (dm_control's logs it): bytes
        _previous(message.encode())
    elif _previous is not None:
        _previous(message)
    else:                             # MuJoCo's own default, less its log file
        print(f"WARNING: {message}", file=sys.stderr, flush=True)


@contextmanager
def counted_warnings() -> Iterator[WarningCount]:
    """Within the block, this thread's MuJoCo warning messages are counted into the
    ``WarningCount`` it yields, not printed (nested blocks count into the innermost)."""
    global _users, _previous
    count = WarningCount()
    with _lock:
        if _users == 0:
            _previous = mujoco.get_mju_user_warning()
            mujoco.set_mju_user_warning(_handler)
        _users += 1
    stack = getattr(_local, "counts", None)
    if stack is None:
        stack = _local.counts = []
    stack.append(count)
    try:
        yield count
    finally:
        stack.pop()
        with _lock:
            _users -= 1
            if _users == 0:
                mujoco.set_mju_user_warning(_previous)
                _previous = None
