"""Choose MuJoCo's off-screen OpenGL back end before any test imports mujoco; shared
fixtures.

MuJoCo reads MUJOCO_GL once, at its first import, and many test modules import it; the
render tests need an off-screen back end (EGL, else OSMesa), so it is chosen here, first.
Where none works, only tests/test_render.py fails, with the reason; the others never render.
"""
from hacob_mj.render.backend import RenderBackendError, ensure_backend

try:
    ensure_backend()
except RenderBackendError:
    pass


import numpy as np  # noqa: E402 (after the back end is chosen)
import pytest  # noqa: E402


@pytest.fixture(scope="session")
def motor_sets():
    """``motor_sets(world)``: a random m, one that grasps a stick and one that moves the
    ball, found by a seeded search (on the kinematic twin for planar_tools, on the world
    itself for arm3d_tools) once per session."""
    from hacob_mj import envs
    from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour

    found = {}

    def get(world: str) -> dict[str, np.ndarray]:
        if world not in found:
            planar = world == "planar_tools"
            search = envs.load("planar_tools_kinematic" if planar else world)
            rule, dim = search.spec.behaviour, search.motor_dim
            rng = np.random.default_rng(11)
            M = rng.uniform(-1, 1, (4000 if planar else 6000, dim))
            stick = M[behaviour(search.execute_batch(M), rule) == STICK]
            k, moved = 40, M[:0]
            # noisy copies of the grasping episodes, 8 of them at a time, until one moves
            # the ball (the 3-D world's episodes are costly: most searches stop at 8)
            for first in range(0, len(stick), 8):
                part = stick[first:first + 8]
                near = np.clip(np.repeat(part, k, axis=0) + rng.normal(0, 0.1, (len(part) * k, dim)), -1, 1)
                moved = near[behaviour(search.execute_batch(near), rule) == OBJECT]
                if len(moved):
                    break
            assert len(stick) and len(moved), f"the search found no stick or ball episode in {world}"
            found[world] = {"random": M[0], "stick": stick[0], "object": moved[0]}
        return found[world]
    return get
