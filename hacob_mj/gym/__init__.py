"""Gymnasium environments of the tool-use worlds (the optional extra: ``pip install
'hacob-mj[gym]'``); importing this package registers them.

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

# id -> (entry point, default keyword arguments, what it is)
ENVIRONMENTS = {
    "hacob_mj/PlanarTools-v0": (
        "hacob_mj.gym.episode_env:ToolsEpisodeEnv", {"world": "planar_tools"},
        "one episode per step: action = the 12 motor parameters, achieved goal = the outcome"),
    "hacob_mj/PlanarToolsSteps-v0": (
        "hacob_mj.gym.steps_env:ToolsStepsEnv", {"world": "planar_tools"},
        "50 control steps of 4 commands, proprioception observed, goal in an outcome space"),
    "hacob_mj/Arm3DTools-v0": (
        "hacob_mj.gym.episode_env:ToolsEpisodeEnv", {"world": "arm3d_tools"},
        "one episode per step: action = the 15 motor parameters, achieved goal = the outcome"),
    "hacob_mj/Arm3DToolsSteps-v0": (
        "hacob_mj.gym.steps_env:ToolsStepsEnv", {"world": "arm3d_tools"},
        "50 control steps of 5 commands, proprioception observed, goal in an outcome space"),
}

for _id, (_entry, _kwargs, _) in ENVIRONMENTS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(_id, entry_point=_entry, kwargs=dict(_kwargs))

__all__ = ["ENVIRONMENTS"]
