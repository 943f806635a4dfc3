"""What a trial's log needs in memory, checked before anything allocates it: an extra
digit in ``--iterations`` is then a message with the number, not numpy's MemoryError
after the setup (or a suite of dead workers).

The figure is a lower bound, the log's own arrays (float64 motor, sensory and interest
rows, an int16 module per episode); the learner's memory of the same episodes comes on
top, so a trial refused here could never have run, and one let through may still need
more.
"""
from __future__ import annotations

import os

UNITS = ("B", "KiB", "MiB", "GiB", "TiB", "PiB")


def format_bytes(n: float) -> str:
    for unit in UNITS:
        if abs(n) < 1024 or unit == UNITS[-1]:
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024.0
    raise AssertionError("unreachable")


def available_bytes() -> int | None:
    """Memory this machine can give now: MemAvailable plus free swap (Linux), else the
    available physical pages; None where neither is known (then nothing is refused)."""
    try:
        with open("/proc/meminfo") as fh:
            fields = dict(line.split(":", 1) for line in fh if ":" in line)
        kib = int(fields["MemAvailable"].split()[0]) + int(fields.get("SwapFree", "0 kB").split()[0])
        return kib * 1024
    except (OSError, KeyError, ValueError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, AttributeError):
        return None


def log_bytes(spec, episodes: int, flat: bool) -> int:
    """The trial log's arrays for ``episodes`` episodes of a world with ``spec``."""
    modules = 1 if flat else len(spec.hierarchy)
    return int(episodes) * (8 * (spec.motor_dim + spec.sensory_dim + modules) + 2)


def check_trial_memory(spec, condition, iterations: int, what: str = "--iterations", at_once: int = 1) -> None:
    """ValueError, naming ``what`` and the numbers, if ``at_once`` trials of ``iterations``
    iterations of ``condition`` (a Condition, or its configuration as a dict) on a world
    with ``spec`` cannot have their logs in this machine's memory."""
    config = condition if isinstance(condition, dict) else condition.as_dict()
    episodes = int(config.get("bootstrap", 0)) + int(iterations)
    need = log_bytes(spec, episodes, config.get("architecture") == "flat")
    have = available_bytes()
    if have is None or need * at_once <= have:
        return
    many = f"; {at_once} trials at once need {format_bytes(need * at_once)}" if at_once > 1 else ""
    raise ValueError(f"{what} {iterations}: a trial of {episodes} episodes needs at least {format_bytes(need)} of "
                     f"memory for its log alone{many}, and this machine has {format_bytes(have)} available")
