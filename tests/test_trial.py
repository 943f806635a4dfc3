"""run_trial and ``hacob-mj trial``: the file, determinism, every condition on both worlds."""
import json

import numpy as np
import pytest

import hacob_mj
from hacob_mj import envs
from hacob_mj.agent.conditions import CONDITIONS, make_condition
from hacob_mj.cli import main as cli
from hacob_mj import trial_log as L
from hacob_mj.run_folder import timing_path

KIN = "planar_tools_kinematic"


def test_file_contents_and_no_wall_time_inside(tmp_path):
    trial = hacob_mj.run_trial(KIN, "H-P-AMB", 200, 7)
    path = trial.save(tmp_path / "t.npz")
    log = L.load(path)
    assert log.n == 300 and log.m.shape == (300, 12) and log.s.shape == (300, 25)
    assert log.m.dtype == np.float32 and log.interests.shape == (300, 6)
    assert (log.babbling_module[:100] == -1).all() and set(log.babbling_module[100:]) <= set(range(1, 7))
    assert (log.interests[:100] == 0).all()
    meta = log.meta
    assert {k: meta[k] for k in ("env", "condition", "seed", "iterations", "bootstrap")} == \
        {"env": KIN, "condition": "H-P-AMB", "seed": 7, "iterations": 200, "bootstrap": 100}
    assert meta["config"] == make_condition("H-P-AMB").as_dict()
    assert meta["version"] == hacob_mj.__version__ and meta["modules"] == [1, 2, 3, 4, 5, 6]
    assert not any("time" in key for key in meta)
    timing = json.loads(timing_path(path).read_text())
    assert timing["wall_time_s"] == pytest.approx(trial.wall_time_s)
    # the log replays: what was executed gave what was seen
    world = envs.load(KIN)
    assert np.allclose(world.execute_batch(log.m.astype(float)), log.s, atol=1e-5)


def test_tool_events_and_interest_columns():
    log = hacob_mj.run_trial(KIN, "H-P-AMB", 400, 1).log
    four = np.flatnonzero(log.babbling_module == 4)
    assert np.array_equal(log.tool_iteration, four) and len(four) > 10
    assert set(log.tool_choice) <= {3, 6} and log.tool_goal.shape == (len(four), 2)
    for t, goal in zip(log.tool_iteration, log.tool_goal):
        # module 4 asks for an object position it has seen (its stored input)
        assert (log.s[:t, 21:23] == goal).all(1).any()
    # only the babbling module's interest moves
    change = np.diff(log.interests[99:], axis=0) != 0
    bab = log.babbling_module[100:]
    assert all(set(np.flatnonzero(row) + 1) <= {b} for row, b in zip(change, bab))


def test_same_inputs_same_bytes_other_seed_differs(tmp_path):
    a = hacob_mj.run_trial(KIN, "H-P-AMB-CTC", 150, 3).save(tmp_path / "a.npz").read_bytes()
    b = hacob_mj.run_trial(KIN, "H-P-AMB-CTC", 150, 3).save(tmp_path / "b.npz").read_bytes()
    c = hacob_mj.run_trial(KIN, "H-P-AMB-CTC", 150, 4).log
    assert a == b
    assert not np.array_equal(L.load(tmp_path / "a.npz").m, c.m)


def test_overrides_and_condition_objects():
    base = make_condition("H-GR-AMB")
    t1 = hacob_mj.run_trial(KIN, base, 50, 0, overrides={"bootstrap": 20, "nn_tie_rule": "first"}).log
    t2 = hacob_mj.run_trial(KIN, "H-GR-AMB", 50, 0, overrides={"bootstrap": 20, "nn_tie_rule": "first"}).log
    assert t1.n == 70 and np.array_equal(t1.m, t2.m) and t1.meta == t2.meta
    assert t1.meta["config"]["nn_tie_rule"] == "first" and t1.meta["bootstrap"] == 20


def test_bad_arguments():
    with pytest.raises(ValueError, match="iterations"):
        hacob_mj.run_trial(KIN, "H-P-AMB", -1, 0)
    with pytest.raises(ValueError, match="seed"):
        hacob_mj.run_trial(KIN, "H-P-AMB", 1, 1.5)
    with pytest.raises(KeyError, match="known worlds"):
        hacob_mj.run_trial("nowhere", "H-P-AMB", 1, 0)
    with pytest.raises(KeyError, match="known conditions"):
        hacob_mj.run_trial(KIN, "H-XX", 1, 0)
    with pytest.raises(ValueError, match="condition"):
        hacob_mj.run_trial(KIN, 3, 1, 0)
    with pytest.raises(ValueError, match="unknown condition field"):
        hacob_mj.run_trial(KIN, "H-P-AMB", 1, 0, overrides={"eps": 0.2})


def test_progress_callback_and_bar(capsys):
    calls = []
    hacob_mj.run_trial(KIN, "F-RmB", 150, 0, progress=True, on_progress=lambda d, n: calls.append((d, n)))
    assert calls == [(100, 250), (200, 250), (250, 250)]
    assert "250/250" in capsys.readouterr().err


@pytest.mark.parametrize("env,iterations", [(KIN, 150), ("planar_tools", 60)])
@pytest.mark.parametrize("condition", list(CONDITIONS))
def test_every_condition_on_both_worlds(env, iterations, condition):
    log = hacob_mj.run_trial(env, condition, iterations, 2).log
    flat = condition.startswith("F-")
    assert log.n == 100 + iterations and log.interests.shape[1] == (1 if flat else 6)
    # the motor vector is logged as sent (it may leave [-1, 1]; the world clips it)
    assert np.isfinite(log.s).all() and np.isfinite(log.m).all()
    assert set(log.babbling_module[100:]) <= ({1} if flat else set(range(1, 7)))
    # a tool is chosen exactly when module 4 babbles (greedy babbling may never pick it in
    # 60 iterations: interests tie at 0 and go to module 1 first)
    assert np.array_equal(log.tool_iteration, [] if flat else np.flatnonzero(log.babbling_module == 4))
    if condition != "F-RmB":
        assert log.interests[-1].max() > 0


def test_cli_trial(tmp_path, capsys):
    out = tmp_path / "runs" / "trial-7.npz"
    rc = cli(["trial", "--env", KIN, "--condition", "H-P-AMB", "--iterations", "30", "--seed", "7",
              "--out", str(out), "--set", "nn_tie_rule=first", "--set", "model_babbling.epsilon=0.2", "--no-progress"])
    assert rc == 0 and L.is_complete(out)
    meta = L.load(out).meta
    assert meta["config"]["nn_tie_rule"] == "first" and meta["config"]["epsilon"] == 0.2
    assert timing_path(out).exists()
    from hacob_mj import summary_file as sfile
    assert sfile.load(tmp_path / "runs" / "trial-7.summary.npz").meta["trial"]["seed"] == 7
    rc = cli(["trial", "--env", KIN, "--condition", "H-P-AMB", "--iterations", "3",
              "--out", str(tmp_path / "x.npz"), "--set", "interest_measure.k=zero", "--no-progress"])
    assert rc == 2 and "'interest_measure.k' (interest_measure 'local') must be an integer" in capsys.readouterr().err
    rc = cli(["trial", "--env", KIN, "--condition", "H-P-AMB", "--iterations", "3", "--out", str(tmp_path / "y.npz"),
              "--set", "model_babbling=softmax", "--set", "model_babbling.temperature=0.05", "--no-progress"])
    assert rc == 0 and L.load(tmp_path / "y.npz").meta["config"]["model_babbling.temperature"] == 0.05


@pytest.mark.parametrize("condition, defers", [("F-RGB", True), ("F-RGB-all", True), ("H-RMB", True),
                                               ("F-RmB", True), ("H-P-AMB", False), ("H-GR-AMB", False),
                                               ("H-P-AMB-CTC", False), ("H-SM-AMB", False)])
def test_interests_no_rule_reads_are_scored_late_with_the_same_bytes(condition, defers, monkeypatch, tmp_path):
    # random model babbling and tool choice by competence read no interest: such a learner
    # scores its goals at the end of the trial (prefix_knn), and the file is the same
    from hacob_mj.agent.architecture import Learner
    from hacob_mj.agent.conditions import make_condition as mk
    assert Learner(envs.spec(KIN), mk(condition)).defers_interest is defers
    late = hacob_mj.run_trial(KIN, condition, 400, 3).save(tmp_path / "late.npz")
    monkeypatch.setattr(Learner, "_reads_interest", lambda self: True)
    assert Learner(envs.spec(KIN), mk(condition)).defers_interest is False
    online = hacob_mj.run_trial(KIN, condition, 400, 3).save(tmp_path / "online.npz")
    assert late.read_bytes() == online.read_bytes()
    if condition in ("F-RGB", "H-RMB"):
        assert (L.load(late).interests[-1] > 0).all()           # the interests did move


def test_a_rule_registered_without_a_promise_is_taken_to_read_interests(monkeypatch):
    from hacob_mj.agent import strategies
    from hacob_mj.agent.architecture import Learner
    from hacob_mj.agent.conditions import Condition
    from hacob_mj.agent.strategies import registry
    monkeypatch.setitem(registry._RULES, "model_babbling", dict(registry._RULES["model_babbling"]))
    strategies.register("model_babbling", "test-uniform", strategies.babbling.uniform)
    cond = Condition("H-test", model_babbling="test-uniform")
    assert Learner(envs.spec(KIN), cond).defers_interest is False


def test_an_unstable_episode_names_where_it_happened_and_its_motor_vector():
    # a trial is deterministic: the rerun a user would try fails at the same place, so the
    # error says which episode and gives the vector that reproduces it with execute(m)
    from hacob_mj.envs.base import SimulationError
    world = envs.load(KIN)
    seen = []
    real = world.execute

    def execute(m):
        seen.append(np.array(m))
        if len(seen) == 7:
            raise SimulationError("episode 0: MuJoCo warning mjWARN_BADQACC")
        return real(m)
    world.execute = execute
    with pytest.raises(SimulationError, match=r"H-P-AMB seed 4 on planar_tools_kinematic, episode 6 of 130 "
                                              r"\(bootstrap included\): episode 0: MuJoCo warning") as err:
        hacob_mj.run_trial(world, "H-P-AMB", 30, 4)
    vector = str(err.value).split("its motor vector: ")[1]
    assert np.array(eval(vector)).tobytes() == seen[6].tobytes()     # the exact bits, reproducible


def test_a_world_past_its_first_revision_is_recorded_in_the_trial():
    # revision 1 (every shipped world now) is recorded by its absence, so that trial files
    # and summaries made before revisions were kept stay those trials; from 2 on, the meta
    # says it, and the same trial on the two revisions differs only there
    import dataclasses
    world = envs.load(KIN)
    first = hacob_mj.run_trial(world, "F-RmB", 50, 3).log
    assert world.spec.revision == 1 and "world_revision" not in first.meta
    world.spec = dataclasses.replace(world.spec, revision=2)
    second = hacob_mj.run_trial(world, "F-RmB", 50, 3).log
    assert second.meta == {**first.meta, "world_revision": 2} and np.array_equal(second.s, first.s)
    with pytest.raises(ValueError, match="revision must be an integer >= 1"):
        dataclasses.replace(world.spec, revision=0)
