"""Gymnasium environments of the tool-use worlds (the optional extra: ``pip install
'hacob-mj[gym]'``); importing this package registers them: the ids each world's entry
names (``envs.WorldEntry.gym``), and those of a world added later (``envs.add``).

    import gymnasium as gym
    import hacob_mj.gym                     # registers the ids below
    env = gym.make("hacob_mj/PlanarTools-v0", goal_space="object")

Both kinds are goal-conditioned, with the dict observations of Gymnasium-Robotics'
``GoalEnv`` (``observation``, ``achieved_goal``, ``desired_goal``) and a vectorised
``compute_reward`` (the negative distance), so that HER-style agents take them as they
are. The episodes are the worlds' own (``hacob_mj.envs``): no rule is reimplemented here.

- ``...Tools-v0``: one step is one whole episode of the world (``episode_env``).
- ``...ToolsSteps-v0``: one step is one control step of the dm_control task, 50 per
  episode (``steps_env``).

``gym.make(id, world=NAME)`` runs an episode environment on any registered world (for
instance ``planar_tools_kinematic``, the fast exact twin), a steps environment on any
world with a dm_control task (``hacob_mj.envs.dm_env_names()``).
"""
from __future__ import annotations

try:
    import gymnasium
except ImportError as err:  # pragma: no cover - exercised in a subprocess by the tests
    raise ImportError("hacob_mj.gym needs Gymnasium, an optional extra: pip install 'hacob-mj[gym]'") from err

from .. import envs

# what runs each kind of id (envs.GYM_KINDS)
ENTRY_POINTS = {"episode": "hacob_mj.gym.episode_env:ToolsEpisodeEnv", "steps": "hacob_mj.gym.steps_env:ToolsStepsEnv"}
# id -> (entry point, default keyword arguments, what it is), from the worlds' entries
ENVIRONMENTS: dict[str, tuple[str, dict, str]] = {}


def _register(entry: envs.WorldEntry) -> None:
    """Register the Gymnasium ids of a world's entry (``envs.on_add``: every world's)."""
    for env in entry.gym:
        ENVIRONMENTS[env.id] = (ENTRY_POINTS[env.kind], {"world": entry.name}, env.description)
        if env.id not in gymnasium.registry:
            gymnasium.register(env.id, entry_point=ENTRY_POINTS[env.kind], kwargs={"world": entry.name})


envs.on_add(_register)          # the worlds known now, and any added later

__all__ = ["ENTRY_POINTS", "ENVIRONMENTS"]
