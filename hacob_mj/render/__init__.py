"""Off-screen rendering of episodes (MuJoCo's EGL back end, OSMesa as a fallback).

``filmstrip(world, m)`` gives the paper's Fig. 1 view of one movement (the arm at steps
17, 33 and 50, earlier poses faded); ``frames(world, m)`` every step for a GIF or MP4.
Nothing here imports mujoco before ``backend.ensure_backend`` has chosen the back end.
"""
from __future__ import annotations

from typing import Sequence

from .backend import RenderBackendError, ensure_backend
from .camera import CameraSpec, View
from .filmstrip import KEY_STEPS, compose
from .video import write_png, write_video

DEFAULT_GHOSTS = 4      # faded intermediate poses per filmstrip panel


def filmstrip(world, m, width: int = 480, height: int = 480, camera: CameraSpec | None = None,
              key_steps: Sequence[int] = KEY_STEPS, ghosts: int = DEFAULT_GHOSTS, labels: bool = True):
    """(image, record): the key steps side by side, each with ``ghosts`` faded earlier poses."""
    from .episode import EpisodeRenderer, record_episode

    with EpisodeRenderer(world.model, width, height, camera) as renderer:
        record = record_episode(world, m, renderer, key_steps, ghosts_per_key=ghosts)
    names = [f"step {s}" for s in record.steps] if labels else None
    return compose(record.frames, names), record


def frames(world, m, width: int = 480, height: int = 480, camera: CameraSpec | None = None):
    """The record of an episode with a frame at every one of its 50 steps."""
    from .episode import EpisodeRenderer, record_episode

    with EpisodeRenderer(world.model, width, height, camera) as renderer:
        return record_episode(world, m, renderer)


__all__ = ["CameraSpec", "KEY_STEPS", "RenderBackendError", "View", "compose", "ensure_backend",
           "filmstrip", "frames", "write_png", "write_video"]
