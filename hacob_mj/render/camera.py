"""Which camera renders an episode, and where a world point lands in its image.

``View`` reads the OpenGL camera MuJoCo itself built for a frame (``scene.camera`` after
``update_scene``), so it is exact for named model cameras, orthographic ones and the
free orbiting camera alike; tests use it to find the ball in the pixels.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraSpec:
    """A model camera by name, or a free camera orbiting ``lookat``.

    ``name=None`` with no free-camera field set means the model's first camera (the world's
    top-down view); any of ``lookat``/``distance``/``azimuth``/``elevation`` makes a free
    camera, the unset ones taken from the model's default view.
    """

    name: str | None = None
    lookat: tuple[float, float, float] | None = None
    distance: float | None = None
    azimuth: float | None = None
    elevation: float | None = None

    @property
    def is_free(self) -> bool:
        return any(v is not None for v in (self.lookat, self.distance, self.azimuth, self.elevation))


def resolve(model, spec: CameraSpec | None):
    """What ``Renderer.update_scene`` takes as ``camera``: a camera id or an MjvCamera."""
    import mujoco

    spec = spec or CameraSpec()
    if spec.is_free:
        if spec.name is not None:
            raise ValueError("give either a camera name or free-camera settings "
                             "(lookat/distance/azimuth/elevation), not both")
        cam = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(model, cam)
        if spec.lookat is not None:
            if len(spec.lookat) != 3 or not np.all(np.isfinite(spec.lookat)):
                raise ValueError(f"camera lookat must be 3 finite numbers; got {spec.lookat}")
            cam.lookat[:] = spec.lookat
        if spec.distance is not None:
            if not (np.isfinite(spec.distance) and spec.distance > 0):
                raise ValueError(f"camera distance must be > 0; got {spec.distance}")
            cam.distance = spec.distance
        if spec.azimuth is not None:
            cam.azimuth = spec.azimuth
        if spec.elevation is not None:
            cam.elevation = spec.elevation
        return cam
    names = camera_names(model)
    if spec.name is None:
        if not names:
            cam = mujoco.MjvCamera()
            mujoco.mjv_defaultFreeCamera(model, cam)
            return cam
        return 0
    if spec.name not in names:
        raise KeyError(f"no camera {spec.name!r} in the model; its cameras: "
                       f"{', '.join(names) or '(none)'} (or use free-camera settings)")
    return names.index(spec.name)


def camera_names(model) -> list[str]:
    import mujoco

    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, i) or f"camera{i}"
            for i in range(model.ncam)]


@dataclass(frozen=True)
class View:
    """The OpenGL camera of one rendered frame: enough to project world points into it.

    MuJoCo renders a mono image from the midpoint of its two stereo eye cameras and widens
    the frustum to the image's aspect ratio; both are taken into account.
    """

    pos: np.ndarray
    forward: np.ndarray
    up: np.ndarray
    frustum: tuple[float, float, float, float]   # center, bottom, top, near
    orthographic: bool
    width: int
    height: int

    @classmethod
    def of(cls, scene, width: int, height: int) -> "View":
        left, right = scene.camera[0], scene.camera[1]
        return cls(pos=0.5 * (np.array(left.pos) + np.array(right.pos)),
                   forward=np.array(left.forward), up=np.array(left.up),
                   frustum=(float(left.frustum_center), float(left.frustum_bottom),
                            float(left.frustum_top), float(left.frustum_near)),
                   orthographic=bool(left.orthographic), width=width, height=height)

    def project(self, points) -> np.ndarray:
        """(column, row) pixel coordinates of world points (n, 3); (0, 0) is the top-left
        corner of the top-left pixel."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        rel = pts - self.pos
        right = np.cross(self.forward, self.up)
        xc, yc, depth = rel @ right, rel @ self.up, rel @ self.forward
        center, bottom, top, near = self.frustum
        if not self.orthographic:
            if np.any(depth <= 0):
                raise ValueError("a point to project is behind the camera")
            xc, yc = xc * near / depth, yc * near / depth
        half_h = 0.5 * (top - bottom)
        half_w = half_h * self.width / self.height
        x_ndc = (xc - center) / half_w
        y_ndc = (yc - 0.5 * (top + bottom)) / half_h
        return np.stack([(x_ndc + 1) * 0.5 * self.width, (1 - y_ndc) * 0.5 * self.height], -1)
