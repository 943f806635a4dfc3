"""One trial: the bootstrap then ``iterations`` iterations of a condition on a world.

A trial is a pure function of (world, condition and its configuration, seed,
iterations): one ``numpy.random.default_rng(seed)`` drives every random choice and the
worlds are deterministic, so the saved file has the same bytes on every run (the wall
time goes in the timing sidecar, not in the file).
"""
from __future__ import annotations

import time
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..version import __version__
from ..envs.base import SimulationError
from ..envs.mujoco_messages import counted_warnings
from ..agent.architecture import Learner
from ..agent.conditions import Condition, make_condition, with_overrides
from ..trial_log import TrialLog, record_world_revision, save_timing

PROGRESS_EVERY = 100     # on_progress is called every this many episodes, and at the end


@dataclass
class Trial:
    """A trial's log, its wall time and the MuJoCo warning messages it met (counted, not
    printed: every one in an episode the world ran again, or the trial would have failed;
    ``envs.mujoco_messages``)."""
    log: TrialLog
    wall_time_s: float
    mujoco_warnings: int = 0

    def save(self, path) -> Path:
        """Write the trial file (atomic) and its timing sidecar."""
        out = self.log.save(path)
        save_timing(out, self.wall_time_s, episodes=self.log.n, mujoco_warnings=self.mujoco_warnings)
        return out


def _world(env):
    if isinstance(env, str):
        from .. import envs
        return envs.load(env)
    if not hasattr(env, "spec") or not hasattr(env, "execute"):
        raise ValueError(f"env must be a world name or a World; got {type(env).__name__}")
    return env


def _condition(condition, overrides) -> Condition:
    if isinstance(condition, Condition):
        return with_overrides(condition, overrides)
    if isinstance(condition, str):
        return make_condition(condition, overrides)
    raise ValueError(f"condition must be a name or a Condition; got {type(condition).__name__}")


def _count(name, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{name} must be a non-negative integer; got {value!r}")
    return int(value)


def run_trial(env, condition, iterations: int, seed: int, overrides: dict | None = None,
              progress: bool = False,
              on_progress: Callable[[int, int], None] | None = None) -> Trial:
    """Run one trial and return its log (not saved: ``Trial.save(path)``).

    ``env``: a world name (``envs.load``) or a World; ``condition``: a name of
    ``CONDITIONS`` or a Condition; ``overrides``: condition fields to replace.
    ``progress``: a tqdm bar. ``on_progress(done, total)``: called with the number of
    episodes done (bootstrap included) every ``PROGRESS_EVERY`` episodes and at the end,
    e.g. to drive one bar over many trials.
    """
    iterations = _count("iterations", iterations)
    seed = _count("seed", seed)
    cond = _condition(condition, overrides)
    world = _world(env)
    spec = world.spec
    learner = Learner(spec, cond)
    rng = np.random.default_rng(seed)
    n = cond.bootstrap + iterations

    M = np.empty((n, spec.motor_dim))
    S = np.empty((n, spec.sensory_dim))
    babbling = np.empty(n, dtype=np.int16)
    interests = None if learner.defers_interest else np.empty((n, learner.n_modules))
    tool_it, tool_goal, tool_mod = [], [], []
    numbers = learner.numbers

    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n, desc=f"{cond.name} seed {seed}", unit="it", mininterval=0.5)
    start = time.perf_counter()
    # the bar closed however the loop ends (a tqdm bar is its own context manager)
    with bar if bar is not None else nullcontext(), counted_warnings() as messages:
        for t in range(n):
            plan = learner.plan_bootstrap(rng) if t < cond.bootstrap else learner.plan(rng)
            try:
                s = world.execute(plan.m)
            except SimulationError as exc:     # say where: the trial is deterministic, a rerun fails there too
                raise SimulationError(
                    f"{cond.name} seed {seed} on {spec.name}, episode {t} of {n} (bootstrap included): {exc}; "
                    f"its motor vector: [{', '.join(repr(float(v)) for v in np.asarray(plan.m))}]"
                ) from exc
            learner.learn(plan, plan.m, s)
            M[t] = plan.m
            S[t] = s
            babbling[t] = -1 if plan.babbling < 0 else numbers[plan.babbling]
            if not learner.defers_interest:
                interests[t] = learner.interests()
            for _, goal, chosen in plan.tools:
                tool_it.append(t)
                tool_goal.append(goal)
                tool_mod.append(numbers[chosen])
            if bar is not None:
                bar.update(1)
            if on_progress is not None and ((t + 1) % PROGRESS_EVERY == 0 or t + 1 == n):
                on_progress(t + 1, n)
    if learner.defers_interest:
        interests = learner.interest_log()          # scored now, the same numbers
    wall = time.perf_counter() - start

    goal_dim = _tool_goal_dim(spec)
    log = TrialLog(
        m=M, s=S, babbling_module=babbling, interests=interests,
        tool_iteration=np.array(tool_it, dtype=np.int32),
        tool_goal=np.array(tool_goal, dtype=float).reshape(len(tool_goal), goal_dim),
        tool_choice=np.array(tool_mod, dtype=np.int16),
        meta={
            "version": __version__,
            "env": spec.name,
            "dmp": spec.dmp,
            "condition": cond.name,
            "seed": seed,
            "iterations": iterations,
            "bootstrap": cond.bootstrap,
            "config": cond.as_dict(),
            "modules": [int(x) for x in numbers],
        },
    )
    record_world_revision(log.meta, spec.revision)
    return Trial(log=log, wall_time_s=wall, mujoco_warnings=messages.count)


def _tool_goal_dim(spec) -> int:
    """Dimension of the tool-choice goals (the chooser's input space, S_object in 2D), the
    same for every condition of a world (flat ones log none); 0 if the world has no choice."""
    for number in spec.tool_choice:
        return spec.spaces[spec.module(number).input].dim
    return 0
