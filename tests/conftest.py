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


import json  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402 (after the back end is chosen)
import pytest  # noqa: E402


MOTOR_SETS = Path(__file__).parent / "data" / "motor_sets.json"


def search_motor_sets(world: str) -> dict[str, np.ndarray]:
    """A random m, one that grasps a stick and one that moves the ball in ``world``, found
    by a seeded search (on the kinematic twin for planar_tools, on the world itself for
    arm3d_tools): how tests/data/motor_sets.json was made (``python tests/conftest.py``)."""
    from hacob_mj import envs
    from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour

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
    return {"random": M[0], "stick": stick[0], "object": moved[0]}


def checked_motor_sets(world: str, stored: dict) -> dict[str, np.ndarray]:
    """``stored[world]`` (tests/data/motor_sets.json's entry) as arrays, once its "stick" and
    "object" vectors are checked to still grasp a stick and move the ball in the world
    itself; AssertionError saying how to remake the file otherwise (a world's physics or DMP
    changed)."""
    from hacob_mj import envs
    from hacob_mj.analysis.behaviour import CATEGORIES, OBJECT, STICK, behaviour

    sets = {k: np.array(v) for k, v in stored[world].items()}
    w = envs.load(world)
    got = [int(b) for b in behaviour(w.execute_batch(np.array([sets["stick"], sets["object"]])), w.spec.behaviour)]
    if got != [STICK, OBJECT] or any(len(v) != w.motor_dim for v in sets.values()):
        raise AssertionError(f"{MOTOR_SETS.name}: the stored motor vectors of {world} no longer grasp a stick "
                             f"and move the ball there (they are {[CATEGORIES[g] for g in got]}): remake the "
                             "file with `.venv/bin/python tests/conftest.py`")
    return sets


@pytest.fixture(scope="session")
def motor_sets():
    """``motor_sets(world)``: a random m, one that grasps a stick and one that moves the
    ball (``search_motor_sets``), read from tests/data/motor_sets.json (the 3-D search
    alone costs about 25 s per test process) and checked once per session
    (``checked_motor_sets``)."""
    stored = json.loads(MOTOR_SETS.read_text())
    found = {}

    def get(world: str) -> dict[str, np.ndarray]:
        if world not in found:
            found[world] = checked_motor_sets(world, stored)
        return found[world]
    return get


if __name__ == "__main__":          # remake tests/data/motor_sets.json
    out = {w: {k: v.tolist() for k, v in search_motor_sets(w).items()} for w in ("planar_tools", "arm3d_tools")}
    MOTOR_SETS.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {MOTOR_SETS}")
