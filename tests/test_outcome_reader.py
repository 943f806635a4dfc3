"""One ``OutcomeReader`` writes the outcome of a MuJoCo world's episodes and of its
dm_control task's steps, with the world's rules class and box outcome."""
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.envs.layout import OutcomeLayout
from hacob_mj.envs.outcome_reader import OutcomeReader

WORLDS = ("planar_tools", "arm3d_tools")


@pytest.mark.parametrize("world", WORLDS)
def test_the_world_and_its_task_share_rules_class_and_box_outcome(world):
    episode_world, env = envs.load(world), envs.dm_env(world)
    rules = env.task.rules(env.physics)
    assert type(rules) is type(episode_world).rules_class and type(episode_world.rules) is type(rules)
    assert env.task._reader._box_outcome is type(episode_world).box_outcome


def test_a_changed_reader_changes_the_world_and_the_task_alike(monkeypatch):
    """Marking every hand_x sample and the distance in ``OutcomeReader`` shows in
    ``execute``, in the task's partial outcome at reset and in its last step's: neither
    writes an outcome of its own."""
    sample, finish = OutcomeReader.sample, OutcomeReader.finish

    def marked_sample(self, k, out):
        sample(self, k, out)
        out[self.layout.index("hand_x", k)] = 0.1 * (k + 1)

    def marked_finish(self, out):
        finish(self, out)
        out[:, self.layout.index("dist")] = 0.125

    monkeypatch.setattr(OutcomeReader, "sample", marked_sample)
    monkeypatch.setattr(OutcomeReader, "finish", marked_finish)
    for world in WORLDS:
        episode_world, env = envs.load(world), envs.dm_env(world)
        layout = episode_world.spec.layout
        marks = [layout.index("hand_x", k) for k in range(layout.n_samples)] + [layout.index("dist")]
        want = [0.1, 0.2, 0.1 * 3, 0.125]
        m = np.random.default_rng(2).uniform(-1, 1, episode_world.motor_dim)
        s = episode_world.execute(m)
        np.testing.assert_array_equal(s[marks], want)
        ts = env.reset()
        np.testing.assert_array_equal(ts.observation["outcome"][marks], want)
        assert ts.observation["box_distance"][0] == 0.125
        for command in episode_world.commands(m):
            ts = env.step(command)
        np.testing.assert_array_equal(ts.observation["outcome"], s)


def test_a_layout_it_cannot_read_is_refused():
    world = envs.load("planar_tools")
    layout = world.spec.layout

    def reader(**changes):
        fields = {"sample_steps": layout.sample_steps, "sampled": layout.sampled, "final": layout.final}
        return OutcomeReader(world.rules, OutcomeLayout(**{**fields, **changes}), world.box_outcome, "w")
    with pytest.raises(KeyError, match="'elbow_x'"):
        reader(sampled=layout.sampled + ("elbow_x",))
    with pytest.raises(ValueError, match="values box, dist, speed are no point's"):
        reader(final=layout.final + ("speed",))
    with pytest.raises(ValueError, match="values box are no point's"):
        reader(final=("ball_x", "ball_y", "box"))
    with pytest.raises(ValueError, match="ball_x"):
        reader(final=("ball_y", "box", "dist"))
    with pytest.raises(ValueError, match="it has no box_outcome"):
        OutcomeReader(world.rules, layout, None, "w")
    # a layout of points and gripper only needs no box outcome
    small = OutcomeLayout(sample_steps=(49,), sampled=("gripper", "stick2_y"), final=("ball_y", "hand_z"))
    out = np.full((1, small.dim), np.nan)
    r = OutcomeReader(world.rules, small, None, "w")
    r.now(out[0], 0)
    np.testing.assert_array_equal(out[0], [world.rules.gripper_state, world.rules.magnet(1)[1],
                                           world.rules.ball()[1], world.rules.hand()[2]])
