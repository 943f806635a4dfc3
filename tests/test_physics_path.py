"""The MuJoCo world's outcomes come from its physics, not from a kinematic shortcut.

Three checks on the real episode path (``execute``): with the servos' gains zeroed the
hand never leaves its rest pose; the welds are switched on in ``data.eq_active`` at the
steps where the rules of docs/model.md#the-world fire (as the kinematic model finds them); and nothing but
``mj_step`` ever changes the arm's joint positions. The world runs stretches of control
steps in ``mujoco.rollout`` calls; here a stand-in runs the same steps as one recorded
``mj_step`` call each (tests/test_fidelity.py checks that the native calls give the same
bits).
"""
import mujoco
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.bench.world import search_episodes
from hacob_mj.envs import planar_spec as P
from hacob_mj.envs.planar_mujoco import MujocoPlanarWorld

L = P.LAYOUT


@pytest.fixture(scope="module")
def kinematic():
    return envs.load("planar_tools_kinematic")


@pytest.fixture(scope="module")
def ball_episodes(kinematic):
    """Motor parameters whose kinematic episode grasps a stick, then catches the ball."""
    _, obj = search_episodes(kinematic, 0, 12, seed=7)
    return obj


def test_zero_gains_leave_the_hand_at_rest():
    M = np.random.default_rng(0).uniform(-1, 1, (30, 12))
    moving = MujocoPlanarWorld().execute_batch(M)
    still = MujocoPlanarWorld()
    still.model.actuator_gainprm[:] = 0.0
    still.model.actuator_biasprm[:] = 0.0
    S = still.execute_batch(M)
    rest = MujocoPlanarWorld().execute(np.zeros(12))
    hand = L.span("hand_x", "hand_y")
    assert np.abs(moving[:, hand] - rest[hand]).max() > 0.5        # these commands move the arm ...
    np.testing.assert_array_equal(S[:, hand], np.broadcast_to(rest[hand], S[:, hand].shape))  # ... not without gains
    np.testing.assert_array_equal(S[:, L.span("stick1_x", "dist")],
                                  np.broadcast_to(rest[L.span("stick1_x", "dist")], (len(M), 16)))
    np.testing.assert_array_equal(S[:, L.span("gripper")], moving[:, L.span("gripper")])  # the commands did come


class StepRecorder:
    """Wraps ``mujoco.mj_step``: the state each physics call of one world starts from and
    ends with."""

    def __init__(self, world):
        self.world, self.calls, self._step = world, [], mujoco.mj_step

    def __call__(self, model, data, nstep=1):
        if model is not self.world.model:
            return self._step(model, data, nstep)
        rules = self.world.rules
        before = {"qpos": data.qpos.copy(), "eq_active": data.eq_active.copy(),
                  "held": list(rules.held), "caught_by": rules.caught_by}
        self._step(model, data, nstep)
        self.calls.append((before, data.qpos.copy()))


class SteppedRollout:
    """Stands in for the world's ``mujoco.rollout``: the same control steps from the same
    state, one ``mujoco.mj_step(substeps)`` call each (which the StepRecorder sees)."""

    def __init__(self, world):
        self.world, self.rollout_ = world, self

    def rollout(self, models, datas, nstep, control_spec, state0, warmstart0, control, state, sensordata, chunk):
        (model,), (data,), nsub = models, datas, self.world.substeps
        mujoco.mj_setState(model, data, state0[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
        for s in range(0, nstep, nsub):
            mujoco.mj_setState(model, data, control[0, s], control_spec)    # commands and welds
            mujoco.mj_step(model, data, nsub)


def joint_qpos(model, root: str) -> list[int]:
    """qpos addresses of the joints of body ``root`` and of its descendants."""
    bodies = {mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, root)}
    for b in range(1, model.nbody):          # MuJoCo lists a parent before its children
        if int(model.body_parentid[b]) in bodies:
            bodies.add(b)
    return sorted(int(model.jnt_qposadr[j]) for j in range(model.njnt) if model.jnt_bodyid[j] in bodies)


def kinematic_events(kinematic, world, m):
    """(first grasp step of each stick or None, step the ball is caught or None), from the
    kinematic model's per-step magnets: a stick's magnet first leaves its rest position at
    the step it is grasped; the ball, at rest until then, is caught at the first step a
    magnet comes within the magnet radius of it."""
    rec = kinematic.simulate_trajectory(world.commands(m)[None])
    mags = rec["magnets"][0]                                        # (50, 2, 2)
    rest = np.array([P.rest_magnet(i) for i in range(2)])
    moved = np.abs(mags - rest).max(axis=2) > 1e-12                 # (50, 2)
    grasp = [int(np.argmax(moved[:, i])) if moved[:, i].any() else None for i in range(2)]
    dist = np.linalg.norm(mags - np.array(P.BALL_REST), axis=2)
    near = (dist <= P.MAGNET_RADIUS).any(axis=1)
    caught = int(np.argmax(near)) if near.any() else None
    # a catch the magnet makes by less than the physics' tracking error (about 1e-4 on a
    # stick's magnet, tests/test_fidelity.py) can fall either way in MuJoCo: not a weld event
    # this test can time, so such an episode counts as having no catch to check
    if caught is not None and P.MAGNET_RADIUS - dist[caught].min() < 1e-3:
        return grasp, 49
    return grasp, caught


def test_welds_switch_on_at_the_rule_steps_and_the_arm_moves_only_by_physics(monkeypatch, kinematic, ball_episodes):
    world = MujocoPlanarWorld()
    rules, model = world.rules, world.model
    arm = joint_qpos(model, "segment1")
    assert len(arm) == 5                                            # 3 joints and 2 fingers
    others = [i for i in range(model.nq) if i not in arm]
    recorder = StepRecorder(world)
    monkeypatch.setattr(mujoco, "mj_step", recorder)
    monkeypatch.setattr(world, "_rollout", SteppedRollout(world))
    checked, sticks_used = 0, set()
    for m in ball_episodes:
        grasp, caught = kinematic_events(kinematic, world, m)
        if caught is None or caught >= 49 or any(g is not None and g >= 49 for g in grasp):
            continue          # an event at the last step shows in no later physics call
        recorder.calls.clear()
        world.execute(m)
        calls = recorder.calls
        assert len(calls) == 50                                     # one mj_step call per control step
        active = np.array([before["eq_active"] for before, _ in calls])   # (50, 4) at each call's start
        for i in range(2):
            # the state of the rules is the state of the welds, at every step
            np.testing.assert_array_equal(active[:, rules.grasp_weld[i]], [b["held"][i] for b, _ in calls])
            np.testing.assert_array_equal(active[:, rules.magnet_weld[i]], [b["caught_by"] == i for b, _ in calls])
            # a weld switched on at step t is in the physics from step t + 1
            on = active[:, rules.grasp_weld[i]]
            first_on = int(np.argmax(on)) if on.any() else None
            assert first_on == (None if grasp[i] is None else grasp[i] + 1), (i, grasp, first_on)
        ball_on = active[:, rules.magnet_weld].any(axis=1)
        assert int(np.argmax(ball_on)) == caught + 1
        # between physics calls, the arm's qpos is never written: each call starts where
        # the last one ended (the first from the model's rest pose); the rules move only
        # the sticks and the ball, and only on the steps they grasp or catch
        np.testing.assert_array_equal(calls[0][0]["qpos"], model.qpos0)
        writes = []
        for t in range(1, 50):
            before, after_previous = calls[t][0]["qpos"], calls[t - 1][1]
            np.testing.assert_array_equal(before[arm], after_previous[arm])
            if not np.array_equal(before[others], after_previous[others]):
                writes.append(t)
        switched = [t for t in range(1, 50) if (active[t] > active[t - 1]).any()]
        assert writes == switched
        checked += 1
        sticks_used.update(i for i in range(2) if grasp[i] is not None)
    assert checked >= 8 and sticks_used == {0, 1}
