"""Pick the episode of a trial to replay: by iteration, or the first time something happened.

Iterations are the trial file's rows, 0-based, the bootstrap included (rows 0-99 with the
default 100-episode bootstrap), as in the measures. Events read the logged outcomes with
the world's own behaviour rule (``hacob_mj.analysis.behaviour``) and box index, so any
world with a ``WorldSpec`` works.
"""
from __future__ import annotations

import numpy as np

from ..envs.spec import WorldSpec

EVENTS = {
    "first-grasp": "the first iteration whose behaviour is 'stick' or 'object' (a stick was moved)",
    "first-ball": "the first iteration whose behaviour is 'object' (the ball was moved)",
    "first-box": "the first iteration whose ball ended in a box",
}


def event_mask(s: np.ndarray, spec: WorldSpec, event: str) -> np.ndarray:
    """Which iterations (rows of ``s``) show ``event``."""
    if event not in EVENTS:
        raise ValueError(f"unknown event {event!r}; events: {', '.join(EVENTS)}")
    s = np.asarray(s, dtype=float)
    if s.ndim != 2 or s.shape[1] != spec.sensory_dim:
        raise ValueError(f"outcomes of world {spec.name!r} have shape (n, {spec.sensory_dim}); "
                         f"got {s.shape}")
    if event == "first-box":
        if spec.box_index is None:
            raise ValueError(f"world {spec.name!r} has no boxes: no 'first-box' event")
        return s[:, spec.box_index] > 0
    from ..analysis.behaviour import OBJECT, STICK, behaviour  # lazily: the CLI imports this module

    codes = behaviour(s, spec.behaviour)
    if event == "first-ball":
        return codes == OBJECT
    return (codes == STICK) | (codes == OBJECT)


def find_event(s: np.ndarray, spec: WorldSpec, event: str) -> int:
    """The first iteration showing ``event``; ValueError if it never happens."""
    hits = np.flatnonzero(event_mask(s, spec, event))
    if hits.size == 0:
        raise ValueError(f"event {event!r} ({EVENTS[event]}) never happens in the "
                         f"{np.shape(s)[0]} iterations of this trial")
    return int(hits[0])


def check_iteration(k: int, n: int) -> int:
    if not 0 <= k < n:
        raise ValueError(f"iteration {k} is not in this trial: its iterations are 0..{n - 1} "
                         "(0-based rows, the bootstrap included)")
    return int(k)


def behaviour_name(s_row: np.ndarray, spec: WorldSpec) -> str:
    from ..analysis.behaviour import CATEGORIES, behaviour

    return CATEGORIES[int(behaviour(np.asarray(s_row, dtype=float)[None, :], spec.behaviour)[0])]
