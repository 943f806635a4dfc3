"""The base of both Gymnasium environments: goals in an outcome space, their reward, the
reset protocol and off-screen frames.

A goal space is one of the world's sensory spaces (``spec.spaces``: hand, stick1,
stick2, object, boxes) or ``"outcome"``, the whole outcome vector; the HACOB learner
samples its goals uniformly within the same bounds, and so does ``reset``.
"""
from __future__ import annotations

from dataclasses import dataclass

import gymnasium
import numpy as np
from gymnasium import spaces

from ..envs.spec import WorldSpec

WHOLE = "outcome"


@dataclass(frozen=True)
class GoalSpace:
    """A slice of the outcome vector and its bounds."""

    name: str
    slice: slice
    low: np.ndarray
    high: np.ndarray

    @classmethod
    def of(cls, spec: WorldSpec, name: str) -> "GoalSpace":
        if name == WHOLE:
            return cls(name, slice(0, spec.sensory_dim), spec.sensory_low.copy(), spec.sensory_high.copy())
        if name not in spec.spaces:
            raise ValueError(f"unknown goal space {name!r} for world {spec.name!r}; "
                             f"choose one of {', '.join([*spec.spaces, WHOLE])}")
        sp = spec.spaces[name]
        return cls(name, sp.slice, sp.low.copy(), sp.high.copy())

    def box(self) -> spaces.Box:
        return spaces.Box(self.low, self.high, dtype=np.float64)

    def check(self, goal) -> np.ndarray:
        """A goal given in ``reset(options={"goal": ...})``: shape, finite, in bounds."""
        g = np.array(goal, dtype=np.float64)
        n = self.low.shape[0]
        if g.shape != (n,):
            raise ValueError(f"a goal in space {self.name!r} has shape ({n},); got {g.shape}")
        if not np.isfinite(g).all():
            raise ValueError(f"the goal must be finite; got {g}")
        if (g < self.low).any() or (g > self.high).any():
            raise ValueError(f"the goal {g} lies outside the bounds of space {self.name!r}: "
                             f"low {self.low}, high {self.high}")
        return g


class ToolsGoalEnv(gymnasium.Env):
    """Base of both environments: goal sampling on reset, ``compute_reward``, rendering.

    Subclasses set ``action_space`` and ``_observation_box`` and implement ``_start()``
    (-> observation, outcome, info at the episode's start), ``_advance(action)`` (->
    observation, outcome, terminated, info) and ``_scene()`` (-> MjModel, MjData to draw).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}    # a control step is 0.04 s

    def _setup(self, spec: WorldSpec, goal_space: str, render_mode: str | None) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}; "
                             f"got {render_mode!r}")
        self.render_mode = render_mode
        self.goal = GoalSpace.of(spec, goal_space)
        self.observation_space = spaces.Dict({
            "observation": self._observation_box,
            "achieved_goal": self.goal.box(),
            "desired_goal": self.goal.box(),
        })
        self._desired = None
        self._done = True
        self._renderer = None

    def _obs(self, observation: np.ndarray, outcome: np.ndarray) -> dict[str, np.ndarray]:
        return {"observation": np.array(observation, dtype=np.float64),
                "achieved_goal": np.array(outcome[self.goal.slice], dtype=np.float64),
                "desired_goal": self._desired.copy()}

    # ------------------------------------------------------------------ Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new episode from rest, with ``options["goal"]`` as the desired goal, or one
        drawn uniformly in the goal space with the generator ``seed`` starts."""
        super().reset(seed=seed)
        options = dict(options or {})
        goal = options.pop("goal", None)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}; the only one is 'goal'")
        self._desired = (self.goal.check(goal) if goal is not None
                         else self.np_random.uniform(self.goal.low, self.goal.high))
        observation, outcome, info = self._start()
        self._done = False
        return self._obs(observation, outcome), info

    def step(self, action):
        """One step. An action outside ``action_space`` is clipped into it, as the world
        clips motor parameters and the 2016 code clipped its commands (an agent's Gaussian
        noise may step out); ``info["action_clipped"]`` says whether it was. Wrong shapes,
        NaN and inf are refused."""
        if self._done:
            raise gymnasium.error.ResetNeeded("the episode is over: call reset() before step()")
        action = np.asarray(action, dtype=np.float64)
        if action.shape != self.action_space.shape:
            raise ValueError(f"an action has shape {self.action_space.shape}; got {action.shape}")
        if not np.isfinite(action).all():
            raise ValueError(f"an action must be finite; got {action}")
        inside = np.clip(action, self.action_space.low, self.action_space.high)
        observation, outcome, terminated, info = self._advance(inside)
        info["action_clipped"] = bool((inside != action).any())
        self._done = terminated
        obs = self._obs(observation, outcome)
        reward = float(self.compute_reward(obs["achieved_goal"], obs["desired_goal"], info))
        return obs, reward, terminated, False, info

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        """Minus the Euclidean distance between goals, over the last axis (a batch of
        relabelled goals at once, as HER does); ``info`` is not used."""
        a = np.asarray(achieved_goal, dtype=np.float64)
        d = np.asarray(desired_goal, dtype=np.float64)
        n = self.goal.low.shape[0]
        if a.shape[-1:] != (n,) or d.shape[-1:] != (n,):
            raise ValueError(f"goals in space {self.goal.name!r} have {n} values on the last axis; "
                             f"got shapes {a.shape} and {d.shape}")
        return -np.linalg.norm(a - d, axis=-1)

    def render(self):
        """The scene now (after a reset: at rest), as an (height, width, 3) uint8 image."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; make the environment "
                                  "with render_mode='rgb_array'")
            return None
        import mujoco

        model, data = self._scene()
        mujoco.mj_camlight(model, data)      # a derived field only; the state is untouched
        return self._renderer.render(data)[0]

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # ------------------------------------------------------------------ rendering
    def _make_renderer(self, model, width: int, height: int, camera: str | None) -> None:
        """The off-screen renderer (EGL, else OSMesa: ``hacob_mj.render``), made now so
        that a bad size, camera or back end is reported at construction."""
        from ..render.camera import CameraSpec
        from ..render.episode import EpisodeRenderer

        self._renderer = EpisodeRenderer(model, width, height, CameraSpec(name=camera))


def prepare_rendering(render_mode: str | None) -> None:
    """Choose the off-screen back end before anything imports mujoco (MuJoCo reads
    MUJOCO_GL once); a no-op without rendering."""
    if render_mode is not None:
        from ..render.backend import ensure_backend
        ensure_backend()
