"""Fidelity of the MuJoCo world to the exact kinematic model (docs/model.md#the-mujoco-world).

Random motor parameters almost never grasp a stick (0.76 %) or move the ball (0.04 %), so
the episodes that exercise the welds are found by searching with the kinematic model:
random scanning for stick episodes, then Gaussian perturbations of those (and of the
ball-moving ones found) until there are enough that move the ball.

The bounds are what the world achieves, with a margin over the measured worst case, so
that a regression shows. Measured on these sets with the forestier2017 DMP
(``scripts/twin_agreement.py``, which also runs 200 000 random episodes): every category
equal; hand at most 6.5e-6 off, magnets 4.5e-4, the ball 2.8e-5; gripper and box identical.
``planar_tools_fast`` (one substep while nothing is held) meets the same bounds: every
category equal, hand 5.6e-6, magnets 4.4e-4, ball 2.8e-5 (``--world planar_tools_fast``).
The distance to the nearest box centre follows the ball, so it cannot be identical where
the ball is not: it is checked to differ by no more than the ball does.
"""
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.analysis.behaviour import HAND, OBJECT, STICK, behaviour
from hacob_mj.bench.world import boxed_episodes, search_episodes
from hacob_mj.envs import planar_spec as P

LAYOUT = P.LAYOUT
HAND_XY = LAYOUT.span("hand_x", "hand_y")
GRIPPER = LAYOUT.span("gripper")
MAGNETS = LAYOUT.span("stick1_x", "stick2_y")
BALL = LAYOUT.span("ball_x", "ball_y")
BOX, DIST = LAYOUT.index("box"), LAYOUT.index("dist")
MAX_HAND_ERROR = 1e-4
MAX_MAGNET_ERROR = 1e-3      # the ball sits on a magnet: the same bound
N_RANDOM, N_STICK, N_OBJECT = 300, 120, 120


@pytest.fixture(scope="module", params=["planar_tools", "planar_tools_fast"])
def twins(request):
    """Each planar magnet world in MuJoCo with the kinematic model: the same bounds hold
    for both (``planar_tools_fast``: one substep while nothing is held, docs/model.md)."""
    return envs.load(request.param), envs.load("planar_tools_kinematic")


@pytest.fixture(scope="module")
def worlds():
    return envs.load("planar_tools"), envs.load("planar_tools_kinematic")


@pytest.fixture(scope="module")
def searched(worlds):
    """Motor parameters whose kinematic episode grasps a stick / moves the ball."""
    return search_episodes(worlds[1], N_STICK, N_OBJECT, seed=2016)


def assert_faithful(worlds, M):
    """Same category for every episode, the claimed bounds on every value."""
    mj, kin = worlds
    S, R = mj.execute_batch(M), kin.execute_batch(M)
    rule = kin.spec.behaviour
    np.testing.assert_array_equal(behaviour(S, rule), behaviour(R, rule))
    assert np.abs(S[:, HAND_XY] - R[:, HAND_XY]).max() <= MAX_HAND_ERROR
    np.testing.assert_array_equal(S[:, GRIPPER], R[:, GRIPPER])
    assert np.abs(S[:, MAGNETS] - R[:, MAGNETS]).max() <= MAX_MAGNET_ERROR
    ball_error = np.linalg.norm(S[:, BALL] - R[:, BALL], axis=1)
    assert ball_error.max() <= MAX_MAGNET_ERROR
    np.testing.assert_array_equal(S[:, BOX], R[:, BOX])
    # the distance to the nearest box centre is 1-Lipschitz in the ball's position: it
    # differs by no more than the ball does (and not at all where the ball agrees exactly)
    assert (np.abs(S[:, DIST] - R[:, DIST]) <= ball_error + 1e-15).all()
    return R


def test_random_motor_parameters(twins):
    assert_faithful(twins, np.random.default_rng(1).uniform(-1, 1, (N_RANDOM, 12)))


def test_episodes_that_grasp_sticks(twins, searched):
    stick, _ = searched
    assert len(stick) >= 100
    R = assert_faithful(twins, stick)
    assert (behaviour(R, twins[1].spec.behaviour) == STICK).all()
    moved = moved_sticks(R)
    assert moved[:, 0].sum() >= 20 and moved[:, 1].sum() >= 20      # both tools are exercised


def test_episodes_that_move_the_ball(twins, searched):
    _, obj = searched
    assert len(obj) >= 100
    R = assert_faithful(twins, obj)
    assert (behaviour(R, twins[1].spec.behaviour) == OBJECT).all()
    moved = moved_sticks(R)
    assert moved[:, 0].sum() >= 10 and moved[:, 1].sum() >= 10      # the ball is moved with each stick
    assert (behaviour(R, twins[1].spec.behaviour) != HAND).all()


@pytest.fixture(scope="module")
def boxed(worlds, searched):
    """Motor parameters whose kinematic episode ends with the ball in a box: small
    perturbations of the ball-moving ones (about 1 in 110 of them)."""
    return boxed_episodes(worlds[1], searched[1])


def test_episodes_that_put_the_ball_in_a_box(twins, boxed):
    assert len(boxed) >= 20
    R = assert_faithful(twins, boxed)
    assert len(np.unique(R[:, BOX])) >= 3


def moved_sticks(S):
    """(n, 2): whether each stick's magnet ended away from its rest position."""
    rule = envs.spec("planar_tools").behaviour
    return np.stack([np.abs(S[:, i] - rest) > rule.tolerance for i, rest in rule.stick], axis=1)


SPEED_FLAGS = 'damper="disable" eulerdamp="disable" refsafe="disable" sensor="disable" '


def world_without(setting: str, tmp_path):
    """The planar MuJoCo world with one of its speed settings undone (the same physics)."""
    import mujoco
    from hacob_mj.envs.planar_mujoco import MujocoPlanarWorld
    from hacob_mj.paths import model_path
    if setting == "speed flags":
        text = model_path("planar_tools.xml").read_text()
        assert SPEED_FLAGS in text
        (tmp_path / "planar_tools.xml").write_text(text.replace(SPEED_FLAGS, ""))
        return MujocoPlanarWorld(xml_path=tmp_path / "planar_tools.xml")
    world = envs.load("planar_tools")
    if setting == "sleeping":
        world.model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    else:
        assert world.rules.switch_constraints          # the welds are its only constraints
        world.rules.switch_constraints = False
    world.reset()
    return world


@pytest.mark.parametrize("setting", ["sleeping", "constraints off while no weld is on", "speed flags"])
def test_the_speed_settings_change_no_bit(worlds, searched, setting, tmp_path):
    # each setting may change only the cost of a step: the same episodes with it undone
    # must give the same bits. Sleeping (body sleep="init", flag sleep): the sticks and the
    # ball's dofs are skipped until a grasp wakes them; a free stick has exactly zero
    # velocity (the rules zero it on release). The constraint stage is off while no weld
    # is on (nothing else can constrain this model). The MJCF disables dampers, Euler
    # damping, refsafe and sensors, of which it has none or does not use
    import mujoco
    mj = worlds[0]
    mj.reset()
    assert mj.data.ntree_awake == 1                  # only the arm is awake at rest
    assert mj.model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    M = np.concatenate([*searched, np.random.default_rng(4).uniform(-1, 1, (100, 12))])
    fast = mj.execute_batch(M)
    assert (moved_sticks(fast).any(axis=1)).sum() >= 100   # the grasps woke the sticks, welds on
    slow = world_without(setting, tmp_path)
    if setting == "sleeping":
        assert slow.data.ntree_awake == 4
    assert slow.execute_batch(M).tobytes() == fast.tobytes()


def test_quiet_steps_run_natively_with_the_bits_of_the_step_by_step_loop(twins, searched):
    # execute runs the control steps where no rule can act in mujoco.rollout calls;
    # run_episode (on_step: every step under the rules) calls mj_step once per step
    mj = twins[0]
    M = np.concatenate([searched[0][:40], searched[1][:40], np.random.default_rng(5).uniform(-1, 1, (40, 12))])
    fast = mj.execute_batch(M)
    assert (moved_sticks(fast).any(axis=1)).sum() >= 60
    stepwise = np.array([mj.run_episode(m)["outcome"] for m in M])
    assert stepwise.tobytes() == fast.tobytes()


def test_a_caught_ball_follows_its_stick_grasped_again_after_a_native_stretch():
    # catch the ball with stick 1, let go (the magnet weld stays on through the quiet
    # steps that follow, which run natively), grasp the stick again and carry it: the
    # ball goes with it, and the learner's path gives the bits of the step-by-step loop
    from test_kinematic_rules import CLOSED, OPEN, catch_trajectory
    cmd = catch_trajectory(0.05)
    q_hit = cmd[30, :3].copy()
    q_away = q_hit + np.array([0.15, -0.1, 0.1])
    cmd[32:38, 3], cmd[38:, 3], cmd[42:, :3] = OPEN, CLOSED, q_away
    mj = envs.load("planar_tools")
    rec = mj.run_commands(cmd)
    assert rec["caught_by"][30] == 0 and not rec["held"][32:38].any() and rec["held"][38:, 0].all()
    np.testing.assert_allclose(rec["ball"][-1], rec["magnets"][-1, 0], atol=1e-3)    # on the magnet ...
    assert np.linalg.norm(rec["ball"][-1] - rec["ball"][35]) > 0.1                 # ... carried off
    assert mj.execute_commands(cmd).tobytes() == rec["outcome"].tobytes()


def test_a_stick_sleeps_only_while_free_and_wakes_at_each_grasp():
    # grasp, hold still, move, release, rest, grasp again: the held stick stays awake even
    # when the arm is still (the weld keeps it), falls asleep three control steps after
    # its release and wakes at the next grasp; every position as with sleeping off
    import mujoco
    from test_kinematic_rules import CLOSED, HANDLE1, OPEN, offset_from, trajectory
    q_grasp = offset_from(HANDLE1, 0.05, q0=(0.5, 0.3, 0.2))
    q_after = q_grasp + np.array([0.1, -0.05, 0.1])
    cmd = trajectory([(0, q_grasp, OPEN), (5, q_grasp, CLOSED), (15, q_after, CLOSED), (20, q_after, OPEN),
                      (35, q_after, CLOSED), (40, q_grasp, CLOSED)])
    asleep_on, awake_off = envs.load("planar_tools"), envs.load("planar_tools")
    awake_off.model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    awake_off.reset()
    trees = []
    rec = asleep_on.run_commands(cmd, on_step=lambda t, m, d: trees.append(int(d.ntree_awake)))
    held = rec["held"][:, 0]
    assert held[5:20].all() and not held[20:35].any() and held[35:].all()
    assert trees[:5] == [1] * 5 and trees[5:23] == [2] * 18 and trees[23:35] == [1] * 12 and trees[35:] == [2] * 15
    other = awake_off.run_commands(cmd)
    assert rec["qpos"].tobytes() == other["qpos"].tobytes()
    assert rec["outcome"].tobytes() == other["outcome"].tobytes()
    assert np.abs(rec["magnets"][-1, 0, :2] - P.rest_magnet(0)).max() > 0.1      # the stick did move
