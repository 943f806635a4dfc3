"""``planar_tools_fast``: one substep per control step while nothing is held, the MJCF's
three while a stick is, the arm lighter (docs/model.md#the-fast-mujoco-world). Its
agreement with the kinematic model is tests/test_fidelity.py's, as planar_tools'."""
import mujoco
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.bench.world import search_episodes
from hacob_mj.envs.planar_fast import MujocoPlanarFastWorld

H_HELD = 0.04 / 3          # planar_tools' timestep (the MJCF's)


@pytest.fixture(scope="module")
def fast():
    return envs.load("planar_tools_fast")


@pytest.fixture(scope="module")
def grasping():
    return search_episodes(envs.load("planar_tools_kinematic"), 30, 30, seed=2016)


def test_the_arm_is_lighter_and_the_sticks_and_ball_are_not(fast):
    slow = envs.load("planar_tools")
    names = [mujoco.mj_id2name(slow.model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(slow.model.nbody)]
    arm = [b for b, n in enumerate(names) if n in ("segment1", "segment2", "segment3", "finger_left", "finger_right")]
    free = [b for b, n in enumerate(names) if n in ("stick1", "stick2", "ball")]
    assert len(arm) == 5 and len(free) == 3
    np.testing.assert_allclose(fast.model.body_mass[arm], 0.01 * slow.model.body_mass[arm], rtol=1e-12)
    np.testing.assert_allclose(fast.model.body_inertia[arm], 0.01 * slow.model.body_inertia[arm], rtol=1e-12)
    assert fast.model.body_mass[free].tobytes() == slow.model.body_mass[free].tobytes()
    # the servos and welds are the MJCF's; the idle ones are the same deadbeat relation at 0.04 s
    assert fast.held.substeps == 3 and fast.idle.substeps == 1 and fast.idle.timestep == 0.04
    np.testing.assert_allclose(fast.idle.weld_solref, fast.held.weld_solref / np.array([9.0, 3.0]))


def test_a_step_runs_one_substep_unless_a_stick_is_held_as_its_physics_runs(fast, grasping):
    # run_episode's on_step sees the settings the step's physics ran at (the model keeps
    # them until the next step chooses): the MJCF's while a stick was held at the end of the
    # step before and not let go at this one (a release comes before the physics, a grasp
    # after it), one substep of 0.04 s otherwise
    held_steps = idle_steps = 0
    for m in np.concatenate(grasping):
        timestep = []
        rec = fast.run_episode(m, on_step=lambda t, model, data: timestep.append(model.opt.timestep))
        holding = rec["held"].any(axis=1)
        let_go = np.r_[False, rec["gripper"][1:] != rec["gripper"][:-1]]
        before = np.r_[False, holding[:-1]]
        expected = np.where(before & ~let_go, H_HELD, 0.04)
        np.testing.assert_array_equal(timestep, expected)
        held_steps += int((expected == H_HELD).sum())
        idle_steps += int((expected == 0.04).sum())
    assert held_steps >= 500 and idle_steps >= 500
    assert fast.model.opt.timestep == H_HELD          # between episodes: the MJCF's settings


def test_the_same_motor_vector_gives_the_same_bytes_in_any_order(fast, grasping):
    M = np.concatenate([grasping[1][:10], np.random.default_rng(3).uniform(-1, 1, (10, 12))])
    once = fast.execute_batch(M)
    again = np.array([fast.execute(m) for m in M[::-1]])[::-1]
    assert once.tobytes() == again.tobytes()
    assert once.tobytes() != envs.load("planar_tools").execute_batch(M).tobytes()     # another world


@pytest.mark.parametrize("kwargs, message", [
    ({"idle_substeps": 0}, "idle_substeps must be a positive integer; got 0"),
    ({"idle_substeps": 1.5}, "idle_substeps must be a positive integer; got 1.5"),
    ({"idle_substeps": True}, "idle_substeps must be a positive integer; got True"),
    ({"arm_mass_scale": 0.0}, r"arm_mass_scale must lie in \(0, 1\]; got 0.0"),
    ({"arm_mass_scale": float("nan")}, r"arm_mass_scale must lie in \(0, 1\]; got nan"),
    ({"arm_mass_scale": 2}, r"arm_mass_scale must lie in \(0, 1\]; got 2"),
])
def test_bad_options_are_refused_before_anything_loads(kwargs, message):
    with pytest.raises(ValueError, match=message):
        MujocoPlanarFastWorld(**kwargs)


def test_a_joint_ramp_is_refused(tmp_path):
    from hacob_mj.paths import model_path
    text = model_path("planar_tools.xml").read_text()
    path = tmp_path / "ramped.xml"
    path.write_text(text.replace('<numeric name="hacob_substeps" data="3"/>',
                                 '<numeric name="hacob_substeps" data="3"/>\n    '
                                 '<numeric name="hacob_ramp_substeps" data="3"/>'))
    with pytest.raises(ValueError, match="may not declare a joint ramp"):
        MujocoPlanarFastWorld(xml_path=path)


def test_a_geom_weighed_by_density_is_made_lighter_too(tmp_path):
    # the lighter arm scales a geom's density where the MJCF gives no mass
    from hacob_mj.envs.planar_mujoco import MujocoPlanarWorld
    from hacob_mj.paths import model_path
    text = model_path("planar_tools.xml").read_text()
    old = 'fromto="0 0 0.04 0 0.5 0.04" size="0.02" mass="0.001"'
    assert old in text
    path = tmp_path / "density.xml"
    path.write_text(text.replace(old, 'fromto="0 0 0.04 0 0.5 0.04" size="0.02" density="1"'))
    slow, fast = MujocoPlanarWorld(xml_path=path), MujocoPlanarFastWorld(xml_path=path)
    b = mujoco.mj_name2id(slow.model, mujoco.mjtObj.mjOBJ_BODY, "segment1")
    assert 0.0 < slow.model.body_mass[b] < 1e-3 - 1e-6           # weighed by its density, not the MJCF's 0.001
    assert fast.model.body_mass[b] == pytest.approx(0.01 * slow.model.body_mass[b], rel=1e-12)
