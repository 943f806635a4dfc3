"""The tool-choice map (Fig. 6) and interests over time (Fig. 3), read from a trial log."""
from __future__ import annotations

import numpy as np

from ..envs.spec import WorldSpec
from ..trial_log import TrialLog


def tool_choice_map(log: TrialLog, spec: WorldSpec) -> dict:
    """Every goal a tool-choosing module chose, with the module it delegated to.

    ``options`` are the candidate modules in the spec's order (2-D: 3 = stick 1, 6 =
    stick 2); ``tool`` is the position of the choice in ``options`` (0 = first tool).
    """
    choice = np.asarray(log.tool_choice, dtype=np.int64)
    options = tuple(o for opts in spec.tool_choice.values() for o in opts)
    unknown = sorted(set(np.unique(choice).tolist()) - set(options))
    if unknown:
        raise ValueError(f"tool choices name modules {unknown}, not among the world's options {options}")
    tool = np.array([options.index(c) for c in choice], dtype=np.int64) if choice.size else np.zeros(0, np.int64)
    return {"iteration": np.asarray(log.tool_iteration, dtype=np.int64),
            "goal": np.asarray(log.tool_goal, dtype=float), "choice": choice,
            "tool": tool, "options": options}


def interests_over_time(log: TrialLog, spec: WorldSpec, every: int = 100) -> dict:
    """Module interests sampled every ``every`` episodes, with the module names (from the
    log's ``modules`` meta, which the trial runner writes; one column for flat conditions)."""
    interests = np.asarray(log.interests, dtype=float)
    if interests.ndim != 2:
        raise ValueError(f"interests must be 2-D, got shape {interests.shape}")
    rows = np.arange(every - 1, interests.shape[0], every) if interests.shape[0] >= every else np.array([interests.shape[0] - 1])
    numbers = log.meta.get("modules")
    if numbers is not None and len(numbers) == interests.shape[1] and interests.shape[1] > 1:
        names = [f"{n}: {spec.module(int(n)).name}" for n in numbers]
    else:
        names = [f"module {j + 1}" for j in range(interests.shape[1])]
    return {"iteration": rows + 1, "interests": interests[rows], "names": names}
