"""The MuJoCo planar world: outcome layout, rest state, errors, MJCF dependence, determinism."""
import re

import mujoco
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.mujoco_rules import ToolRules
from hacob_mj.envs.rule_config import RuleConfig, StickNames
from hacob_mj.envs.worlds.planar_tools import PLANAR_RULES
from hacob_mj.envs.base import SimulationError
from hacob_mj.envs.planar_mujoco import MujocoPlanarWorld
from hacob_mj.paths import model_path
from records import layout_values


@pytest.fixture(scope="module")
def world():
    return envs.load("planar_tools")


@pytest.fixture(scope="module")
def kinematic():
    return envs.load("planar_tools_kinematic")


def modified_mjcf(tmp_path, edit):
    """A copy of the MJCF with ``edit(text) -> text`` applied."""
    text = model_path("planar_tools.xml").read_text()
    new = edit(text)
    assert new != text, "the edit changed nothing"
    path = tmp_path / "planar_tools_modified.xml"
    path.write_text(new)
    return path


def test_model_loads_and_steps():
    model = mujoco.MjModel.from_xml_path(str(model_path("planar_tools.xml")))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, 10)
    assert model.opt.gravity.tolist() == [0.0, 0.0, 0.0]
    assert (model.geom_contype == 0).all() and (model.geom_conaffinity == 0).all()
    assert not model.eq_active0.any() and model.neq == 4
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "top") >= 0
    assert data.warning.number.sum() == 0


def test_mjcf_boxes_are_the_spec_boxes(world):
    """The geometry is the model's, the numbers the spec's: the two must agree."""
    model = world.model
    boxes = [g for g in range(model.ngeom) if (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "")
             .startswith("box")]
    assert len(boxes) == len(P.BOXES)
    for k, (xmin, ymin, xmax, ymax) in enumerate(P.BOXES):
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"box{k + 1}")
        assert model.geom_bodyid[g] == 0 and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
        (x, y, _), (hx, hy, _) = model.geom_pos[g], model.geom_size[g]
        np.testing.assert_allclose([x - hx, y - hy, x + hx, y + hy], [xmin, ymin, xmax, ymax], atol=1e-12)
        np.testing.assert_allclose([2 * hx, 2 * hy], P.BOX_SIZE, atol=1e-12)


def test_outcome_layout_matches_recorded_steps(world):
    m = np.random.default_rng(3).uniform(-1, 1, 12)
    rec = world.run_episode(m)
    s = world.execute(m)
    assert s.shape == (25,) and s.dtype == np.float64
    np.testing.assert_array_equal(s, rec["outcome"])
    expected = P.LAYOUT.assemble(layout_values(P.LAYOUT, rec, P.box_outcome))[0]
    np.testing.assert_allclose(s, np.clip(expected, P.SENSORY_LOW, P.SENSORY_HIGH), atol=0)
    assert set(world.spaces) == {"hand", "stick1", "stick2", "object", "boxes"}
    assert world.spaces["object"].slice == slice(21, 23)


def test_run_episode_calls_on_step_each_control_step(world):
    seen = []

    def on_step(t, model, data):
        assert model is world.model and data is world.data
        seen.append((t, data.site_xpos[world.rules.gripper_site][:2].copy()))

    rec = world.run_episode(np.zeros(12), on_step=on_step)
    assert [t for t, _ in seen] == list(range(50))
    np.testing.assert_array_equal(np.array([p for _, p in seen]), rec["hand"])


def test_rest_outcome_equals_kinematic(world, kinematic):
    # m = 0: zero weights and goals, so every command stays 0 (arm up, gripper open)
    np.testing.assert_allclose(world.execute(np.zeros(12)), kinematic.execute(np.zeros(12)), atol=1e-12)
    s = world.execute(np.zeros(12))
    assert s[23] == 0 and s[24] == pytest.approx(0.2)   # ball at (0, 1.2): 0.2 from box 8's centre


def test_bad_motor_input_raises(world):
    with pytest.raises(ValueError, match="shape"):
        world.execute(np.zeros(11))
    with pytest.raises(ValueError, match="shape"):
        world.execute(np.zeros((2, 12)))
    with pytest.raises(ValueError, match="shape"):
        world.execute_batch(np.zeros(12))
    with pytest.raises(ValueError, match="finite"):
        world.execute(np.full(12, np.nan))
    bad = np.zeros((3, 12))
    bad[2, 5] = np.inf
    with pytest.raises(ValueError, match="finite"):
        world.execute_batch(bad)
    with pytest.raises(ValueError):
        world.run_episode(np.zeros((1, 12)))


def test_out_of_range_motor_input_is_clipped(world):
    m = np.random.default_rng(4).uniform(-1, 1, 12)
    big = m * 3.0
    np.testing.assert_array_equal(world.execute(big), world.execute(np.clip(big, -1, 1)))


def test_instability_raises_naming_episode_and_warning(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)     # MuJoCo writes its warnings to ./MUJOCO_LOG.TXT
    # ten times the timestep with the same explicit gains, behind the load check's back:
    # the deadbeat servos diverge
    unstable = MujocoPlanarWorld()
    unstable.model.opt.timestep *= 10
    M = np.random.default_rng(5).uniform(-1, 1, (2, 12))
    with pytest.raises(SimulationError, match=r"episode 0: MuJoCo warning mjWARN_BAD") as err:
        unstable.execute_batch(M)
    assert isinstance(err.value, RuntimeError)


@pytest.mark.parametrize("edit,match", [
    # the armature without the gains (every episode would fail) ...
    (lambda t: t.replace('armature="1" range', 'armature="0.5" range'),
     r"actuator 'joint1'.*armature 0.5.*kp = armature / timestep\^2 = 2812.5 and kv = armature / timestep = 37.5"),
    # ... or the timestep without them
    (lambda t: re.sub(r'timestep="[^"]*"', 'timestep="0.01"', t, count=1),
     r"actuator 'joint1'.*timestep 0.01 needs kp = armature / timestep\^2 = 10000 and kv = armature / timestep = 100"),
    # an arm servo whose command is no longer pi * q
    (lambda t: t.replace('gainprm="17671.458676442588"', 'gainprm="5625"'), r"actuator 'joint1'.*pi \* kp"),
    # a soft weld
    (lambda t: t.replace('<equality solref="-5625 -75"', '<equality solref="-1000 -75"'),
     r"weld 'grasp1'.*-5625 -75"),
    # sticks and ball 10 times heavier: magnets 1.6e-3 off the kinematic model
    (lambda t: re.sub(r'(name="(?:stick|handle|magnet)[12]"[^>]*?|name="ball" type="sphere"[^>]*?)mass="([0-9.]+)"',
                      lambda m: f'{m.group(1)}mass="{10 * float(m.group(2))!r}"', t),
     r"joint 'joint1' carries 0.0103 of its armature"),
])
def test_physics_that_would_break_silently_is_refused_at_load(tmp_path, edit, match):
    with pytest.raises(ValueError, match=match):
        MujocoPlanarWorld(xml_path=modified_mjcf(tmp_path, edit))


def test_the_shipped_models_pass_the_load_check_with_room():
    from hacob_mj.envs.deadbeat import MAX_EXTRA_INERTIA, extra_inertia
    for name in ("planar_tools", "arm3d_tools"):
        world = envs.load(name)
        assert 0 < max(extra_inertia(world.model, world.data, world.rules).values()) < 0.5 * MAX_EXTRA_INERTIA


def test_one_model_serves_one_simulation(world):
    # rules on a second MjData of the same model would rewrite the first's weld poses
    with pytest.raises(ValueError, match="already has tool rules running on another MjData"):
        ToolRules(world.model, mujoco.MjData(world.model), PLANAR_RULES)
    from hacob_mj.envs.planar_mujoco import make_environment
    env = make_environment()
    env.reset()
    with pytest.raises(ValueError, match="share_model=False"):
        env.task.rules(env.physics.copy(share_model=True))
    assert env.task.rules(env.physics.copy(share_model=False)) is not None


def test_a_world_runs_one_episode_at_a_time(world):
    # an episode started while another runs (here from on_step; from another thread alike)
    with pytest.raises(RuntimeError, match="already running an episode"):
        world.run_episode(np.zeros(12), on_step=lambda t, model, data: world.execute(np.zeros(12)))
    np.testing.assert_array_equal(world.execute(np.zeros(12)), envs.load("planar_tools").execute(np.zeros(12)))


def test_longer_stick_in_the_mjcf_changes_the_outcome(tmp_path, world):
    """The outcome is read from the simulation: stretch stick 1 from 0.6 to 0.8."""
    c = float(0.8 * np.cos(0.75 * np.pi))
    s_ = float(0.8 * np.sin(0.75 * np.pi))

    def stretch(text):
        # the capsule, the magnet's sphere and the magnet site of stick 1
        return text.replace("-0.42426406871192845 0.4242640687119285", f"{c!r} {s_!r}")

    longer = MujocoPlanarWorld(xml_path=modified_mjcf(tmp_path, stretch))
    rest = longer.execute(np.zeros(12))
    np.testing.assert_allclose(rest[9:12], -0.75 + c)
    np.testing.assert_allclose(rest[12:15], 0.25 + s_)
    # and on moving episodes, the magnet of a grasped stick 1 moves by another 0.2
    M = np.random.default_rng(6).uniform(-1, 1, (200, 12))
    a, b = world.execute_batch(M), longer.execute_batch(M)
    assert not np.allclose(a[:, 9:15], b[:, 9:15])
    np.testing.assert_allclose(a[:, :9], b[:, :9], atol=1e-6)   # the arm barely feels the stick


def test_deterministic_and_independent_of_batching(world, kinematic):
    M = np.random.default_rng(7).uniform(-1, 1, (40, 12))
    # and episodes that grasp a stick (execute's one-episode path reads the same welds)
    R = np.random.default_rng(8).uniform(-1, 1, (4000, 12))
    S = kinematic.execute_batch(R)
    M = np.concatenate([M, R[(S[:, 9:21] != S[0, 9:21]).any(axis=1)][:12]])
    a = world.execute_batch(M)
    b = world.execute_batch(M)
    assert a.tobytes() == b.tobytes()
    one_by_one = np.array([world.execute(m) for m in M[::-1]])[::-1]
    assert one_by_one.tobytes() == a.tobytes()
    assert MujocoPlanarWorld().execute_batch(M).tobytes() == a.tobytes()


def test_grasp_places_stick_on_gripper_and_release_leaves_it(world, kinematic):
    """Hand-built commands: reach stick 2's handle, close, move, open."""
    rules = world.rules
    model, data = world.model, world.data
    target = np.array([-0.375, 0.225, -0.65])       # hand at about (0.716, 0.297)
    hand_at = kinematic.simulate_trajectory(np.tile(np.r_[target, 1.0], (1, 50, 1)))["hand"][0, -1]
    assert np.linalg.norm(hand_at - [0.75, 0.25]) < 0.2
    moved = target + [0.2, 0.0, 0.3]
    commands = ([np.r_[target, 1.0]] * 5 + [np.r_[target, -1.0]] * 5 + [np.r_[moved, -1.0]] * 5
                + [np.r_[moved + 0.1, 1.0]] * 3)
    world.reset()
    held, hands = [], []
    for c in commands:
        data.ctrl[:] = np.asarray(c)[world.command_of_actuator]
        rules.before_physics()
        mujoco.mj_step(model, data, world.substeps)
        mujoco.mj_kinematics(model, data)
        rules.after_physics()
        held.append(list(rules.held))
        hand = data.site_xpos[rules.gripper_site].copy()
        hands.append(hand)
        if rules.held[1]:
            np.testing.assert_allclose(data.site_xpos[rules.handle_site[1]], hand, atol=1e-3)
            g = data.site_xmat[rules.gripper_site].reshape(3, 3)[:, 0]
            h = data.site_xmat[rules.handle_site[1]].reshape(3, 3)[:, 0]
            np.testing.assert_allclose(h, g, atol=1e-3)      # aligned with the last segment
    assert held[4] == [False, False]            # open: no grasp however near
    assert held[5] == [False, True]             # closing within 0.2 of handle 2 only
    assert held[14] == [False, True] and held[15] == [False, False]
    # released at step 15 (the gripper opened): the stick stays where step 14 left it
    np.testing.assert_allclose(data.site_xpos[rules.handle_site[1]], hands[14], atol=1e-3)
    assert np.linalg.norm(hands[17] - hands[14]) > 0.05
    # stick 1 was never touched
    np.testing.assert_allclose(data.site_xpos[rules.handle_site[0]], [-0.75, 0.25, 0.0], atol=1e-12)


def test_rule_config_names_are_checked():
    model = mujoco.MjModel.from_xml_path(str(model_path("planar_tools.xml")))
    data = mujoco.MjData(model)
    bad = RuleConfig(gripper_site="nope", gripper_actuator="gripper", sticks=PLANAR_RULES.sticks, ball_body="ball")
    with pytest.raises(KeyError, match="nope"):
        ToolRules(model, data, bad)
    swapped = RuleConfig(gripper_site="gripper", gripper_actuator="gripper", ball_body="ball",
                         sticks=(StickNames("stick1", "handle1", "magnet1", "grasp2", "magnet1"),))
    with pytest.raises(ValueError, match="grasp2"):
        ToolRules(model, data, swapped)


def test_gripper_state_from_the_command_sign_exactly_at_zero(world):
    rules, data = world.rules, world.data
    world.reset()
    assert rules.gripper_state == 0.0
    for g, state, closing in ((0.0, 1.0, False), (-1e-300, -1.0, True), (-0.5, -1.0, False), (0.0, 1.0, False)):
        data.ctrl[world.command_of_actuator == 3] = g
        rules.before_physics()
        assert (rules.gripper_state, rules.closing) == (state, closing)


def test_magnets_checked_in_order_and_ball_stays_caught(world):
    """Both magnets put within 0.1 of the ball: stick 1's wins; the ball then follows it
    and is never taken over by stick 2."""
    from hacob_mj.envs.mujoco_rules import translate_body
    rules, model, data = world.rules, world.model, world.data
    world.reset()
    ball = data.xpos[rules.ball_body].copy()
    for i, offset in ((0, [0.05, 0.0, 0.0]), (1, [0.0, -0.03, 0.0])):
        translate_body(model, data, rules.stick_body[i], ball + offset - data.site_xpos[rules.magnet_site[i]])
    # only held sticks' magnets move, so only they are checked: as if both were held
    rules.held, rules.n_held = [True, True], 2
    mujoco.mj_kinematics(model, data)
    rules.after_physics()
    assert rules.caught_by == 0
    np.testing.assert_allclose(data.xpos[rules.ball_body], data.site_xpos[rules.magnet_site[0]], atol=1e-12)
    assert data.eq_active[rules.magnet_weld[0]] and not data.eq_active[rules.magnet_weld[1]]
    # push stick 1 away: the welded ball goes with it, stick 2's magnet no longer catches it
    data.qvel[rules.stick_dofs[0][0]] = 5.0
    for _ in range(5):
        mujoco.mj_step(model, data, world.substeps)
        mujoco.mj_kinematics(model, data)
        rules.after_physics()
    assert rules.caught_by == 0
    # a kicked free stick also turns (the ball's weld pulls at its far end): the weld's
    # linearised correction then trails by a few 1e-3; held sticks (fidelity test) do not
    np.testing.assert_allclose(data.xpos[rules.ball_body], data.site_xpos[rules.magnet_site[0]], atol=5e-3)
    assert np.linalg.norm(data.xpos[rules.ball_body] - ball) > 0.1


def test_an_episode_depends_on_nothing_before_it(kinematic):
    """``execute`` starts its first rollout from the state at rest without resetting the
    data; whatever the simulation held before (a caught ball and its weld on, the
    constraint stage on, velocities, an episode that failed with warnings, an episode
    stepped with on_step), the next episode gives a fresh world's bytes."""
    from hacob_mj.envs.mujoco_rules import translate_body
    R = np.random.default_rng(8).uniform(-1, 1, (4000, 12))
    S = kinematic.execute_batch(R)
    M = np.concatenate([R[:3], R[(S[:, 9:21] != S[0, 9:21]).any(axis=1)][:3]])
    expected = [MujocoPlanarWorld().execute(m).tobytes() for m in M]
    world = MujocoPlanarWorld()

    def catch_and_push():
        rules, model, data = world.rules, world.model, world.data
        world.reset()
        ball = data.xpos[rules.ball_body].copy()
        translate_body(model, data, rules.stick_body[0], ball - data.site_xpos[rules.magnet_site[0]])
        rules.held, rules.n_held = [True, False], 1
        mujoco.mj_kinematics(model, data)
        rules.after_physics()
        assert rules.caught_by == 0 and not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        data.qvel[rules.stick_dofs[0][0]] = 5.0
        mujoco.mj_step(model, data, world.substeps)

    def fail():
        timestep = world.model.opt.timestep
        world.model.opt.timestep = 10 * timestep
        try:
            with pytest.raises(SimulationError):
                world.execute(M[3])
        finally:
            world.model.opt.timestep = timestep

    for before in (catch_and_push, fail, lambda: world.run_episode(M[4]), lambda: world.execute(M[5])):
        for m, want in zip(M, expected):
            before()
            assert world.execute(m).tobytes() == want


# run_trial("planar_tools", "F-RGB", 100000, 2), iteration 9315 (bootstrap included):
# stick 1 caught the ball, was let go, and is grasped again; its placement on the
# gripper turns it by -2.23 rad and moves it 0.7 m, the ball left behind for the magnet
# weld to swing into place in one substep: mjWARN_BADQACC at dof 13 (ball_rot), t = 1.4133
REGRASP_WITH_BALL = [0.19686752916543288, -0.2500008413329473, -0.009015139191432724, 0.5102536441080541,
                     0.4468777663983708, -0.8035009918663806, 0.37389634339206423, 0.7196784045698459,
                     0.19692431709368957, -0.6295888878622662, -0.26099186406879976, -0.6332144700227406]


def test_regrasping_the_stick_that_holds_the_ball_is_rerun_carrying_it(tmp_path, monkeypatch, kinematic):
    monkeypatch.chdir(tmp_path)     # the first run's MuJoCo warning goes to ./MUJOCO_LOG.TXT
    from hacob_mj.analysis.behaviour import behaviour
    w = MujocoPlanarWorld()
    m = np.array(REGRASP_WITH_BALL)
    s = w.execute(m)                # before the rerun: SimulationError (mjWARN_BADQACC, dof 13)
    assert w.rules.regrasped_caught and not w.rules.carry_ball
    k = kinematic.execute(m)
    np.testing.assert_allclose(s, k, atol=5e-4)
    rule = w.spec.behaviour
    assert behaviour(s[None], rule).tolist() == behaviour(k[None], rule).tolist()
    # the same outcome by every path, deterministically
    assert np.array_equal(w.execute_batch(np.stack([m, -m, m]))[[0, 2]], np.stack([s, s]))
    assert np.array_equal(w.run_episode(m)["outcome"], s)
    assert np.array_equal(MujocoPlanarWorld().execute(m), s)


def test_stable_episodes_keep_their_bytes(world):
    # hashes of the outcomes before the rerun existed (commit b0fe937): 300 random
    # episodes, and the 292 stable ones of 300 perturbations of REGRASP_WITH_BALL (34 of
    # them regrasp the stick holding the ball; the 8 listed diverged then)
    import hashlib
    rng = np.random.default_rng(123)
    R = rng.uniform(-1, 1, (300, 12))
    Q = np.clip(np.array(REGRASP_WITH_BALL) + rng.normal(0, 0.02, (300, 12)), -1, 1)
    unstable = [14, 24, 159, 173, 190, 208, 232, 297]
    stable = np.setdiff1d(np.arange(300), unstable)
    assert hashlib.sha256(world.execute_batch(R).tobytes()).hexdigest() == \
        "b151b434c61d2b1201d576992af1c1b6f7ff5d9d95ab9f5a8d922865a60f25bf"
    assert hashlib.sha256(world.execute_batch(Q[stable]).tobytes()).hexdigest() == \
        "b77b6b1c44815aca4f34f6755015c71e6ded94be580111ae490deca958262052"
    assert np.isfinite(world.execute_batch(Q[unstable])).all()


BODIES_XML = """<mujoco><worldbody>
  <body name="slides"><joint name="sx" type="slide" axis="1 0 0"/><joint name="sy" type="slide" axis="0 1 0"/>
    <joint name="hz" type="hinge" axis="0 0 -1"/><geom size="0.1" mass="1"/></body>
  <body name="free" pos="1 0 0"><freejoint/><geom size="0.1" mass="1"/></body>
  <body name="tilted" pos="2 0 0"><joint type="hinge" axis="1 0 0"/><geom size="0.1" mass="1"/></body>
</worldbody></mujoco>"""


def test_a_grasps_moves_go_through_the_bodys_own_joints_and_refuse_a_body_they_cannot_move():
    """``translate_body`` moves along slide joints or a free joint's position, and names a
    body whose joints cannot make the move; ``rotate_about_z`` turns the hinge about z (an
    axis along -z turns the other way), and names a body without one."""
    from hacob_mj.envs.mujoco_rules import rotate_about_z, translate_body
    model = mujoco.MjModel.from_xml_string(BODIES_XML)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    slides, free, tilted = (model.body(n).id for n in ("slides", "free", "tilted"))
    translate_body(model, data, slides, np.array([0.25, -0.5, 0.0]))
    translate_body(model, data, free, np.array([0.1, 0.2, 0.3]))
    rotate_about_z(model, data, slides, 0.75)
    assert data.qpos[:3].tolist() == [0.25, -0.5, -0.75]
    assert data.qpos[3:6].tolist() == [1.1, 0.2, 0.3]
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.xpos[slides], [0.25, -0.5, 0.0], atol=1e-15)
    with pytest.raises(ValueError, match=r"body 'slides' cannot be translated by \[0. 0. 1.\] with its slide joints"):
        translate_body(model, data, slides, np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="body 'tilted' has no hinge about z to rotate it with"):
        rotate_about_z(model, data, tilted, 0.1)
