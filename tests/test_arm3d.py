"""The 3-D world: MJCF and spec agree, outcome layout, the tool rules in 3-D (on scripted
movements steered by inverse kinematics), registry, and a short hierarchical trial."""
import dataclasses

import mujoco
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour
from hacob_mj.analysis.exploration import exploration
from hacob_mj.dmp import N_STEPS
from hacob_mj.envs import arm3d_spec as A
from hacob_mj.envs.arm3d_mujoco import ARM3D_RULES, MujocoArm3DWorld
from hacob_mj.experiment.trial import run_trial
from records import layout_values

OBJ = mujoco.mjtObj


@pytest.fixture(scope="module")
def world():
    return envs.load("arm3d_tools")


# ---------------------------------------------------------------- scripted movements
def ik(target, direction: float) -> np.ndarray:
    """Joint commands (units of pi) putting the hand at ``target`` (x, y, z) with the last
    segment at ``direction`` rad from the vertical in the arm's plane (pi/2: horizontal,
    pointing away from the base; pi: straight down)."""
    x, y, z = target
    yaw = np.arctan2(y, x)
    r, h = np.hypot(x, y), z - A.SHOULDER_HEIGHT
    l1, l2, l3 = A.SEGMENTS
    wr, wh = r - l3 * np.sin(direction), h - l3 * np.cos(direction)
    d = np.hypot(wr, wh)
    assert abs(l1 - l2) <= d <= l1 + l2, f"target {target} unreachable with direction {direction}"
    elbow = np.arccos((l1**2 + l2**2 - d**2) / (2 * l1 * l2))       # inner angle
    t1 = np.arctan2(wr, wh) - np.arcsin(l2 * np.sin(elbow) / d)     # from the vertical
    t2 = t1 + (np.pi - elbow)
    q = np.array([yaw, t1, t2 - t1, direction - t2]) / np.pi
    return (q + 1.0) % 2.0 - 1.0


def ik_any(target) -> np.ndarray:
    """``ik`` with the first last-segment direction (from pointing down) that reaches."""
    for direction in (np.pi, 2.6, 2.2, 1.8, 1.4):
        try:
            return ik(target, direction)
        except AssertionError:
            continue
    raise AssertionError(f"target {target} unreachable")


def script(waypoints) -> np.ndarray:
    """(50, 5) commands: from rest, move linearly to each (step, joints, gripper) waypoint
    and hold it (joints interpolated, the gripper switched at the waypoint's step)."""
    cmd = np.zeros((N_STEPS, 5))
    prev_t, prev_q, prev_g = 0, np.zeros(4), 1.0
    for t, q, g in waypoints:
        q = np.asarray(q, dtype=float)
        # go the short way round for the yaw
        q = q.copy()
        q[0] = prev_q[0] + ((q[0] - prev_q[0] + 1.0) % 2.0 - 1.0)
        for k in range(prev_t, t + 1):
            a = (k - prev_t) / max(t - prev_t, 1)
            cmd[k, :4] = prev_q + a * (q - prev_q)
            cmd[k, 4] = prev_g
        cmd[t:, :4] = q
        cmd[t:, 4] = g
        prev_t, prev_q, prev_g = t, q, g
    cmd[:, 0] = (cmd[:, 0] + 1.0) % 2.0 - 1.0
    return np.clip(cmd, -1.0, 1.0)


def handle(i):
    return A.rest_handle(i)


def offset(radius, rng):
    v = rng.normal(size=3)
    v[2] = abs(v[2]) + 0.3          # a 3-D offset, never only horizontal
    return radius * v / np.linalg.norm(v)


# ---------------------------------------------------------------- MJCF and spec
def test_model_settings(world):
    m = world.model
    assert m.opt.gravity.tolist() == [0.0, 0.0, 0.0]
    assert (m.geom_contype == 0).all() and (m.geom_conaffinity == 0).all()
    assert m.neq == 4 and not m.eq_active0.any()
    assert m.nu == 6 and world.n_dmps == 5 and world.motor_dim == 15
    for cam in ("view", "top"):
        assert mujoco.mj_name2id(m, OBJ.mjOBJ_CAMERA, cam) >= 0


def test_mjcf_rest_pose_matches_the_spec(world):
    world.reset()
    d, r = world.data, world.rules
    np.testing.assert_allclose(d.site_xpos[r.gripper_site], [0, 0, A.SHOULDER_HEIGHT + A.REACH], atol=1e-12)
    for i in range(2):
        np.testing.assert_allclose(d.site_xpos[r.handle_site[i]], A.rest_handle(i), atol=1e-12)
        np.testing.assert_allclose(d.site_xpos[r.magnet_site[i]], A.rest_magnet(i), atol=1e-12)
    np.testing.assert_allclose(d.xpos[r.ball_body], A.BALL_REST, atol=1e-12)
    for k in range(len(A.BOXES)):
        g = mujoco.mj_name2id(world.model, OBJ.mjOBJ_GEOM, f"box{k + 1}")
        np.testing.assert_allclose(d.geom_xpos[g], A.BOX_CENTRES[k], atol=1e-12)
        np.testing.assert_allclose(world.model.geom_size[g], [A.BOX_SIZE / 2, A.BOX_SIZE / 2, A.BOX_HEIGHT / 2])
    assert ARM3D_RULES.grasp_radius == A.GRASP_RADIUS and ARM3D_RULES.magnet_radius == A.MAGNET_RADIUS


def test_placements_need_the_tools():
    shoulder = np.array([0, 0, A.SHOULDER_HEIGHT])
    ball = np.asarray(A.BALL_REST)
    # the hand cannot bring a magnet radius of the ball... without a stick
    assert np.linalg.norm(ball - shoulder) > A.REACH + A.MAGNET_RADIUS
    for i, (length, *_) in enumerate(A.STICKS):
        # a held stick can: its magnet reaches REACH + length from the shoulder
        assert np.linalg.norm(ball - shoulder) < A.REACH + length
        # its handle is within the hand's reach, on the table
        assert np.linalg.norm(A.rest_handle(i) - shoulder) < A.REACH
        # and the ball is not already within a magnet's radius
        assert np.linalg.norm(A.rest_magnet(i) - ball) > A.MAGNET_RADIUS


def test_spec_layout():
    spec = envs.spec("arm3d_tools")
    assert spec.motor_dim == 15 and spec.sensory_dim == 35
    assert [(sp.name, sp.slice.start, sp.slice.stop) for sp in spec.spaces.values()] == [
        ("hand", 0, 12), ("stick1", 12, 21), ("stick2", 21, 30), ("object", 30, 33), ("boxes", 33, 35)]
    assert [(mod.number, mod.input, mod.output) for mod in spec.hierarchy] == [
        (1, "motor", "hand"), (2, "hand", "stick1"), (3, "stick1", "object"), (4, "object", "boxes"),
        (5, "hand", "stick2"), (6, "stick2", "object")]
    assert spec.tool_choice == {4: (3, 6)}
    assert spec.exploration == {"hand": (2, 5), "stick_1": (14, 17), "stick_2": (23, 26), "object": (30, 31)}
    assert spec.box_index == 33 and spec.exploration_cells == 100
    assert (spec.sensory_low < spec.sensory_high).all()
    # rest outcome values lie inside the bounds, so clipping keeps them
    rest = np.concatenate([A.rest_magnet(0), A.rest_magnet(1), A.BALL_REST])
    idx = [14, 17, 20, 23, 26, 29, 30, 31, 32]
    assert ((spec.sensory_low[idx] < rest) & (rest < spec.sensory_high[idx])).all()


def test_box_outcome():
    box, dist = A.box_outcome(np.array([A.BOX_CENTRES[2], A.BOX_CENTRES[2] + [0, 0, 0.2], A.BALL_REST]))
    assert box.tolist() == [3.0, 0.0, 0.0]
    assert dist[0] == 0.0 and dist[1] == pytest.approx(0.2) and dist[2] == A.DIST_CLIP
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        A.box_outcome(np.zeros((2, 2)))


# ---------------------------------------------------------------- episodes
def test_outcome_layout_matches_recorded_steps(world):
    m = np.random.default_rng(3).uniform(-1, 1, 15)
    rec = world.run_episode(m)
    s = world.execute(m)
    assert s.shape == (35,)
    np.testing.assert_array_equal(s, rec["outcome"])
    expected = A.LAYOUT.assemble(layout_values(A.LAYOUT, rec, A.box_outcome))[0]
    np.testing.assert_allclose(s, np.clip(expected, A.SENSORY_LOW, A.SENSORY_HIGH), atol=0)


def test_rest_episode_and_determinism(world):
    s = world.execute(np.zeros(15))     # zero goals and weights: the arm stays up, open
    np.testing.assert_allclose(s[0:9], [0, 0, 0, 0, 0, 0, 1.2, 1.2, 1.2], atol=1e-6)
    assert s[9:12].tolist() == [1.0, 1.0, 1.0]
    np.testing.assert_array_equal(s[30:33], A.BALL_REST)
    M = np.random.default_rng(0).uniform(-1, 1, (20, 15))
    np.testing.assert_array_equal(world.execute_batch(M), world.execute_batch(M))
    np.testing.assert_array_equal(world.execute_batch(M)[7], world.execute(M[7]))


def test_hand_follows_commands(world):
    target = np.array([0.3, -0.4, 0.5])
    q = ik(target, 0.7)
    rec = world.run_commands(script([(10, q, 1.0)]))
    np.testing.assert_allclose(rec["hand"][-1], target, atol=1e-4)


@pytest.mark.parametrize("stick", [0, 1])
def test_grasp_within_radius_only_3d(world, stick):
    rng = np.random.default_rng(stick)
    for radius, grasped in ((0.9 * A.GRASP_RADIUS, True), (1.1 * A.GRASP_RADIUS, False)):
        target = handle(stick) + offset(radius, rng)
        away = np.array([0.0, -0.5, 0.6])
        cmd = script([(10, ik_any(target), 1.0), (20, ik_any(target), -1.0), (35, ik(away, 1.2), -1.0)])
        rec = world.run_commands(cmd)
        assert rec["held"][20, stick] == grasped and not rec["held"][19].any()
        assert not rec["held"][:, 1 - stick].any()
        mag = rec["magnets"][:, stick]
        if grasped:
            # the stick jumped to the hand and follows it, along the last segment
            length = A.STICKS[stick][0]
            np.testing.assert_allclose(mag[20:], rec["hand"][20:] + length * rec["hand_axis"][20:], atol=2e-3)
            assert np.linalg.norm(rec["hand"][-1] - away) < 1e-3
        else:
            np.testing.assert_allclose(mag, np.broadcast_to(A.rest_magnet(stick), mag.shape), atol=1e-9)


def test_closed_gripper_does_not_grasp(world):
    target = handle(1) + [0.0, 0.0, 0.05]
    rec = world.run_commands(script([(1, np.zeros(4), -1.0), (10, ik(target, 2.5), -1.0)]))
    assert not rec["held"].any()


def catch_script(stick: int, miss: float = 0.0):
    """Grasp ``stick`` at its handle, raise it pointing up until its magnet is on the ball
    (or ``miss`` beyond the magnet radius, < 0: below the ball), carry it 0.2 out and 0.2
    down, reopen the gripper at step 36 and move away."""
    length = A.STICKS[stick][0]
    up = np.array([0.0, 0.0, 1.0])
    at_handle = ik(handle(stick) + [0, 0, 0.05], 2.5)
    hand_goal = np.asarray(A.BALL_REST) + miss * up - length * up
    carried = hand_goal + [0.2, 0.0, -0.2]
    return script([(8, at_handle, 1.0), (12, at_handle, -1.0), (26, ik(hand_goal, 0.0), -1.0),
                   (35, ik(carried, 0.0), -1.0), (36, ik(carried, 0.0), 1.0),
                   (46, ik([0.3, -0.3, 0.5], 1.5), 1.0)])


@pytest.mark.parametrize("stick", [0, 1])
def test_ball_caught_and_follows_after_release(world, stick):
    rec = world.run_commands(catch_script(stick))
    assert rec["held"][12, stick] and not rec["held"][-1].any()
    t_catch = int(np.argmax(rec["caught_by"] >= 0))
    assert rec["caught_by"][-1] == stick and 12 < t_catch <= 26
    mag = rec["magnets"][:, stick]
    # the ball jumped to the magnet and stays on it, also after the release at step 36
    np.testing.assert_allclose(rec["ball"][t_catch:], mag[t_catch:], atol=2e-3)
    # released, the stick (and so the ball) stays where it was while the hand moves away
    np.testing.assert_allclose(mag[36:], np.broadcast_to(mag[35], mag[36:].shape), atol=1e-6)
    assert np.linalg.norm(rec["hand"][-1] - rec["hand"][35]) > 0.3
    s = rec["outcome"]
    assert behaviour(s[None], world.spec.behaviour)[0] == OBJECT
    np.testing.assert_allclose(s[30:33], rec["ball"][-1], atol=1e-12)
    np.testing.assert_allclose(s[30:33], np.asarray(A.BALL_REST) + [0.2, 0, -0.2], atol=5e-3)


def test_ball_not_caught_beyond_magnet_radius(world):
    rec = world.run_commands(catch_script(1, miss=-1.2 * A.MAGNET_RADIUS))
    assert rec["held"][12, 1] and (rec["caught_by"] == -1).all()
    assert behaviour(rec["outcome"][None], world.spec.behaviour)[0] == STICK


def test_rule_thresholds_come_from_the_config(tmp_path):
    wide = MujocoArm3DWorld(rules=dataclasses.replace(ARM3D_RULES, grasp_radius=1.2 * A.GRASP_RADIUS))
    target = handle(0) + offset(1.1 * A.GRASP_RADIUS, np.random.default_rng(0))
    rec = wide.run_commands(script([(10, ik_any(target), 1.0), (20, ik_any(target), -1.0)]))
    assert rec["held"][20, 0]


def test_bad_commands_refused(world):
    with pytest.raises(ValueError, match="shape"):
        world.run_commands(np.zeros((50, 4)))
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        world.run_commands(np.full((50, 5), 1.5))
    with pytest.raises(ValueError, match="15"):
        world.execute(np.zeros(12))


# ---------------------------------------------------------------- learner and measures
def test_registry_lists_the_world():
    assert "arm3d_tools" in envs.names()
    assert envs.spec("arm3d_tools").name == "arm3d_tools"


def test_short_hierarchical_trial_end_to_end(tmp_path):
    trial = run_trial("arm3d_tools", "H-P-AMB-CTC", 200, seed=1)
    log = trial.log
    assert log.m.shape == (300, 15) and log.s.shape == (300, 35)
    assert log.meta["env"] == "arm3d_tools" and log.meta["modules"] == [1, 2, 3, 4, 5, 6]
    assert set(np.unique(log.babbling_module[100:])) <= {1, 2, 3, 4, 5, 6}
    assert log.tool_goal.shape[1] == 3
    spec = envs.spec("arm3d_tools")
    ex = exploration(log.s, spec)
    assert ex["hand"] > 20 and set(ex) == {"hand", "stick_1", "stick_2", "object", "box"}
    again = run_trial("arm3d_tools", "H-P-AMB-CTC", 200, seed=1).log
    np.testing.assert_array_equal(again.s, log.s)
    path = trial.save(tmp_path / "t.npz")
    assert path.is_file()


def test_suite_arm3d_runs_the_six_conditions_on_this_world():
    from hacob_mj.experiment.suite_file import load_suite
    suite = load_suite("arm3d")
    assert suite.world == "arm3d_tools" and suite.iterations == 30000
    assert [c.name for c in suite.conditions] == ["F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC"]


# ---------------------------------------------------------------- held sticks in fast turns
# The motor vector that made run_trial("arm3d_tools", "F-RmB", 800, 3) fail (its episode
# 167) when the world took 3 substeps of 1/75 s without a ramp: stick 2 grasped at step
# 24, then the hand turned 1.96 rad in one physics step and the stick's spin diverged
# (mjWARN_BADQACC at dof 15, stick 2's first rotational dof). models/arm3d_tools.xml says
# why and what changed.
FAST_TURN_M = np.array([
    -0.9238235734536546, 0.7764700193966347, 0.9184199481144202, -0.4350086603992229, 0.7346634248783259,
    -0.08017810372706724, 0.10054243764779125, -0.14704995956106148, 0.7973997915496127,
    -0.35500029242654696, 0.8433366288769897, -0.3284927337826784, -0.4994620688365887,
    0.9906043534141211, -0.8186089172042073])


def retimed(substeps: int, ramp: int | None) -> str:
    """The shipped MJCF with another number of substeps and ramp substeps (None: no ramp),
    every gain that depends on the timestep following it (deadbeat.check_model)."""
    import math
    import re
    from hacob_mj.paths import model_path
    h = 0.04 / substeps
    text = model_path("arm3d_tools.xml").read_text()
    kp, kf = 1.0 / h ** 2, 0.01 / h ** 2
    for pattern, value in (
            (r'timestep="[^"]+"', f'timestep="{h!r}"'),
            (r'name="hacob_substeps" data="\d+"', f'name="hacob_substeps" data="{substeps}"'),
            (r'<equality solref="[^"]+"', f'<equality solref="{-kp!r} {-1 / h!r}"'),
            (r'gainprm="[^"]+" biasprm="0 [^"]+"', f'gainprm="{math.pi * kp!r}" biasprm="0 {-kp!r} {-1 / h!r}"'),
            (r'gainprm="[^"]+" biasprm="[^"]+ -[^"]+ -[^"]+"/>\n    </default>\n    <default class="box">',
             f'gainprm="{0.02 * kf!r}" biasprm="{0.02 * kf!r} {-kf!r} {-0.01 / h!r}"/>\n    </default>\n'
             '    <default class="box">')):
        text, n = re.subn(pattern, value, text)
        assert n == 1, pattern
    ramp_line = re.compile(r'\n    <numeric name="hacob_ramp_substeps" data="\d+"/>')
    assert len(ramp_line.findall(text)) == 1
    text = ramp_line.sub("" if ramp is None else f'\n    <numeric name="hacob_ramp_substeps" data="{ramp}"/>', text)
    return text


def world_from(text: str, tmp_path) -> MujocoArm3DWorld:
    path = tmp_path / "arm3d_retimed.xml"
    path.write_text(text)
    return MujocoArm3DWorld(xml_path=path)


def held_error(rec, stick: int) -> float:
    """The largest distance, over the steps stick ``stick`` is held, between its magnet and
    where the rules put it: the hand + its length along the last segment."""
    held = rec["held"][:, stick]
    assert held.any()
    want = rec["hand"][held] + A.STICKS[stick][0] * rec["hand_axis"][held]
    return float(np.linalg.norm(rec["magnets"][held, stick] - want, axis=1).max())


def test_fast_turn_with_a_held_stick_stays_on_the_hand(world):
    rec = world.run_episode(FAST_TURN_M)            # the old world raised SimulationError here
    assert rec["held"][24:, 1].all() and not rec["held"][:24].any() and not rec["held"][:, 0].any()
    assert held_error(rec, 1) < 1e-4
    assert np.isfinite(rec["qpos"]).all()
    np.testing.assert_array_equal(world.execute(FAST_TURN_M), rec["outcome"])
    # the outcome is the episode's own: a fresh world, or one that ran other episodes first,
    # gives the same bits
    world.execute_batch(np.random.default_rng(4).uniform(-1, 1, (5, 15)))
    np.testing.assert_array_equal(MujocoArm3DWorld().execute(FAST_TURN_M), world.execute(FAST_TURN_M))


def test_the_old_timing_diverged_on_that_turn(tmp_path):
    """3 substeps without a ramp (the world before the fix), else the same MJCF: the
    stick's rotation blows up, and the error names the episode and the warning."""
    old = world_from(retimed(3, None), tmp_path)
    assert old.substeps == 3 and old.ramp_substeps is None
    with pytest.raises(envs.base.SimulationError, match="mjWARN_BADQACC") as err:
        old.execute(FAST_TURN_M)
    dof = int(str(err.value).split("last info ")[1].split(")")[0])
    assert dof in old.rules.stick_dofs[1][3:]             # a rotational dof of stick 2
    mujoco.mj_resetData(old.model, old.data)


def test_the_trial_that_diverged_runs():
    # F-RmB seed 3 met FAST_TURN_M at episode 167 (of 100 bootstrap + 800; 200 cover it)
    log = run_trial("arm3d_tools", "F-RmB", 100, 3).log
    assert log.s.shape == (200, 35) and np.isfinite(log.s).all()


def turn_commands(stick: int, per_step: float, pitch_share: float) -> np.ndarray:
    """Grasp ``stick`` at step 12, then from step 14 on turn the hand by ``per_step`` rad per
    control step, split between the yaw and the summed pitch (``pitch_share`` of it, as
    the ratio of the two rates), each joint bouncing back off the command range."""
    at = ik(handle(stick) + [0, 0, 0.05], 2.5)
    cmd = script([(8, at, 1.0), (12, at, -1.0), (13, at, -1.0)])
    yaw, pitch = per_step * np.array([1.0, pitch_share]) / np.hypot(1.0, pitch_share)
    step = np.array([yaw, pitch / 3, pitch / 3, pitch / 3]) / np.pi
    q = cmd[13, :4].copy()
    for t in range(14, N_STEPS):
        turned = np.abs(q + step) > 1.0
        step[turned] = -step[turned]
        q = q + step
        cmd[t, :4] = q
    return np.clip(cmd, -1.0, 1.0)


@pytest.mark.parametrize("stick", [0, 1])
def test_held_stick_follows_a_sustained_turn_faster_than_any_dmp(world, stick):
    """1.5 times the fastest turn the DMPs give while a stick can be held (3.6 rad per
    control step, ``hand_turns``): the stick ends every control step on the hand."""
    for share in (0.0, 1.0, 3.0):
        rec = world.run_commands(turn_commands(stick, 1.5 * 3.6, share))
        assert rec["held"][14:, stick].all()
        assert held_error(rec, stick) < 1e-3, share


def test_the_ramp_spreads_the_fastest_dmp_turn():
    """The MJCF's ramp keeps the hand's turn per physics step under 0.45 rad (half of
    where a held stick diverges, about 0.9): for the fastest turn of 20 000 random motor
    vectors and for the bound from each joint's fastest change (a stick can be held
    from step 2 on)."""
    from hacob_mj.dmp import checked_commands, dmp_set
    from hacob_mj.envs.arm3d_mujoco import hand_turns
    w = envs.load("arm3d_tools")
    ramp = w.ramp_substeps
    assert (w.substeps, ramp) == (12, 10) and w.substeps * w.model.opt.timestep == pytest.approx(0.04)
    M = np.random.default_rng(11).uniform(-1, 1, (20000, 15))
    for dmp in ("forestier2017", "pydmps2014", "explauto2016"):
        assert hand_turns(M, dmp).max() / ramp < 0.45
        q = np.pi * checked_commands(M, 5, dmp=dmp_set(dmp))[:, :, :4]
        fastest = np.abs(np.diff(q, axis=1)[:, 1:]).max()     # control steps 2-49
        assert np.hypot(fastest, 3 * fastest) / ramp < 0.45


def test_joint_targets_ramp_then_hold_the_command(world):
    cmd = world.actuator_commands(FAST_TURN_M[None])[0]
    world._fill_controls(cmd)
    rows = world._commands_by_step                     # (50, 12, nu)
    joints = world._ramp.actuators
    assert joints.tolist() == [0, 1, 2, 3]             # the arm's hinges; not the fingers
    w = np.arange(1, 11) / 10
    for t in (0, 24, 25):
        before = cmd[t - 1, joints] if t else np.zeros(4)
        np.testing.assert_allclose(rows[t, :10, joints].T, (1 - w)[:, None] * before + w[:, None] * cmd[t, joints],
                                   atol=1e-15)
        np.testing.assert_array_equal(rows[t, 9:, joints].T, np.broadcast_to(cmd[t, joints], (3, 4)))
        np.testing.assert_array_equal(rows[t, :, 4:], np.broadcast_to(cmd[t, 4:], (12, 2)))
    # the hand ends every control step on its command (the servo stops it in substep 11)
    rec = world.run_commands(world.commands(FAST_TURN_M))
    np.testing.assert_allclose(rec["qpos"][:, :4] / np.pi, world.commands(FAST_TURN_M)[:, :4], atol=1e-6)
    assert envs.load("planar_tools").ramp_substeps is None     # the planar world: no ramp
