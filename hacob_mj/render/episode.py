"""Render the frames of one episode of a MuJoCo world, off-screen.

The world runs the episode as usual (``world.run_episode(m, on_step)``); at each of its
control steps we record where every geom is and, at the steps asked for, render a frame.
A frame may carry *ghosts*: the moving geoms (arm, held stick, ball) as they were at
earlier steps, drawn in faded colours just behind the present pose, which is how the
paper's Fig. 1 shows a movement in one picture.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from .backend import INSTALL_HINT, RenderBackendError, ensure_backend
from .camera import CameraSpec, View, resolve

N_STEPS = 50
GHOST_FADE = (0.6, 0.3)       # oldest, newest ghost: how far its colour is mixed with white
GHOST_DEPTH = 0.013           # times the model's extent: how far behind ghosts are drawn
MOVED = 1e-4                  # a geom whose pose differs by more than this gets a ghost


@dataclass
class EpisodeRecord:
    """What an episode looked like: frames at ``steps`` (1-based) and every geom's pose."""

    m: np.ndarray
    episode: dict                     # run_episode's per-step records and its outcome
    steps: np.ndarray                 # (k,) 1-based step of each frame
    frames: np.ndarray                # (k, height, width, 3) uint8
    views: list[View]                 # the camera of each frame
    body_xpos: np.ndarray             # (50, nbody, 3) body positions after each step
    geom_xpos: np.ndarray             # (50, ngeom, 3)
    geom_xmat: np.ndarray             # (50, ngeom, 9)
    ghost_steps: list[tuple[int, ...]] = field(default_factory=list)  # per frame


class EpisodeRenderer:
    """An off-screen renderer for one model at one size and camera."""

    def __init__(self, model, width: int = 480, height: int = 480,
                 camera: CameraSpec | None = None):
        for name, value in (("width", width), ("height", height)):
            if not isinstance(value, (int, np.integer)) or not 16 <= value <= 4096:
                raise ValueError(f"image {name} must be an integer in [16, 4096]; got {value!r}")
        backend = ensure_backend()       # before mujoco is imported here
        import mujoco

        self.model = model
        self.width, self.height = int(width), int(height)
        self.camera = resolve(model, camera)
        # the off-screen buffer must hold the image (the MJCF default is 640 x 480)
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        try:
            self._renderer = mujoco.Renderer(model, self.height, self.width)
        except Exception as err:  # the GL back end's errors have no common type
            raise RenderBackendError(
                f"cannot create an off-screen renderer with MUJOCO_GL={backend}: {err}; "
                + INSTALL_HINT) from err
        self._dynamic = model.body_weldid[model.geom_bodyid] != 0

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def render(self, data, ghosts: Sequence[tuple[np.ndarray, np.ndarray]] = ()) -> tuple[np.ndarray, View]:
        """The image of ``data`` (its kinematics must be current), with ghost poses
        (geom_xpos (ngeom, 3), geom_xmat (ngeom, 9)), oldest first, drawn faded behind it."""

        self._renderer.update_scene(data, camera=self.camera)
        scene = self._renderer.scene
        if ghosts:
            self._add_ghosts(scene, data, ghosts)
        return self._renderer.render(), View.of(scene, self.width, self.height)

    def _add_ghosts(self, scene, data, ghosts) -> None:
        import mujoco

        present = {}
        for i in range(scene.ngeom):
            g = scene.geoms[i]
            if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and self._dynamic[g.objid]:
                present[int(g.objid)] = i
        back = ghost_shift(self.model, scene)
        n = len(ghosts)
        for k, (xpos, xmat) in enumerate(ghosts):
            fade = GHOST_FADE[0] + (GHOST_FADE[1] - GHOST_FADE[0]) * (k / max(n - 1, 1))
            for gid, i in present.items():
                moved = (np.abs(xpos[gid] - data.geom_xpos[gid]).max() > MOVED
                         or np.abs(xmat[gid] - data.geom_xmat[gid]).max() > MOVED)
                if not moved:
                    continue
                if scene.ngeom >= scene.maxgeom:
                    return
                src = scene.geoms[i]
                rgba = np.array(src.rgba, dtype=np.float32)
                rgba[:3] = rgba[:3] + (1.0 - rgba[:3]) * fade
                rgba[3] = 1.0
                dst = scene.geoms[scene.ngeom]
                mujoco.mjv_initGeom(dst, int(src.type), np.array(src.size), xpos[gid] + back,
                                    np.asarray(xmat[gid], dtype=float), rgba)
                dst.size[:] = src.size     # mjv_initGeom reads model-style sizes
                dst.dataid = src.dataid
                dst.castshadow = 0
                scene.ngeom += 1


def ghost_shift(model, scene) -> np.ndarray:
    """Where ghosts are drawn relative to their pose: further from the camera, so that the
    present arm and sticks are drawn over them, yet in front of what lies behind (boxes,
    floor). In the planar world that is 0.04 below: its geoms are drawn at z offsets of a
    few centimetres (arm 0.04, ball 0.03, sticks 0.02, boxes -0.05, floor -0.08)."""
    return np.asarray(scene.camera[0].forward) * (GHOST_DEPTH * model.stat.extent)


def ghost_schedule(key_steps: Sequence[int], per_key: int) -> list[tuple[int, ...]]:
    """For each key step (1-based), the earlier steps drawn as its ghosts: ``per_key``
    steps evenly spaced from the previous key step (or step 1) up to just before it."""
    out, previous = [], 1
    for key in key_steps:
        if per_key <= 0 or key <= previous:
            out.append(())
        else:
            spaced = np.linspace(previous, key, per_key + 1)[:-1]
            out.append(tuple(sorted({int(round(g)) for g in spaced} - {key})))
        previous = key
    return out


def check_steps(steps: Iterable[int]) -> list[int]:
    steps = [int(s) for s in steps]
    if not steps:
        raise ValueError("no steps to render")
    bad = [s for s in steps if not 1 <= s <= N_STEPS]
    if bad:
        raise ValueError(f"steps are 1-based in [1, {N_STEPS}]; got {bad}")
    if steps != sorted(set(steps)):
        raise ValueError(f"steps must be increasing and distinct; got {steps}")
    return steps


def record_episode(world, m, renderer: EpisodeRenderer, steps: Iterable[int] | None = None,
                   ghosts_per_key: int = 0) -> EpisodeRecord:
    """Run one episode of ``world`` (from rest) with motor parameters ``m`` and render the
    frames at ``steps`` (1-based; default every step), each with the ghosts of
    ``ghost_schedule(steps, ghosts_per_key)`` (none when it is 0)."""
    import mujoco

    steps = check_steps(range(1, N_STEPS + 1) if steps is None else steps)
    if ghosts_per_key < 0:
        raise ValueError(f"ghosts per key step must be >= 0; got {ghosts_per_key}")
    schedule = dict(zip(steps, ghost_schedule(steps, ghosts_per_key)))
    model = world.model
    if renderer.model is not model:
        raise ValueError("the renderer was built for another model than this world's")
    body_xpos = np.zeros((N_STEPS, model.nbody, 3))
    geom_xpos = np.zeros((N_STEPS, model.ngeom, 3))
    geom_xmat = np.zeros((N_STEPS, model.ngeom, 9))
    frames, views, ghost_steps = [], [], []
    seen = []

    def on_step(t, model, data):
        step = int(t) + 1
        if not 1 <= step <= N_STEPS:
            raise ValueError(f"run_episode reported step index {t}; expected 0..{N_STEPS - 1}")
        # after mj_step the positions in data are those the step started from: bring the
        # kinematics up to qpos (the next mj_step recomputes them anyway)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_camlight(model, data)
        body_xpos[step - 1] = data.xpos
        geom_xpos[step - 1] = data.geom_xpos
        geom_xmat[step - 1] = data.geom_xmat
        seen.append(step)
        if step in schedule:
            ghosts = [(geom_xpos[g - 1], geom_xmat[g - 1]) for g in schedule[step]]
            image, view = renderer.render(data, ghosts)
            frames.append(image)
            views.append(view)
            ghost_steps.append(schedule[step])

    episode = world.run_episode(np.asarray(m, dtype=float), on_step=on_step)
    if seen != list(range(1, N_STEPS + 1)):
        raise ValueError(f"run_episode called on_step for steps {seen[:3]}...{seen[-3:]}, "
                         f"expected each of 1..{N_STEPS} once, in order")
    return EpisodeRecord(m=np.asarray(m, dtype=float), episode=episode, steps=np.array(steps),
                         frames=np.stack(frames), views=views, body_xpos=body_xpos,
                         geom_xpos=geom_xpos, geom_xmat=geom_xmat, ghost_steps=ghost_steps)
