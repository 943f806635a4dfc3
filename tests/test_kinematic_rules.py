"""Every rule of docs/model.md#the-world on the kinematic model, with hand-built trajectories."""
import numpy as np
import pytest
from scipy.optimize import least_squares

from hacob_mj import dmp, envs
from hacob_mj.analysis.behaviour import OBJECT, STICK, behaviour
from hacob_mj.envs import kinematic as K
from hacob_mj.envs import planar_spec as P

import kinematic_reference as REF

WORLD = envs.load("planar_tools_kinematic")
OPEN, CLOSED = 0.5, -0.5


def solve_arm(target, stick_length=None, q0=(0.3, 0.3, 0.3)):
    """Joint commands putting the hand (or, with stick_length, the magnet of a stick held
    in the hand) at ``target``."""
    def residual(q):
        hand, angle = K.arm_kinematics(np.asarray(q)[None])
        point = hand[0]
        if stick_length is not None:
            point = point + stick_length * np.array([np.cos(np.pi * angle[0]), np.sin(np.pi * angle[0])])
        return point - np.asarray(target)

    sol = least_squares(residual, np.asarray(q0, dtype=float), bounds=(-1, 1),
                        xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.abs(sol.fun).max() < 1e-8, "target out of reach"
    return sol.x


def trajectory(segments):
    """segments: list of (first step, joint commands (3,), gripper command); each holds
    until the next segment starts."""
    traj = np.zeros((50, 4))
    for i, (start, q, g) in enumerate(segments):
        stop = segments[i + 1][0] if i + 1 < len(segments) else 50
        traj[start:stop, :3] = q
        traj[start:stop, 3] = g
    return traj


def run(traj, geo=K.GEOMETRY):
    rec = K.run_rules(np.clip(traj, -1.0, 1.0)[None], geo)
    return rec, np.clip(rec["outcome"][0], P.SENSORY_LOW, P.SENSORY_HIGH)


HANDLE1 = np.array([-0.75, 0.25])
HANDLE2 = np.array([0.75, 0.25])
REST_MAGNET1 = np.array(P.rest_magnet(0))


def offset_from(point, distance, q0=(0.3, 0.3, 0.3)):
    """Joint commands putting the hand ``distance`` away from ``point`` (towards the base)."""
    direction = -point / np.linalg.norm(point)
    return solve_arm(point + distance * direction, q0=q0)


def grasp_then_move(handle, distance, q_after, g_close=CLOSED, close_step=10):
    q_grasp = offset_from(handle, distance, q0=(0.5, 0.3, 0.2) if handle[0] < 0 else (-0.5, -0.3, -0.2))
    return trajectory([(0, q_grasp, OPEN), (close_step, q_grasp, g_close), (20, q_after, g_close)])


def test_rest_outcome():
    s = WORLD.execute(np.zeros(12))
    expected = np.concatenate([
        [0, 0, 0], [1, 1, 1], [1, 1, 1],                         # hand straight up, open
        [REST_MAGNET1[0]] * 3, [REST_MAGNET1[1]] * 3,
        [P.rest_magnet(1)[0]] * 3, [P.rest_magnet(1)[1]] * 3,
        [0.0, 1.2], [0], [0.2],                                  # ball, no box, 0.2 to box 3
    ])
    np.testing.assert_allclose(s, expected, atol=1e-12)


@pytest.mark.parametrize("distance,grasped", [(0.0, True), (0.19, True), (0.21, False), (0.4, False)])
def test_grasp_only_within_radius(distance, grasped):
    q_after = np.array([0.2, -0.2, 0.1])
    rec, s = run(grasp_then_move(HANDLE1, distance, q_after))
    moved = not np.allclose(rec["magnets"][0, -1, 0], REST_MAGNET1)
    assert moved == grasped
    assert np.allclose(rec["magnets"][0, :, 1], P.rest_magnet(1))  # the other stick never moves


def test_no_grasp_without_an_open_to_closed_switch():
    q = offset_from(HANDLE1, 0.0, q0=(0.5, 0.3, 0.2))
    # closed from the very first step: the state goes 0 -> -1, never +1 -> -1
    traj = trajectory([(0, q, CLOSED), (20, np.array([0.2, -0.2, 0.1]), CLOSED)])
    rec, _ = run(traj)
    assert np.allclose(rec["magnets"][0, :, 0], REST_MAGNET1)
    # open at the handle and staying open: no grasp either
    rec, _ = run(trajectory([(0, q, OPEN), (20, np.array([0.2, -0.2, 0.1]), OPEN)]))
    assert np.allclose(rec["magnets"][0, :, 0], REST_MAGNET1)


def test_grasped_stick_follows_hand_position_and_angle():
    q_after = np.array([0.2, -0.2, 0.1])
    rec, _ = run(grasp_then_move(HANDLE1, 0.1, q_after))
    hand, angle = K.arm_kinematics(q_after[None])
    expected = hand[0] + 0.6 * np.array([np.cos(np.pi * angle[0]), np.sin(np.pi * angle[0])])
    np.testing.assert_allclose(rec["magnets"][0, 30, 0], expected, atol=1e-12)
    # at the grasp step the handle jumps to the hand and the stick to the hand angle
    hand10, angle10 = K.arm_kinematics(offset_from(HANDLE1, 0.1, q0=(0.5, 0.3, 0.2))[None])
    np.testing.assert_allclose(
        rec["magnets"][0, 10, 0],
        hand10[0] + 0.6 * np.array([np.cos(np.pi * angle10[0]), np.sin(np.pi * angle10[0])]), atol=1e-12)
    np.testing.assert_allclose(rec["magnets"][0, 9, 0], REST_MAGNET1)


def test_release_on_opening_leaves_stick_where_it_was():
    q_grasp = offset_from(HANDLE1, 0.0, q0=(0.5, 0.3, 0.2))
    q_carry = np.array([0.2, -0.2, 0.1])
    q_away = np.array([-0.3, 0.4, -0.2])
    traj = trajectory([(0, q_grasp, OPEN), (10, q_grasp, CLOSED), (20, q_carry, CLOSED),
                       (30, q_away, OPEN)])
    rec, s = run(traj)
    carried = rec["magnets"][0, 29, 0]
    assert not np.allclose(carried, REST_MAGNET1)
    for t in range(30, 50):  # released at step 30: stays at its step-29 pose
        np.testing.assert_allclose(rec["magnets"][0, t, 0], carried)
    # re-closing far from the released handle does not grasp it again
    traj2 = trajectory([(0, q_grasp, OPEN), (10, q_grasp, CLOSED), (20, q_carry, CLOSED),
                        (30, q_away, OPEN), (40, q_away, CLOSED)])
    rec2, _ = run(traj2)
    np.testing.assert_allclose(rec2["magnets"][0, 49, 0], carried)


def catch_trajectory(offset, release_at=None, length=0.6, handle=HANDLE1):
    """Grasp a stick, then jump so that its magnet lands ``offset`` below the ball."""
    q_grasp = offset_from(handle, 0.0, q0=(0.5, 0.3, 0.2))
    q_hit = solve_arm(np.array(P.BALL_REST) - np.array([0.0, offset]), stick_length=length,
                      q0=(0.3, 0.2, -0.5))
    segs = [(0, q_grasp, OPEN), (10, q_grasp, CLOSED), (25, q_hit, CLOSED)]
    if release_at is not None:
        q_away = q_hit + np.array([0.15, -0.1, 0.1])
        segs += [(release_at, q_hit, OPEN), (release_at + 5, q_away, OPEN)]
    return trajectory(segs)


@pytest.mark.parametrize("offset,caught", [(0.05, True), (0.099, True), (0.101, False), (0.2, False)])
def test_ball_caught_within_magnet_radius(offset, caught):
    rec, s = run(catch_trajectory(offset))
    ball_moved = not np.allclose(rec["ball"][0], P.BALL_REST)
    assert ball_moved == caught
    if caught:  # the ball jumped onto the magnet
        np.testing.assert_allclose(rec["ball"][0], rec["magnets"][0, -1, 0], atol=1e-12)


def test_ball_stays_on_magnet_after_release():
    rec, s = run(catch_trajectory(0.05, release_at=35))
    magnet_final = rec["magnets"][0, -1, 0]
    np.testing.assert_allclose(rec["magnets"][0, 34, 0], magnet_final)  # stick released at 35
    np.testing.assert_allclose(rec["ball"][0], magnet_final, atol=1e-12)
    hand_final = rec["hand"][0, -1]
    assert np.linalg.norm(hand_final - rec["hand"][0, 34]) > 0.05  # the arm kept moving


def test_stick_1_is_checked_before_stick_2(monkeypatch):
    # Two sticks side by side with nearly equal lengths, grasped together: both magnets
    # reach the ball at the same step; stick 1 must win.
    monkeypatch.setattr(P, "STICKS", ((0.6, -0.75, 0.25, 0.75), (0.62, -0.72, 0.25, 0.75)))
    rec, _ = run(catch_trajectory(0.0, length=0.61, handle=np.array([-0.735, 0.25])), K.geometry())
    mags = rec["magnets"][0, -1]
    assert np.linalg.norm(mags[0] - mags[1]) > 0.01
    assert np.linalg.norm(mags[1] - np.array(P.BALL_REST)) <= 0.1  # stick 2 was close enough too
    np.testing.assert_allclose(rec["ball"][0], mags[0], atol=1e-12)


def test_box_numbering_and_distance_clip():
    box, dist = P.box_outcome(P.BOX_CENTRES)
    np.testing.assert_array_equal(box, np.arange(1, 11))
    np.testing.assert_allclose(dist, 0.0)
    box, dist = P.box_outcome(np.array([[0.0, 1.2], [1.9, 1.9], [-1.35, 0.05]]))
    np.testing.assert_array_equal(box, [0, 0, 1])
    np.testing.assert_allclose(dist, [0.2, 0.3, np.hypot(0.05, 0.05)])


def test_sensory_values_are_clipped_to_bounds():
    # carry stick 1 pointing down: its magnet goes below y = 0 and is clipped to 0
    q_grasp = offset_from(HANDLE1, 0.0, q0=(0.5, 0.3, 0.2))
    q_down = solve_arm(np.array([-0.5, 0.3]), q0=(0.6, 0.5, 0.3))
    traj = trajectory([(0, q_grasp, OPEN), (10, q_grasp, CLOSED), (20, q_down, CLOSED)])
    traj[20:, 2] = traj[20, 2]  # keep the pose; check the magnet really is below 0
    rec, s = run(traj)
    raw_y = rec["magnets"][0, -1, 0, 1]
    if raw_y >= 0:  # make it point down by turning the last joint
        traj[20:, 2] = traj[20, 2] + 0.6
        rec, s = run(traj)
        raw_y = rec["magnets"][0, -1, 0, 1]
    assert raw_y < 0
    assert s[14] == 0.0 and s.min() >= P.SENSORY_LOW.min()
    assert np.all(s >= P.SENSORY_LOW) and np.all(s <= P.SENSORY_HIGH)


def test_gripper_state_and_sampling_steps():
    traj = np.zeros((50, 4))
    traj[:, 3] = np.where(np.arange(50) < 32, 0.3, -0.3)  # open until step 31, then closed
    _, s = run(traj)
    np.testing.assert_array_equal(s[6:9], [1, -1, -1])   # samples at steps 15, 32, 49
    traj[:, 0] = np.linspace(0, 0.5, 50)
    _, s = run(traj)
    hand, _ = K.arm_kinematics(traj[[15, 32, 49], :3])
    np.testing.assert_allclose(s[0:3], hand[:, 0])
    np.testing.assert_allclose(s[3:6], hand[:, 1])


# Random motor babbling on this world (the forestier2017 DMP), measured on 1 000 000 episodes
# (uniform m, seed 2024, in 20 batches of 50 000): 'stick' in 0.8762 %, 'object' in 0.0353 %
# (docs/authors-data.md: the authors' 0.857 % and 0.046 %). A change of the rules or of the
# DMPs moves these rates.
RANDOM_RATES = {"stick": (8762, 1_000_000), "object": (353, 1_000_000)}


def test_batch_equals_single():
    M = np.random.default_rng(3).uniform(-1, 1, (2000, 12))
    S = WORLD.execute_batch(M)
    for i in np.random.default_rng(4).choice(2000, 20, replace=False):
        np.testing.assert_array_equal(S[i], WORLD.execute(M[i]))


def test_compiled_rules_are_the_vectorised_numpy_rules_bit_for_bit():
    # the library's one implementation of the rules (compiled, one episode at a time) must
    # give the bytes of their vectorised numpy restatement (tests/kinematic_reference.py,
    # the code every committed trial ran): per-step records and outcomes, on random
    # episodes, those of them that move a stick, and scripted grasps, catches and releases
    # (first closing near a handle at step 10, a second stick, the ball caught then
    # released), with and without the commands' clip; through run_rules (the batch) and
    # through execute (the learner's one episode per call)
    rng = np.random.default_rng(11)
    traj = dmp.rollout(rng.uniform(-1, 1, (6000, 12)))
    scripted = [grasp_then_move(HANDLE1, 0.1, np.array([0.2, -0.2, 0.1])),
                grasp_then_move(HANDLE2, 0.15, np.array([-0.2, 0.2, 0.1]), close_step=3),
                catch_trajectory(0.05), catch_trajectory(0.05, release_at=35),
                catch_trajectory(0.05, handle=HANDLE2, length=P.STICKS[1][0]), catch_trajectory(0.2)]
    # the scripted joint commands reach past [-1, 1] nowhere; scaled, the clip is exercised
    traj = np.concatenate([traj, np.array(scripted), 1.6 * np.array(scripted)])
    for clip in (True, False):
        t = np.clip(traj, -1.0, 1.0) if clip else traj
        ref = REF.simulate(t)
        expected = REF.outcome(ref["hand"], ref["gripper"], ref["magnets"], ref["ball"])
        rec = K.run_rules(t)
        for key in ("hand", "gripper", "magnets", "ball"):
            assert rec[key].tobytes() == ref[key].tobytes(), key
        assert rec["outcome"].tobytes() == expected.tobytes()
        moved = (expected[:, 9:] != expected[0, 9:]).any(axis=1)
        assert moved.sum() >= 40 and (expected[:, P.LAYOUT.index("ball_x")] != P.BALL_REST[0]).sum() >= 4
    # execute: the world's DMP, clip and bounds, then the same rules
    M = rng.uniform(-1.2, 1.2, (3000, 12))
    for world in (WORLD, envs.load("planar_tools_kinematic_unclipped")):
        t = dmp.commands(np.clip(M, -1, 1), clip=world.clip_commands)
        ref = REF.simulate(t)
        expected = np.clip(REF.outcome(ref["hand"], ref["gripper"], ref["magnets"], ref["ball"]),
                           P.SENSORY_LOW, P.SENSORY_HIGH)
        assert np.array([world.execute(m) for m in M]).tobytes() == expected.tobytes()
        assert world.execute_batch(M).tobytes() == expected.tobytes()


def test_random_babbling_rates_are_the_measured_ones():
    """Within 4 standard errors of the difference between this sample and the measured one."""
    n, rng = 100_000, np.random.default_rng(3)
    codes = np.concatenate([behaviour(WORLD.execute_batch(rng.uniform(-1, 1, (25_000, 12))), WORLD.spec.behaviour)
                            for _ in range(n // 25_000)])
    for name, code in (("stick", STICK), ("object", OBJECT)):
        k, n0 = RANDOM_RATES[name]
        p = k / n0
        tolerance = 4 * np.sqrt(p * (1 - p) * (1 / n + 1 / n0))
        assert abs(np.mean(codes == code) - p) <= tolerance, (name, np.mean(codes == code), p, tolerance)


@pytest.mark.parametrize("bad,match", [
    (np.zeros(11), "shape"), (np.zeros((3, 12)), "shape"), (np.full(12, np.nan), "finite"),
])
def test_execute_rejects_bad_input(bad, match):
    with pytest.raises(ValueError, match=match):
        WORLD.execute(bad)


def test_unknown_world_lists_known_ones():
    with pytest.raises(KeyError, match="planar_tools_kinematic"):
        envs.load("nope")


def test_unclipped_variant_differs_only_where_commands_leave_the_range():
    from hacob_mj import dmp
    clipped, raw = WORLD, envs.load("planar_tools_kinematic_unclipped")
    assert raw.name == "planar_tools_kinematic_unclipped" and not raw.clip_commands
    M = np.random.default_rng(7).uniform(-1, 1, (3000, 12))
    inside = (np.abs(dmp.rollout(M)) <= 1.0).all(axis=(1, 2))
    assert 0 < inside.sum() < len(M)
    S, R = clipped.execute_batch(M), raw.execute_batch(M)
    np.testing.assert_array_equal(S[inside], R[inside])
    # (some leave the range only in the gripper command or between the sampled steps)
    assert (np.abs(S[~inside] - R[~inside]).max(axis=1) > 1e-6).mean() > 0.5
    rec = K.run_rules(dmp.rollout(M[~inside][:5]))
    np.testing.assert_allclose(R[~inside][:5], np.clip(rec["outcome"], P.SENSORY_LOW, P.SENSORY_HIGH))


def test_box_outcome_of_one_ball_is_the_batch_answer_bit_for_bit():
    # one ball takes a scalar path (the learner's one episode per call): the same bits as
    # the vectorised rule, on random positions and on box edges, corners and centres
    rng = np.random.default_rng(0)
    edges = np.concatenate([P.BOXES[:, :2], P.BOXES[:, 2:], P.BOXES[:, [0, 3]], P.BOX_CENTRES,
                            P.BOX_CENTRES + 0.3, np.nextafter(P.BOXES[:, :2], -3.0)])
    balls = np.concatenate([rng.uniform(-2.0, 2.0, (3000, 2)), edges])
    box, dist = P.box_outcome(balls)
    assert 0 < (box > 0).sum() < len(balls)
    one = [P.box_outcome(b[None]) for b in balls]
    assert np.array([b[0] for b, _ in one]).tobytes() == box.tobytes()
    assert np.array([d[0] for _, d in one]).tobytes() == dist.tobytes()


def test_arm_and_grasp_arithmetic_are_the_plain_numpy_definitions_bit_for_bit():
    # the world computes the hand as explicit sums and the grasp distance as sqrt(dx^2 +
    # dy^2) (cheaper on one episode); these are the definitions it must equal exactly:
    # numpy's sum over the three segments and its norm, on joint commands spread
    # everywhere (a different order of the additions changes the last bit of ~1 in 10)
    q = np.random.default_rng(5).uniform(-1.0, 1.0, (200_000, 3))
    hand, angle = K.arm_kinematics(q)
    rad = np.pi * (0.5 + np.cumsum(q, axis=-1))
    lengths = np.asarray(P.SEGMENTS)
    plain = np.stack([(lengths * np.cos(rad)).sum(-1), (lengths * np.sin(rad)).sum(-1)], -1)
    assert hand.tobytes() == plain.tobytes()
    assert angle.tobytes() == K.wrap(0.5 + np.cumsum(q, axis=-1)[:, -1]).tobytes()
    d = hand[:, None, :] - REF.REST_HANDLE
    assert np.array_equal(np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]), np.linalg.norm(d, axis=2))
