"""Hand-built trial logs with a known behaviour schedule and known positions.

The measures' tests (and anyone checking the report pipeline without running the
learner) need trials whose categories, grid cells and tool choices are known exactly.
Outcomes start at the middle of the world's sensory bounds with the behaviour rule's
entries at rest; a 'stick' episode moves the stick entries, an 'object' episode the
object (and stick) entries, by more than the rule's tolerance.
"""
from __future__ import annotations

import numpy as np

from .. import envs
from ..trial_log import TrialLog
from .behaviour import _moved

SHIFT = 0.1


def _enforce(s: np.ndarray, entries, moved: np.ndarray, tolerance: float) -> None:
    for index, rest in entries:
        s[~moved, index] = rest
    away = _moved(s, entries, tolerance)
    index, rest = entries[0]
    s[moved & ~away, index] = rest + SHIFT


def synthetic_log(codes, *, env: str = "planar_tools_kinematic", condition: str = "H-P-AMB",
                  seed: int = 0, bootstrap: int = 100, positions: dict | None = None,
                  boxes=None, tool_choices=None, n_modules: int | None = None) -> TrialLog:
    """A complete TrialLog of ``len(codes)`` episodes (bootstrap included).

    codes: per-episode category (0 hand, 1 stick, 2 object); positions: exploration name
    -> (n, 2) final positions written at the spec's indices; boxes: per-episode box
    number; tool_choices: (iterations, goals (k, d), chosen modules).
    """
    spec = envs.spec(env)
    codes = np.asarray(codes)
    n = codes.shape[0]
    s = np.tile(0.5 * (spec.sensory_low + spec.sensory_high), (n, 1))
    for name, xy in (positions or {}).items():
        ix, iy = spec.exploration[name]
        s[:, ix], s[:, iy] = np.asarray(xy)[:, 0], np.asarray(xy)[:, 1]
    # the categories win over the positions where they disagree: a stick or the ball
    # that did not move is at rest, one that moved is away from rest
    rule = spec.behaviour
    _enforce(s, rule.stick, codes >= 1, rule.tolerance)
    _enforce(s, rule.object, codes == 2, rule.tolerance)
    if spec.box_index is not None:
        s[:, spec.box_index] = 0 if boxes is None else np.asarray(boxes)
    flat = condition.startswith("F-")
    k = 1 if flat else (n_modules or len(spec.hierarchy))
    rng = np.random.default_rng(seed)
    interests = np.cumsum(rng.uniform(0, 1e-3, (n, k)), axis=0)
    it, goal, choice = tool_choices if tool_choices is not None else (np.zeros(0), np.zeros((0, 2)), np.zeros(0))
    return TrialLog(
        m=rng.uniform(-1, 1, (n, spec.motor_dim)), s=s,
        babbling_module=np.where(np.arange(n) < bootstrap, -1, 1), interests=interests,
        tool_iteration=np.asarray(it), tool_goal=np.asarray(goal), tool_choice=np.asarray(choice),
        meta={"version": 1, "env": env, "dmp": spec.dmp, "condition": condition, "seed": seed,
              "iterations": n - bootstrap, "bootstrap": bootstrap, "config": _config(condition, bootstrap),
              "modules": [1] if flat else [m.number for m in spec.hierarchy][:k]},
    )


def _config(condition: str, bootstrap: int) -> dict:
    """The configuration a real trial of ``condition`` records (so that the report names
    its row after the condition), with this bootstrap."""
    from ..agent.conditions import CONDITIONS
    base = CONDITIONS[condition].as_dict() if condition in CONDITIONS else {"name": condition}
    return {**base, "bootstrap": bootstrap}


def waves_codes(n: int, stick_start: int, object_start: int, stick_pct: float = 25.0,
                object_pct: float = 15.0, seed: int = 0) -> np.ndarray:
    """Episode categories of an idealised overlapping-waves trial: stick episodes at
    ``stick_pct`` % from ``stick_start``, object episodes at ``object_pct`` % from
    ``object_start`` (random order, fixed seed)."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(0, 100, n)
    t = np.arange(n)
    codes = np.zeros(n, dtype=np.int8)
    codes[(t >= stick_start) & (u < stick_pct)] = 1
    codes[(t >= object_start) & (u >= stick_pct) & (u < stick_pct + object_pct)] = 2
    return codes
