"""The Gymnasium environments (hacob_mj.gym): registration, Gymnasium's own checker,
the one-episode environment gives exactly the world's outcome, the steps environment
reproduces it through the dm_control task, seeding, goals, rewards, rendering, and the
core package staying free of Gymnasium."""
import subprocess
import sys
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import hacob_mj.gym  # noqa: E402,F401 (registers)
from hacob_mj import envs  # noqa: E402

IDS = list(hacob_mj.gym.ENVIRONMENTS)
EPISODE = {"planar_tools": "hacob_mj/PlanarTools-v0", "arm3d_tools": "hacob_mj/Arm3DTools-v0"}
STEPS = {"planar_tools": "hacob_mj/PlanarToolsSteps-v0", "arm3d_tools": "hacob_mj/Arm3DToolsSteps-v0"}


def test_registered_ids():
    assert IDS == ["hacob_mj/PlanarTools-v0", "hacob_mj/PlanarToolsSteps-v0",
                   "hacob_mj/PlanarToolsContact-v0", "hacob_mj/PlanarToolsContactSteps-v0",
                   "hacob_mj/Arm3DTools-v0", "hacob_mj/Arm3DToolsSteps-v0"]
    for env_id in IDS:
        assert env_id in gym.registry


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_env_checker_passes_without_a_warning(env_id):
    """check_env also makes the rgb_array variant through the spec and renders it."""
    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []
    env.close()


@pytest.mark.parametrize("world", ["planar_tools", "arm3d_tools"])
def test_one_episode_step_is_exactly_execute(world, motor_sets):
    """Observation and info hold world.execute(m), to the bit; achieved_goal is its slice;
    the episode ends after the one step."""
    reference = envs.load(world)
    spec = reference.spec
    for space in [*spec.spaces, "outcome"]:
        env = gym.make(EPISODE[world], goal_space=space)
        sl = spec.spaces[space].slice if space != "outcome" else slice(0, spec.sensory_dim)
        obs, info = env.reset(seed=0)
        for name, m in motor_sets(world).items():
            obs, info = env.reset()
            obs, reward, terminated, truncated, info = env.step(m)
            s = reference.execute(m)
            np.testing.assert_array_equal(obs["observation"], s, err_msg=name)
            np.testing.assert_array_equal(info["outcome"], s)
            np.testing.assert_array_equal(obs["achieved_goal"], s[sl])
            assert terminated is True and truncated is False
            assert reward == pytest.approx(-np.linalg.norm(s[sl] - obs["desired_goal"]), rel=1e-14)
        with pytest.raises(gym.error.ResetNeeded, match="reset"):
            env.unwrapped.step(m)


def test_one_episode_env_on_the_kinematic_world():
    env = gym.make("hacob_mj/PlanarTools-v0", world="planar_tools_kinematic")
    env.reset(seed=1)
    m = np.linspace(-1, 1, 12)
    obs = env.step(m)[0]
    np.testing.assert_array_equal(obs["observation"], envs.load("planar_tools_kinematic").execute(m))
    with pytest.raises(ValueError, match="no MuJoCo model to render"):
        gym.make("hacob_mj/PlanarTools-v0", world="planar_tools_kinematic", render_mode="rgb_array")


def test_reset_observation_is_the_motionless_episode():
    env = gym.make("hacob_mj/PlanarTools-v0", goal_space="hand")
    obs, info = env.reset(seed=0)
    still = envs.load("planar_tools").execute(np.zeros(12))
    np.testing.assert_array_equal(obs["observation"], still)
    np.testing.assert_array_equal(obs["achieved_goal"], still[0:9])


@pytest.mark.parametrize("world", ["planar_tools", "arm3d_tools"])
def test_steps_env_reproduces_the_episode(world, motor_sets):
    """50 steps of the DMP commands of m: terminated exactly at the 50th, the achieved goal
    then is world.execute(m) (goal space 'outcome'), each step's reward its distance to the
    goal, the observation the task's proprioception and positions, then the time."""
    reference = envs.load(world)
    env = gym.make(STEPS[world], goal_space="outcome")
    layout = env.unwrapped.layout
    n_joints = reference.spec.motor_dim // 3 - 1
    assert list(layout)[:2] == ["joint_angles", "joint_velocities"] and list(layout)[-1] == "time"
    assert layout["joint_angles"] == slice(0, n_joints)
    for name, m in motor_sets(world).items():
        commands = reference.commands(m)
        obs, info = env.reset(seed=3)
        assert obs["observation"][layout["time"]][0] == 0.0
        for t in range(50):
            obs, reward, terminated, truncated, info = env.step(commands[t])
            assert terminated is (t == 49) and truncated is False
            assert reward == pytest.approx(-np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"]), abs=1e-12)
            np.testing.assert_allclose(obs["observation"][layout["joint_angles"]], commands[t, :n_joints], atol=1e-4)
            assert obs["observation"][layout["time"]][0] == (t + 1) / 50
        np.testing.assert_array_equal(obs["achieved_goal"], reference.execute(m), err_msg=name)
        np.testing.assert_array_equal(info["outcome"], obs["achieved_goal"])
        with pytest.raises(gym.error.ResetNeeded):
            env.unwrapped.step(commands[0])


@pytest.mark.parametrize("env_id", ["hacob_mj/PlanarTools-v0", "hacob_mj/Arm3DToolsSteps-v0"])
def test_seeding_draws_the_goal(env_id):
    env = gym.make(env_id)
    goal_space = env.unwrapped.goal
    first = env.reset(seed=7)[0]["desired_goal"]
    again = env.reset(seed=7)[0]["desired_goal"]
    other = env.reset(seed=8)[0]["desired_goal"]
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    # the goals of successive resets are uniform within the goal space's bounds
    goals = np.array([env.reset()[0]["desired_goal"] for _ in range(300)])
    assert (goals >= goal_space.low).all() and (goals <= goal_space.high).all()
    span = goal_space.high - goal_space.low
    assert ((goals.max(axis=0) - goals.min(axis=0)) > 0.9 * span).all()


def test_goal_option_and_bad_options():
    env = gym.make("hacob_mj/PlanarTools-v0")             # goal space: the ball (object)
    obs, _ = env.reset(options={"goal": [0.5, -0.25]})
    np.testing.assert_array_equal(obs["desired_goal"], [0.5, -0.25])
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.reset(options={"goal": [0.5]})
    with pytest.raises(ValueError, match="finite"):
        env.reset(options={"goal": [0.5, np.nan]})
    with pytest.raises(ValueError, match="outside the bounds"):
        env.reset(options={"goal": [0.5, 3.0]})
    with pytest.raises(ValueError, match="unknown reset options.*'gaol'"):
        env.reset(options={"gaol": [0.5, 0.5]})
    with pytest.raises(ValueError, match="unknown goal space 'ball'.*object.*outcome"):
        gym.make("hacob_mj/PlanarTools-v0", goal_space="ball")
    with pytest.warns(UserWarning, match="not in the possible render_modes"), \
            pytest.raises(ValueError, match="render_mode must be None or one of"):
        gym.make("hacob_mj/PlanarTools-v0", render_mode="ansi")


def test_bad_actions_are_refused():
    env = gym.make("hacob_mj/PlanarTools-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.unwrapped.step(np.zeros(11))
    with pytest.raises(ValueError, match="finite"):
        env.unwrapped.step(np.full(12, np.nan))
    steps = gym.make("hacob_mj/PlanarToolsSteps-v0")
    steps.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        steps.unwrapped.step(np.array([0.0, np.inf, 0.0, 0.0]))


def test_compute_reward_is_vectorised():
    env = gym.make("hacob_mj/PlanarTools-v0", goal_space="stick1").unwrapped
    rng = np.random.default_rng(0)
    achieved, desired = rng.uniform(-1, 1, (64, 6)), rng.uniform(-1, 1, (64, 6))
    rewards = env.compute_reward(achieved, desired, [{}] * 64)
    assert rewards.shape == (64,)
    np.testing.assert_allclose(rewards, [-np.linalg.norm(a - d) for a, d in zip(achieved, desired)], rtol=1e-15)
    np.testing.assert_array_equal(env.compute_reward(achieved, achieved, None), 0.0)   # relabelled: reached
    assert env.compute_reward(achieved[:4].reshape(2, 2, 6), desired[:4].reshape(2, 2, 6), {}).shape == (2, 2)
    with pytest.raises(ValueError, match="6 values on the last axis"):
        env.compute_reward(achieved[:, :5], desired[:, :5], {})


@pytest.mark.parametrize("world", ["planar_tools", "arm3d_tools"])
def test_rgb_array_frames(world, motor_sets):
    """Off-screen frames of the size asked: the rest scene after reset, the episode's end
    after the step (the arm moved: pixels change), the rest scene again after a reset; the
    steps environment draws its physics as it goes."""
    env = gym.make(EPISODE[world], render_mode="rgb_array", width=96, height=64)
    env.reset(seed=0)
    rest = env.render()
    assert rest.shape == (64, 96, 3) and rest.dtype == np.uint8 and rest.std() > 0
    env.step(motor_sets(world)["stick"])
    moved = env.render()
    assert np.abs(moved.astype(int) - rest).sum(axis=2).astype(bool).mean() > 0.005
    env.reset()
    np.testing.assert_array_equal(env.render(), rest)
    env.close()
    env.close()                                              # closing twice is allowed
    steps = gym.make(STEPS[world], render_mode="rgb_array", width=96, height=64)
    steps.reset(seed=0)
    np.testing.assert_array_equal(steps.render(), rest)
    commands = envs.load(world).commands(motor_sets(world)["stick"])
    for t in range(50):
        steps.step(commands[t])
    np.testing.assert_array_equal(steps.render(), moved)     # same physics, same picture
    steps.close()


def test_list_shows_the_rl_environments(capsys):
    from hacob_mj.cli import main
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "dm_control tasks" in out and "Gymnasium environments" in out
    for name in [*IDS, "hacob_mj.envs.dm_env"]:
        assert name in out
    names = envs.dm_env_names()
    listed = out.split("dm_control tasks")[1].splitlines()[1:1 + len(names)]
    assert [line.split()[0] for line in listed] == names


def test_core_package_needs_no_gymnasium():
    """Importing hacob_mj, its worlds and dm_control tasks loads no Gymnasium; without
    Gymnasium, hacob_mj.gym says which extra to install and `hacob-mj list` says it too."""
    code = (
        "import sys\n"
        "import hacob_mj, hacob_mj.envs as e\n"
        "e.dm_env('planar_tools').reset(); e.load('planar_tools')\n"
        "assert 'gymnasium' not in sys.modules, 'gymnasium was imported'\n"
        "sys.modules['gymnasium'] = None\n"
        "try:\n"
        "    import hacob_mj.gym\n"
        "except ImportError as err:\n"
        "    print('ERR', err)\n"
        "from hacob_mj.cli import main\n"
        "main(['list'])\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "ERR hacob_mj.gym needs Gymnasium, an optional extra: pip install 'hacob-mj[gym]'" in done.stdout
    assert "(not installed)" in done.stdout and "pip install 'hacob-mj[gym]'" in done.stdout


def test_out_of_range_actions_are_clipped_and_said_to_be():
    """An action outside [-1, 1] is clipped into it, as the world clips motor parameters
    and the dm_control task its commands; ``info`` says so."""
    env = gym.make("hacob_mj/PlanarTools-v0", world="planar_tools_kinematic").unwrapped
    m = np.linspace(-0.9, 0.9, 12)
    env.reset(seed=0)
    inside, _, _, _, info = env.step(m)
    assert info["action_clipped"] is False
    wild = m.copy()
    wild[[0, 5]] = [5.0, -7.0]
    edge = m.copy()
    edge[[0, 5]] = [1.0, -1.0]
    env.reset(seed=0)
    out, _, _, _, info = env.step(wild)
    assert info["action_clipped"] is True
    env.reset(seed=0)
    np.testing.assert_array_equal(out["observation"], env.step(edge)[0]["observation"])
    steps = gym.make("hacob_mj/PlanarToolsSteps-v0").unwrapped
    steps.reset(seed=0)
    far, _, _, _, info = steps.step(np.array([7.0, -5.0, 0.5, 3.0]))
    assert info["action_clipped"] is True
    steps.reset(seed=0)
    near, _, _, _, info = steps.step(np.array([1.0, -1.0, 0.5, 1.0]))
    assert info["action_clipped"] is False
    np.testing.assert_array_equal(far["observation"], near["observation"])


def test_the_dm_control_task_clips_its_commands():
    from hacob_mj.envs import dm_env
    a, b = dm_env("planar_tools"), dm_env("planar_tools")
    a.reset(), b.reset()
    for _ in range(3):
        ta, tb = a.step(np.array([7.0, -5.0, 0.5, 3.0])), b.step(np.array([1.0, -1.0, 0.5, 1.0]))
    for name in ta.observation:
        np.testing.assert_array_equal(ta.observation[name], tb.observation[name])
