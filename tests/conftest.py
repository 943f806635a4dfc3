"""Choose MuJoCo's off-screen OpenGL back end before any test imports mujoco.

MuJoCo reads MUJOCO_GL once, at its first import, and many test modules import it; the
render tests need an off-screen back end (EGL, else OSMesa), so it is chosen here, first.
Where none works, only tests/test_render.py fails, with the reason; the others never render.
"""
from hacob_mj.render.backend import RenderBackendError, ensure_backend

try:
    ensure_backend()
except RenderBackendError:
    pass
