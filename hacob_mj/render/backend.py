"""Choose MuJoCo's off-screen OpenGL back end before mujoco is imported.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, and PyOpenGL fixes its
platform on first use, so a failed back end cannot be swapped for another inside the same
process. We therefore try each candidate (EGL first, then OSMesa) in a short child
process that renders one tiny frame, and set ``MUJOCO_GL`` to the first that works. A
value the user set is respected and not probed.
"""
from __future__ import annotations

import os
import subprocess
import sys

CANDIDATES = ("egl", "osmesa")
OFFSCREEN = {"egl", "osmesa"}
INSTALL_HINT = ("install Mesa's EGL (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 "
                "libgl1-mesa-dri, as scripts/ci_system_deps.sh does) or OSMesa (libosmesa6)")

# Renders one 8x8 frame of an empty model: fails exactly when a Renderer would.
_PROBE = (
    "import mujoco\n"
    "m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>')\n"
    "d = mujoco.MjData(m)\n"
    "r = mujoco.Renderer(m, 8, 8)\n"
    "r.update_scene(d)\n"
    "assert r.render().shape == (8, 8, 3)\n"
    "r.close()\n"
)

_chosen: str | None = None


class RenderBackendError(RuntimeError):
    """No off-screen OpenGL back end works on this machine (the message says what to do)."""


def probe(backend: str, timeout: float = 120.0) -> str | None:
    """None if MuJoCo can render with ``backend`` here, else the reason (last error line)."""
    env = dict(os.environ, MUJOCO_GL=backend)   # PYOPENGL_PLATFORM, if set, as here
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"timed out after {timeout:.0f} s"
    if done.returncode == 0:
        return None
    lines = [line for line in done.stderr.strip().splitlines() if line.strip()]
    return lines[-1] if lines else f"exit status {done.returncode}"


def _mujoco_gl_at_import() -> str | None:
    """The MUJOCO_GL value mujoco saw, if it is already imported (None if not imported)."""
    if "mujoco" not in sys.modules:
        return None
    try:
        from mujoco.rendering.classic import gl_context
        return getattr(gl_context, "_MUJOCO_GL", "")
    except ImportError:  # pragma: no cover - other mujoco layouts
        return os.environ.get("MUJOCO_GL", "").lower()


def ensure_backend() -> str:
    """Make sure MuJoCo will render off-screen; return the back end's name.

    Call before anything imports mujoco. Raises RenderBackendError with what to do when
    no back end works, or when mujoco was already imported with an on-screen one.
    """
    global _chosen
    if _chosen is not None:
        return _chosen
    imported_with = _mujoco_gl_at_import()
    if imported_with is not None:
        if imported_with in OFFSCREEN:
            _chosen = imported_with
            return _chosen
        raise RenderBackendError(
            f"mujoco was imported with MUJOCO_GL={imported_with or '(unset)'}, which is not an "
            f"off-screen back end; set MUJOCO_GL=egl (or osmesa) before starting Python")
    requested = os.environ.get("MUJOCO_GL", "").strip().lower()
    if requested:
        _chosen = requested  # the user's choice; errors surface when rendering
        return _chosen
    reasons = []
    for backend in CANDIDATES:
        reason = probe(backend)
        if reason is None:
            os.environ["MUJOCO_GL"] = backend
            _chosen = backend
            return _chosen
        reasons.append(f"{backend}: {reason}")
    hint = INSTALL_HINT
    if os.environ.get("PYOPENGL_PLATFORM"):
        hint = (f"PYOPENGL_PLATFORM={os.environ['PYOPENGL_PLATFORM']} is set and restricts "
                f"PyOpenGL to that platform: unset it, or {hint}")
    raise RenderBackendError("no off-screen OpenGL back end works here ("
                             + "; ".join(reasons) + "); " + hint)
