"""Seed lists as people write them (``--seeds 10-19``) and as reports print them
(``0-2, 5``): a leaf, so that the suites and the report share one spelling."""
from __future__ import annotations

import re
from collections import Counter

MAX_SEEDS = 100_000      # in one --seeds range (a typo like 0-1000000000 would fill memory)


def parse_seeds(text: str) -> tuple[int, ...]:
    """Seeds written as ``10-19``, ``0,5,7`` or ``0-9,20-29`` (ranges inclusive)."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError("--seeds: give seeds as A-B or a comma-separated list, e.g. 10-19 or 0,5,7")
    seeds: list[int] = []
    for item in text.split(","):
        item = item.strip()
        match = re.fullmatch(r"(\d+)(?:\s*-\s*(\d+))?", item)
        if not match:
            raise ValueError(f"--seeds: {item!r} is not a seed or a range A-B of non-negative integers "
                             f"(in {text!r})")
        first = int(match.group(1))
        last = int(match.group(2)) if match.group(2) is not None else first
        if last < first:
            raise ValueError(f"--seeds: the range {item!r} runs backwards (write {last}-{first})")
        if last - first >= MAX_SEEDS:
            raise ValueError(f"--seeds: the range {item!r} holds more than {MAX_SEEDS} seeds")
        seeds.extend(range(first, last + 1))
    repeated = sorted(s for s, k in Counter(seeds).items() if k > 1)
    if repeated:
        raise ValueError(f"--seeds: seed(s) {format_seeds(repeated)} given twice in {text!r}")
    return tuple(seeds)


def format_seeds(seeds) -> str:
    """Seeds as ranges: (0, 1, 2, 5) -> '0-2, 5'."""
    seeds = sorted(set(int(s) for s in seeds))
    parts, start = [], None
    for i, s in enumerate(seeds):
        if start is None:
            start = s
        if i + 1 == len(seeds) or seeds[i + 1] != s + 1:
            parts.append(str(start) if start == s else f"{start}-{s}")
            start = None
    return ", ".join(parts)
