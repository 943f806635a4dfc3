"""The contact world: the ball moves only when a stick pushes it, never through it, and
comes to rest; the arm, the grasp and the outcome are planar_tools'; bad physics is
refused at load.

The fastest a point of a held stick moves, measured on the ramped joint paths of 100 000
random motor vectors (``planar_contact.held_stick_speeds``, forestier2017, stick 1 as if
held from step 2), is 102.0 m/s; MAX_TIP_SPEED is that number, and the sweep test drives a
stick through the ball at it.
"""
import math
import re

import mujoco
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.bench.world import search_episodes
from hacob_mj.dmp import N_STEPS
from hacob_mj.envs import planar_contact as C
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.planar_contact import MujocoContactWorld
from hacob_mj.paths import model_path

from test_kinematic_rules import CLOSED, HANDLE1, OPEN, offset_from, trajectory

MEASURED_TIP_SPEED = 102.0          # m/s, over 100 000 random episodes (module docstring)
BALL = P.LAYOUT.span("ball_x", "ball_y")
HAND = P.LAYOUT.span("hand_x", "gripper")
MAGNETS = P.LAYOUT.span("stick1_x", "stick2_y")
REST_BALL = np.array(P.BALL_REST)


@pytest.fixture(scope="module")
def world():
    return envs.load("planar_tools_contact")


@pytest.fixture(scope="module")
def fine():
    """The contact world with every step at the fine settings (the reference)."""
    return MujocoContactWorld(coarse_until_grasp=False)


@pytest.fixture(scope="module")
def until_grasp():
    """Coarse until the first grasp, every later step fine (the world before its steps
    clear of the ball went coarse)."""
    return MujocoContactWorld(coarse_clear_of_ball=False)


@pytest.fixture(scope="module")
def magnet():
    return envs.load("planar_tools")


@pytest.fixture(scope="module")
def searched():
    """Motor parameters whose kinematic episode grasps a stick / moves the ball."""
    stick, obj = search_episodes(envs.load("planar_tools_kinematic"), 40, 200, seed=2016, scan=20000)
    return stick, obj


@pytest.fixture(scope="module")
def pushing(world, searched):
    """(motor parameters, outcomes) of 16 episodes that move the ball in the contact world."""
    M = searched[1][:40]
    S = world.execute_batch(M)
    moved = np.abs(S[:, BALL] - REST_BALL).max(axis=1) > 0.01
    assert moved.sum() >= 16
    return M[moved][:16], S[moved][:16]


def retimed(substeps: int, text: str | None = None) -> str:
    """The contact MJCF with another number of substeps, every gain that depends on the
    timestep following it (servos, welds, contact time constants): only the timestep differs."""
    text = model_path("planar_tools_contact.xml").read_text() if text is None else text
    h = C.CONTROL_STEP / substeps
    kp, kv = 1 / h ** 2, 1 / h
    for old, new in (
        (r'timestep="[^"]*"', f'timestep="{h!r}"'),
        (r'name="hacob_substeps" data="\d+"', f'name="hacob_substeps" data="{substeps}"'),
        (r'<equality solref="[^"]*"', f'<equality solref="{-kp!r} {-kv!r}"'),
        (r'gainprm="9079202.768874502" biasprm="[^"]*"', f'gainprm="{math.pi * kp!r}" biasprm="0 {-kp!r} {-kv!r}"'),
        (r'gainprm="578" biasprm="[^"]*"',
         f'gainprm="{0.0002 * kp!r}" biasprm="{0.0002 * kp!r} {-0.01 * kp!r} {-0.01 * kv!r}"'),
        (r'solref="0.0011764705882352942 1"', f'solref="{2 * h!r} 1"'),
    ):
        text, n = re.subn(old, new, text)
        assert n >= 1, old
    return text


def write(tmp_path, text: str, name="contact.xml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def stick_geoms(world):
    return [g for b in world.rules.stick_body for g in range(world.model.ngeom) if world.model.geom_bodyid[g] == b]


# ---------------------------------------------------------------- the world and its model
def test_registered_in_every_dmp_set_with_the_planar_spec():
    from hacob_mj.dmp import DMP_SETS
    for dmp in DMP_SETS:
        name = envs.dmp_world_name("planar_tools_contact", dmp)
        assert name in envs.names() and envs.portable(name)
        spec, planar = envs.spec(name), envs.spec(envs.dmp_world_name("planar_tools", dmp))
        assert spec.name == name and spec.dmp == dmp and spec.layout == planar.layout
        assert spec.behaviour == planar.behaviour
    assert envs.load("planar_tools_contact_pydmps2014").dmp.name == "pydmps2014"


def test_the_model_has_no_magnet_and_only_sticks_touch_the_ball(world):
    model = world.model
    assert model.neq == 2 and not world.rules.magnet_weld            # the two grasp welds only
    assert not model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    ball = [g for g in range(model.ngeom) if model.geom_bodyid[g] == world.rules.ball_body]
    sticks = set(stick_geoms(world))
    for g in range(model.ngeom):
        for b in ball:
            touches = bool(model.geom_contype[g] & model.geom_conaffinity[b] or
                           model.geom_contype[b] & model.geom_conaffinity[g])
            assert touches == (g in sticks)
    # the sticks do not touch each other
    assert not any(model.geom_contype[g] & model.geom_conaffinity[k] for g in sticks for k in sticks)
    checks = world.contact_checks
    assert checks["step_at_max_speed"] <= checks["tunnel_allowed"] == pytest.approx(0.065)
    assert checks["reach"] == pytest.approx(1.1115, abs=1e-4) and checks["ball_gap"] == pytest.approx(1.15)
    assert checks["tau_max"] == pytest.approx(0.05, rel=1e-3)
    assert checks["settle_bound_s"] < C.SETTLE_LIMIT * C.CONTROL_STEP


def test_deadbeat_checks_hold_for_the_arm_and_the_grasp_welds(world):
    from hacob_mj.envs.deadbeat import MAX_EXTRA_INERTIA, check_model, extra_inertia
    check_model(world.model, world.data, world.rules, "contact")
    assert 0 < max(extra_inertia(world.model, world.data, world.rules).values()) < 0.5 * MAX_EXTRA_INERTIA
    assert len(world.rules.welds) == 2


@pytest.mark.parametrize("coarse", [True, False])
def test_joint_targets_ramp_across_the_substeps_and_end_on_the_command(world, fine, coarse):
    """The coarse rows (3 substeps) where an episode starts, the fine ones (68) of the
    all-fine world: both ramp and end each step on its command."""
    cmd = world.commands(np.random.default_rng(3).uniform(-1, 1, 12))
    ctrl = cmd[:, world.command_of_actuator]
    w_ = world if coarse else fine
    w_._fill_controls(ctrl)
    rows = (w_._coarse_rows if coarse else w_._commands_by_step).copy()
    assert rows.shape[1] == (3 if coarse else 68)
    assert rows[:, -1].tobytes() == ctrl.tobytes()               # each step ends on its command
    joints, n = w_._fine_ramp.actuators, rows.shape[1]
    start = np.concatenate([np.zeros((1, len(joints))), ctrl[:-1, joints]])      # from the rest angles
    w = (np.arange(n) + 1.0) / n
    np.testing.assert_allclose(rows[:, :, joints], start[:, None] + w[None, :, None] * (ctrl[:, None, joints]
                                                                                        - start[:, None]), atol=1e-15)
    gripper = np.flatnonzero(w_.command_of_actuator == 3)
    assert (rows[:, :, gripper] == ctrl[:, None, gripper]).all()   # the gripper's command is a step


# ---------------------------------------------------------------- coarse until the first grasp
def test_the_coarse_settings_are_planar_tools_and_deadbeat(world, magnet):
    """The coarse settings are planar_tools' (timestep, servo gains, welds), deadbeat at
    their timestep; between episodes the model holds the MJCF's fine settings."""
    from hacob_mj.envs.deadbeat import check_servos, check_welds
    c, f = world.coarse, world.fine
    assert (c.substeps, f.substeps) == (magnet.substeps, 68) == (3, 68)
    assert c.timestep == pytest.approx(magnet.model.opt.timestep, rel=1e-15)
    np.testing.assert_allclose(c.gain, magnet.model.actuator_gainprm[:, 0], rtol=1e-14)
    np.testing.assert_allclose(c.bias, magnet.model.actuator_biasprm[:, :3], rtol=1e-14)
    np.testing.assert_allclose(c.weld_solref, magnet.model.eq_solref[magnet.rules.grasp_weld], rtol=1e-14)
    world.execute(np.random.default_rng(1).uniform(-1, 1, 12))
    assert world.physics is f and world.model.opt.timestep == f.timestep == 0.04 / 68
    model = world.model
    try:
        c.apply(model, world.rules.welds)
        check_servos(model, "coarse")
        check_welds(model, world.rules.welds, "coarse")
        model.opt.timestep = f.timestep              # the coarse gains at the fine timestep: refused
        with pytest.raises(ValueError, match="actuator 'joint1'.*needs kp = armature / timestep"):
            check_servos(model, "mixed")
    finally:
        f.apply(model, world.rules.welds)
    assert model.opt.timestep == f.timestep and model.actuator_biasprm[0, 1] == -2890000


def test_an_episode_without_a_grasp_runs_coarse_sticks_and_ball_exactly_at_rest(world, fine):
    """20 random episodes that grasp nothing: every step at 3 substeps, no settling, the
    sticks and the ball exactly where they started, the hand as the all-fine world's
    (measured: 1.6e-6)."""
    M = np.random.default_rng(8).uniform(-1, 1, (60, 12))
    quiet = []
    for m in M:
        s = world.execute(m)
        if world.grasp_step < 0:
            quiet.append(m)
            assert (world.step_substeps == 3).all() and world.settle_steps == 0
            assert world.data.qpos[world._watch].tobytes() == world.model.qpos0[world._watch].tobytes()
            assert not world.data.qvel[world._watch].any()
            assert s[MAGNETS].tobytes() == world.execute(np.zeros(12))[MAGNETS].tobytes()
    assert len(quiet) >= 40
    S, R = world.execute_batch(np.array(quiet)), fine.execute_batch(np.array(quiet))
    assert (S[:, BALL] == REST_BALL).all() and (S[:, MAGNETS] == R[:, MAGNETS]).all()
    assert 0 < np.abs(S[:, HAND] - R[:, HAND]).max() < 1e-5


def test_a_grasp_switches_to_the_fine_settings_after_the_grasping_step(until_grasp, fine, searched):
    """Grasping episodes, coarse until the grasp only: coarse up to the step at whose end
    the stick is grasped, fine from the next one (the timestep the model has at each step's
    end, and the substeps each step ran); the outcome is the all-fine world's within 1e-5
    (hand) and 1e-4 (sticks)."""
    world = until_grasp
    M = searched[0][:12]
    for m in M:
        h = []
        rec = world.run_episode(m, on_step=lambda t, model, data: h.append(model.opt.timestep))
        g = int(np.flatnonzero(rec["held"].any(axis=1))[0])
        assert world.grasp_step == g
        assert (np.array(h[:g]) == world.coarse.timestep).all() and (np.array(h[g:]) == world.fine.timestep).all()
        assert (world.step_substeps[:g + 1] == 3).all() and (world.step_substeps[g + 1:] == 68).all()
        world.execute(m)
        assert world.grasp_step == g and (world.step_substeps[g + 1:] == 68).all()
    S, R = world.execute_batch(M), fine.execute_batch(M)
    assert np.abs(S[:, HAND] - R[:, HAND]).max() < 1e-5
    assert np.abs(S[:, MAGNETS] - R[:, MAGNETS]).max() < 1e-4


def contact_steps(world, M):
    """Per episode of M (run step by step), the substeps each control step ran, whether a
    contact existed at any of its substeps, and the first grasp's step; the worst excess
    of a held stick's handle or magnet displacement over the clearance bound, and the
    largest ratio of the two, in the steps that ran coarse with a stick held."""
    model, data, rules, cl = world.model, world.data, world.rules, world.clearance
    touched, worst = [], [-math.inf, 0.0]

    def stepping(t):                          # world._control_step, watching every substep
        world._choose(t)
        held = [i for i, x in enumerate(rules.held) if x]
        coarse = world.physics is world.coarse
        if coarse and held:
            traj, act = world._ctrl_traj, world._fine_ramp.actuators
            prev = traj[t - 1, act] if t else world._fine_ramp.rest
            q = data.qpos[cl.qpos_adr].copy()
            span = np.maximum(np.abs(math.pi * prev - q), np.abs(math.pi * traj[t, act] - q))
            start = {i: (data.site_xpos[rules.handle_site[i]][:2].copy(),
                         data.site_xpos[rules.magnet_site[i]][:2].copy()) for i in held}
        contact = False
        rows = world._rows[t]
        for row in rows:
            data.ctrl[:] = row
            mujoco.mj_step(model, data)
            contact |= data.ncon > 0
            if coarse and held:
                mujoco.mj_kinematics(model, data)
                for i in held:
                    bound = float(span @ cl.rho[i])
                    moved = max(np.linalg.norm(data.site_xpos[rules.handle_site[i]][:2] - start[i][0]),
                                np.linalg.norm(data.site_xpos[rules.magnet_site[i]][:2] - start[i][1]))
                    worst[0] = max(worst[0], moved - bound)
                    if bound > 0.05:
                        worst[1] = max(worst[1], moved / bound)
        world.step_substeps[t] = len(rows)
        touched[-1][t] = contact

    world._control_step = stepping
    substeps, grasps = [], []
    try:
        for m in M:
            touched.append(np.zeros(N_STEPS, dtype=bool))
            world.run_episode(m)
            substeps.append(world.step_substeps.copy())
            grasps.append(world.grasp_step)
    finally:
        del world._control_step
    return np.array(substeps), np.array(touched), np.array(grasps), worst


def test_after_the_grasp_only_steps_clear_of_the_ball_run_coarse(world, fine, searched, pushing):
    """Grasping and ball-moving episodes, every step under the rules: no step that ran
    coarse had a contact at any substep, some steps after a grasp ran coarse (most, in
    grasping episodes: measured 0.85) and every step with a contact ran fine; a held
    stick's ends moved no farther than the clearance's bound, which is nearly tight
    (measured: 1.9e-3 m under it at worst, 0.955 of it at most); the outcomes are the
    all-fine world's: same categories, hand within 1e-5, sticks 1e-4 (measured 2.3e-5),
    ball 1e-3 (measured 1.5e-5)."""
    from hacob_mj.analysis.behaviour import behaviour
    M = np.concatenate([searched[0][:20], pushing[0]])
    substeps, touched, grasps, (excess, ratio) = contact_steps(world, M)
    coarse = substeps == 3
    assert not (coarse & touched).any()
    assert touched.sum() >= 16 and (substeps[touched] == 68).all()
    assert (grasps >= 0).all()
    after = np.arange(N_STEPS)[None, :] > grasps[:, None]
    assert (coarse[~after]).all()                      # up to the grasp: coarse, as before
    assert 0.7 < coarse[:20][after[:20]].mean() < 1.0
    assert excess < 0 and ratio > 0.9
    S, R = world.execute_batch(M), fine.execute_batch(M)
    rule = world.spec.behaviour
    assert (behaviour(S, rule) == behaviour(R, rule)).all()
    assert np.abs(S[:, HAND] - R[:, HAND]).max() < 1e-5
    assert np.abs(S[:, MAGNETS] - R[:, MAGNETS]).max() < 1e-4
    assert np.abs(S[:, BALL] - R[:, BALL]).max() < 1e-3


# An episode of the contact study (H-GR-AMB, seed 13, iteration 98 140): stick 2 pushes the
# ball, is let go at step 25, and the ball coasts back into it during the quiet steps after.
# Run as one coarse stretch (the clearance tested at its first step only), that contact came
# at the coarse timestep and MuJoCo diverged (mjWARN_BADQACC at stick 2's x, step 32).
COASTING_INTO_A_STICK = np.array([
    -0.15448954816548743, 0.29626104791809804, -0.45578580388944995, -0.34004742537943217,
    -0.0574908798434321, 0.36982262324748244, 0.18059497695376858, 0.8619603389755468,
    0.0851509570564022, 0.7913168119111789, 0.1492719783601948, -0.4529397343795291])


def test_a_ball_coasting_into_a_let_go_stick_meets_it_at_the_fine_timestep(world, fine):
    """The learner's path (``execute``: quiet steps in stretches): after the release the
    stretch runs a step at a time while the ball moves, the steps still clear of the stick
    coarse and those from the first that is not fine; the episode is stable and its outcome
    the all-fine world's (same category; the ball within 2e-3, measured 1.65e-3: a coast
    run partly coarse ends where the all-fine one does but not at the same time, so the
    ball meets the let-go stick a little later, docs/contact.md). Every step under the
    rules (``run_episode``) runs the same steps at the same settings, and no step that ran
    coarse had a contact."""
    from hacob_mj.analysis.behaviour import behaviour
    S = world.execute(COASTING_INTO_A_STICK)
    assert world.grasp_step == 8
    assert world.step_substeps[26] == 3 and (world.step_substeps[27:] == 68).all()
    stretch = world.step_substeps.copy()
    substeps, touched, _, _ = contact_steps(world, COASTING_INTO_A_STICK[None])
    assert (substeps[0] == stretch).all()
    assert touched[0, 27:].any() and not (touched & (substeps == 3)).any()
    R = fine.execute(COASTING_INTO_A_STICK)
    rule = world.spec.behaviour
    assert behaviour(S[None], rule) == behaviour(R[None], rule)
    assert np.abs(S - R).max() < 2e-3


def test_the_clearance_bounds_a_sweep_a_coasting_ball_and_a_moving_free_stick():
    """Stick 1 held, the arm still, far from the ball: clear. A command that sweeps the
    stick over the ball is not; a ball coasting towards the stick is clear while it cannot
    close the gap within the control step (speed x 0.04 s under the gap less the reach);
    a free stick must move slower than the rest speed."""
    world = MujocoContactWorld()
    q_grasp = offset_from(HANDLE1, 0.05, q0=(0.5, 0.3, 0.2))
    here = np.array([0.5, 0.0, 0.0])                  # stretched to the left, stick 1 along the arm
    rec = world.run_commands(trajectory([(0, q_grasp, OPEN), (5, q_grasp, CLOSED), (10, here, CLOSED)]))
    assert rec["held"][-1, 0] and not rec["held"][-1, 1]
    assert (rec["ball"][-1] == REST_BALL).all()
    cl, data = world.clearance, world.data
    assert cl.clear(here, here)
    turn = here - np.array([1.0, 0.0, 0.0])            # joint 1 by pi: over the top, through the ball
    assert not cl.clear(here, turn) and not cl.clear(turn, here)
    # the ball's gap to each stick's axis, by sampling the axis; the speed that closes
    # the nearer one (less its reach) within one control step
    closing = math.inf
    for i in range(2):
        a, b = data.site_xpos[cl.handle[i]][:2], data.site_xpos[cl.magnet[i]][:2]
        gap = np.linalg.norm(a + np.linspace(0, 1, 100001)[:, None] * (b - a) - REST_BALL, axis=1).min()
        assert 0.3 < gap
        closing = min(closing, (gap - cl.reach[i]) / C.CONTROL_STEP)
    for speed, clear in ((1e-12, True), (0.99 * closing, True), (1.01 * closing, False)):
        data.qvel[cl.ball_dofs[0]] = -speed
        assert cl.clear(here, here) is clear, speed
    data.qvel[cl.ball_dofs[0]] = 0.0
    for speed, clear in ((0.5 * C.REST_SPEED, True), (C.REST_SPEED, False)):
        data.qvel[cl.stick_dofs[1][2]] = speed
        assert cl.clear(here, here) is clear, speed
    data.qvel[cl.stick_dofs[1][2]] = 0.0
    assert cl.clear(here, here)


def test_the_ball_moving_episodes_move_the_ball_as_all_fine(world, fine, pushing):
    """The pushes of the all-fine world, the same category, the ball within 1e-3."""
    from hacob_mj.analysis.behaviour import behaviour
    M, S = pushing
    R = fine.execute_batch(M)
    rule = world.spec.behaviour
    assert (behaviour(S, rule) == behaviour(R, rule)).all()
    assert np.abs(S[:, BALL] - R[:, BALL]).max() < 1e-3


def test_an_episode_without_a_grasp_costs_about_the_magnet_worlds(world, fine, magnet):
    """CPU time per episode (process_time), no-grasp episodes: near planar_tools' (3
    substeps per control step both), far below the all-fine world's (68)."""
    import time
    quiet = []
    for m in np.random.default_rng(9).uniform(-1, 1, (60, 12)):
        world.execute(m)
        if world.grasp_step < 0:
            quiet.append(m)

    def cost(w, n=2):
        best = math.inf
        for _ in range(n):
            t = time.process_time()
            for m in quiet:
                w.execute(m)
            best = min(best, (time.process_time() - t) / len(quiet))
        return best
    c, m, f = cost(world), cost(magnet), cost(fine, 1)
    # measured on the 2-core VM beside a study: c / m 1.2-1.8, f / c 13-18 (3 against 68
    # substeps); the bounds leave room for a loaded machine (the substep counts
    # themselves are tested exactly above)
    assert c < 4 * m and f > 5 * c, (c, m, f)


def test_arm_grasp_and_samples_are_planar_tools(world, magnet, searched):
    """Where the ball meets no stick, the outcome is planar_tools' to the physics' precision:
    same grasps (the sticks' samples), same hand, same gripper."""
    M = np.concatenate([np.random.default_rng(4).uniform(-1, 1, (20, 12)), searched[0][:30]])
    S, R = world.execute_batch(M), magnet.execute_batch(M)
    quiet = (S[:, BALL] == REST_BALL).all(axis=1) & (R[:, BALL] == REST_BALL).all(axis=1)
    assert quiet.sum() >= 40
    assert np.abs(S[:, HAND] - R[:, HAND]).max() < 1e-5
    assert (S[:, P.LAYOUT.span("gripper")] == R[:, P.LAYOUT.span("gripper")]).all()
    assert np.abs(S[quiet][:, MAGNETS] - R[quiet][:, MAGNETS]).max() < 1e-4
    moved = (np.abs(R[:, MAGNETS] - magnet.execute(np.zeros(12))[MAGNETS]) > 0.01).any(axis=1)
    assert moved.sum() >= 25                                        # the grasps were exercised


# ---------------------------------------------------------------- only a stick moves the ball
def test_the_ball_moves_only_through_a_sticks_contact(pushing):
    """The same episodes, with the sticks' collision bits cleared: the ball never moves."""
    M = np.concatenate([np.random.default_rng(5).uniform(-1, 1, (20, 12)), pushing[0]])
    ghost = MujocoContactWorld()
    ghost.model.geom_contype[stick_geoms(ghost)] = 0
    S = ghost.execute_batch(M)
    assert (S[:, BALL] == REST_BALL).all()
    assert (S[:, P.LAYOUT.index("box")] == 0).all() and (S[:, P.LAYOUT.index("dist")] == pytest.approx(0.2))
    assert (np.abs(pushing[1][:, BALL] - REST_BALL).max(axis=1) > 0.01).all()


# ---------------------------------------------------------------- no tunnelling
def test_the_measured_tip_speed_is_max_tip_speed(searched):
    """The fastest held-stick speed of 5 000 random and the grasping and ball-moving
    episodes is below MAX_TIP_SPEED, which is the 100 000-episode measurement."""
    assert C.MAX_TIP_SPEED == MEASURED_TIP_SPEED
    M = np.concatenate([np.random.default_rng(0).uniform(-1, 1, (5000, 12)), *searched])
    assert 60 < C.held_stick_speeds(M, samples=9).max() <= C.MAX_TIP_SPEED


def test_the_simulated_held_sticks_are_no_faster_than_measured(searched):
    """Per substep, a held stick's handle and magnet move no faster than the ramped joint
    paths say (the measurement is the simulation's)."""
    world = MujocoContactWorld()
    rules, data = world.rules, world.data
    fastest = [0.0]

    def recording(t):
        before = [(data.site_xpos[h].copy(), data.site_xpos[m].copy())
                  for h, m, held in zip(rules.handle_site, rules.magnet_site, rules.held) if held]
        model, ctrl = world.model, data.ctrl
        for row in world._rows[t]:
            ctrl[:] = row
            mujoco.mj_step(model, data)
            mujoco.mj_kinematics(model, data)
            now = [(data.site_xpos[h].copy(), data.site_xpos[m].copy())
                   for h, m, held in zip(rules.handle_site, rules.magnet_site, rules.held) if held]
            for (h0, m0), (h1, m1) in zip(before, now):
                fastest[0] = max(fastest[0], np.linalg.norm(h1 - h0), np.linalg.norm(m1 - m0))
            before = now

    world._control_step = recording
    M = searched[0][:15]
    world.execute_batch(M)
    del world._control_step
    bound = C.held_stick_speeds(M).max()
    assert 20 < fastest[0] / world.model.opt.timestep <= 1.01 * bound


def sweep_commands():
    """Grasp stick 1, stretch the arm to the left (the stick along it, 1.0-1.6 from the
    base), then turn joint 1 by pi in one control step: clockwise over the ball's side,
    the stick's point at radius r moving at pi r / 0.04 s."""
    q_grasp = offset_from(HANDLE1, 0.05, q0=(0.5, 0.3, 0.2))
    return trajectory([(0, q_grasp, OPEN), (5, q_grasp, CLOSED), (10, np.array([0.5, 0.0, 0.0]), CLOSED),
                       (20, np.array([-0.5, 0.0, 0.0]), CLOSED)])


def sweeps(world, speed, phases=16):
    """The ball's displacement at the end of each sweep, and the deepest a stick got into
    it: the ball at the radius where the stick moves at ``speed``, just before the top, at
    ``phases`` offsets spanning one substep's turn."""
    radius = speed * C.CONTROL_STEP / math.pi
    ball = world.rules.ball_body
    model, data = world.model, world.data
    deepest = [0.0]

    def substeps(t):                 # world._control_step, noting every contact's depth
        for row in world._rows[t]:
            data.ctrl[:] = row
            mujoco.mj_step(model, data)
            if data.ncon:
                deepest[0] = max(deepest[0], -float(data.contact.dist[:data.ncon].min()))

    world._control_step = substeps
    ends = []
    try:
        for k in range(phases):
            angle = math.pi / 2 - k / phases * math.pi / world.substeps
            model.body_pos[ball, :2] = radius * math.cos(angle), radius * math.sin(angle)
            rec = world.run_commands(sweep_commands())
            assert rec["held"][6:, 0].all()
            ends.append(rec["ball"][-1, :2] - model.body_pos[ball, :2])
    finally:
        del world._control_step
    return np.array(ends), deepest[0]


def test_a_stick_swept_at_the_fastest_speed_pushes_the_ball_never_through_it():
    world = MujocoContactWorld()
    moved, deepest = sweeps(world, C.MAX_TIP_SPEED)
    # at the top the stick moves along +x: at every phase the ball goes that way, far
    assert (moved[:, 0] > 5.0).all(), moved
    # and the stick's axis never reached the ball's centre (measured: 0.058)
    assert 0.03 < deepest < world.contact_checks["tunnel_allowed"]


def test_the_sweep_catches_tunnelling_with_a_coarse_timestep(tmp_path, monkeypatch):
    """The same sweeps at 17 substeps (0.24 m per substep): the stick passes through the
    ball at some phases, so the test above would see tunnelling."""
    monkeypatch.setattr(C, "MAX_TIP_SPEED", 20.0)                   # let the load check pass
    coarse = MujocoContactWorld(xml_path=write(tmp_path, retimed(17)))
    moved = np.linalg.norm(sweeps(coarse, MEASURED_TIP_SPEED, phases=8)[0], axis=1)
    assert (moved < 0.3).any() and (moved > 5.0).any()


# ---------------------------------------------------------------- determinism
def test_same_seed_same_bytes_and_every_path_agrees(world, searched, pushing):
    M = np.concatenate([np.random.default_rng(7).uniform(-1, 1, (6, 12)), searched[0][:6], pushing[0][:6]])
    a = world.execute_batch(M)
    assert a.tobytes() == world.execute_batch(M).tobytes()
    assert np.array([world.execute(m) for m in M[::-1]])[::-1].tobytes() == a.tobytes()
    assert MujocoContactWorld().execute_batch(M).tobytes() == a.tobytes()
    # every control step under the rules, one mj_step per substep (run_episode) against
    # the native stretches of execute
    assert np.array([world.run_episode(m)["outcome"] for m in M]).tobytes() == a.tobytes()
    assert (np.abs(a[:, BALL] - REST_BALL).max(axis=1) > 0.01).sum() >= 6


# ---------------------------------------------------------------- settling
def test_the_ball_comes_to_rest_within_the_limit(pushing):
    world = MujocoContactWorld()
    steps = []
    for m in pushing[0]:
        world.execute(m)
        steps.append(world.settle_steps)
        watch = world._watch
        assert np.abs(world.data.qvel[watch]).max() < C.REST_SPEED
    assert world.unsettled == 0 and max(steps) < C.SETTLE_LIMIT
    assert max(steps) >= 2                        # some episodes end with the ball still moving


# ---------------------------------------------------------------- refused at load
def _edit(pattern, replacement, count=1):
    def edit(text):
        new, n = re.subn(pattern, replacement, text, count=count)
        assert n == count or count == 0, pattern
        return new
    return edit


@pytest.mark.parametrize("edit,match", [
    # half the substeps, the gains following: 0.12 m per substep at the fastest speed
    (lambda t: retimed(34, t), r"timestep 0.00117647 s .* move 0.12 m per physics step, more than 1 x "
                               r"\(ball radius 0.05 \+ stick radius 0.015\) = 0.065 m.*hacob_substeps >= 63"),
    # ... or the timestep alone: the servos are no longer deadbeat (deadbeat.py)
    (_edit(r'timestep="[^"]*"', 'timestep="0.0005"'), r"actuator 'joint1'.*timestep 0.0005 needs kp"),
    # a thinner ball
    (_edit(r'class="ball_geom" type="sphere" size="0.05"', 'class="ball_geom" type="sphere" size="0.03"'),
     r"ball radius 0.03 \+ stick radius 0.015\) = 0.045 m"),
    # the ball within the arm's reach
    (_edit(r'<body name="ball" sleep="init" pos="0 1.2 0">', '<body name="ball" sleep="init" pos="0 1.1 0">'),
     r"the arm reaches 1.112 from its base and the ball's edge is 1.05"),
    # an arm link that touches the ball
    (_edit(r'<geom name="segment3" ', '<geom name="segment3" contype="2" '),
     r"geom 'segment3' collides with the ball"),
    # no damping on the ball: it would never come to rest
    (_edit(r'<joint name="ball_x" class="planar_x" damping="0.002"/>', '<joint name="ball_x" class="planar_x"/>'),
     r"joint 'ball_x' has damping 0"),
    (_edit(r'<flag ', '<flag damper="disable" '), r"joint damping is disabled"),
    # too little: 1 s to decay e-fold, 12 s to rest
    (_edit(r'damping="0.002"', 'damping="0.0001"', count=2),
     r"tau = 1 s\) takes 12.23 s to bring 204 m/s under 0.001 m/s, beyond the settling limit of 25"),
    (_edit(r'<flag ', '<flag contact="disable" '), r"contacts are disabled"),
    # coarse "until the grasp" finer than the fine settings
    (_edit(r'name="hacob_coarse_substeps" data="3"', 'name="hacob_coarse_substeps" data="69"'),
     r"hacob_coarse_substeps must lie in \[1, hacob_substeps = 68\], got 69"),
    # contacts stiffer than the timestep can integrate
    (_edit(r'solref="0.0011764705882352942 1"', 'solref="0.001 1"', count=2),
     r"contact time constant 0.001 s is below 2 x timestep = 0.00117647 s"),
])
def test_bad_physics_is_refused_at_load_with_the_number(tmp_path, edit, match):
    text = model_path("planar_tools_contact.xml").read_text()
    new = edit(text)
    assert new != text
    with pytest.raises(ValueError, match=match):
        MujocoContactWorld(xml_path=write(tmp_path, new))


def test_list_shows_the_contact_worlds(capsys):
    from hacob_mj.cli import main
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in ("planar_tools_contact ", "planar_tools_contact_pydmps2014 ", "planar_tools_contact_explauto2016 "):
        assert name in out
