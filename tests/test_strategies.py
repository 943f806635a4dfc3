"""The curiosity rules as registered strategies: the registry, the 2016 code's unused
options against hand-computed values, and rules added from outside the package."""
import math

import numpy as np
import pytest

import hacob_mj
from hacob_mj import envs
from hacob_mj.agent import Learner, make_condition, strategies
from hacob_mj.agent.conditions import Condition
from hacob_mj.agent.interest import GlobalProgress
from hacob_mj.agent.strategies import Rule

SPEC = envs.spec("planar_tools_kinematic")


def within(freq, want, n):
    """Every frequency within 4 standard errors of its probability."""
    want = np.asarray(want, dtype=float)
    return np.all(np.abs(np.asarray(freq) - want) < 4 * np.sqrt(want * (1 - want) / n) + 1e-9)


def test_built_in_rules_and_their_kinds():
    # the built-in ones first (other tests and the docs register more in this process)
    assert strategies.names("model_babbling")[:4] == ("random", "proportional", "greedy", "softmax")
    assert strategies.names("tool_choice")[:3] == ("competence", "curiosity", "interest_greedy")
    assert strategies.names("interest_measure")[:2] == ("local", "global")
    assert list(strategies.KINDS) == ["model_babbling", "tool_choice", "interest_measure"]
    with pytest.raises(ValueError, match="unknown kind of strategy 'babbling'"):
        strategies.names("babbling")
    with pytest.raises(ValueError, match="unknown tool_choice 'nearest'; registered: competence, "
                                         "curiosity, interest_greedy"):  # (and any added since)
        strategies.get("tool_choice", "nearest")


@pytest.mark.parametrize("weights", [[0.1, 0.2, 0.3, 0.0, 0.0, 0.4], [0.01, 0.02, 0.0, 0.0, 0.005, 0.0]])
def test_softmax_babbling_at_temperature_0_1(weights):
    L = Learner(SPEC, make_condition("H-SM-AMB"))
    for mod, w in zip(L.modules, weights):
        mod.interest.interest = w
    n = 30000
    rng = np.random.default_rng(0)
    f = np.bincount([L.choose_module(rng) for _ in range(n)], minlength=6) / n
    e = np.exp(np.array(weights) / 0.1)
    assert within(f, e / e.sum(), n)


def test_softmax_uniform_at_zero_and_no_overflow():
    rng = np.random.default_rng(1)
    from hacob_mj.agent import choice
    n = 6000
    f = np.bincount([choice.softmax([0.0] * 3, 0.1, rng) for _ in range(n)], minlength=3) / n
    assert within(f, np.full(3, 1 / 3), n)
    assert {choice.softmax([500.0, 1.0, 0.0], 0.1, rng) for _ in range(50)} == {0}   # exp(5000) overflows
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(ValueError, match="'model_babbling.temperature' .* must be (finite and > 0|a finite number)"):
            make_condition("H-SM-AMB", {"model_babbling.temperature": bad})


def tools(condition, **overrides):
    L = Learner(SPEC, make_condition(condition, overrides))
    return L, *(L.modules[L.position(n)] for n in (4, 3, 6))


@pytest.mark.parametrize("tie_rule,p_tie", [("first", 0.05 + 0.9), ("random", 0.05 + 0.45)])
def test_greedy_tool_choice_by_interest(tie_rule, p_tie):
    L, m4, m3, m6 = tools("H-P-AMB-GTC", tool_choice={"tie_rule": tie_rule})
    rng = np.random.default_rng(2)
    n = 20000

    def p3():
        return np.mean([L.choose_child(m4, np.zeros(2), rng) == L.position(3) for _ in range(n)])
    m3.interest.interest, m6.interest.interest = 0.1, 0.3
    assert within([p3()], [0.1 * 0.5], n)                     # 0.1 uniform, else module 6
    m3.interest.interest = m6.interest.interest = 0.2          # a tie: 'first' is 2016's argmax
    assert within([p3()], [p_tie], n)


def test_global_progress_by_hand():
    im = GlobalProgress([0.0, 0.0], [3.0, 4.0], window=4, floor=0.0)   # diagonal 5
    assert im.interest == 0.0
    reached = [[0, 1], [0, 2], [0, 0.5], [0, 3], [0, 0]]
    c = [-1 / 5, -2 / 5, -0.5 / 5, -3 / 5, 0.0]
    got = [im.update([0.0, 0.0], r) for r in reached]
    assert [g[0] for g in got] == pytest.approx(c) and len(im) == 5
    # n = 1: 0; n = 2: |c2 - c1|; n = 3: |mean(c2, c3) - c1|; then the last 4 only
    want = [0.0, abs(c[1] - c[0]), abs((c[1] + c[2]) / 2 - c[0]),
            abs((c[2] + c[3]) / 2 - (c[0] + c[1]) / 2), abs((c[3] + c[4]) / 2 - (c[1] + c[2]) / 2)]
    assert [g[1] for g in got] == pytest.approx(want)
    assert im.interest == pytest.approx(want[-1])
    # the same competence everywhere is no progress, wherever the goals were
    other = GlobalProgress([0.0, 0.0], [3.0, 4.0], window=4, floor=0.0)
    for r in reached:
        other.update(np.array(r), np.array(r) + [0.0, 1.0])
    assert other.interest == 0.0 and other.competences == pytest.approx([-0.2] * 5)


def test_global_progress_in_the_learner():
    L = Learner(SPEC, make_condition("H-P-AMB-global", {"interest_measure": {"window": 10}}))
    assert all(isinstance(mod.interest, GlobalProgress) and mod.interest.window == 10 for mod in L.modules)
    rng = np.random.default_rng(3)
    world = envs.load("planar_tools_kinematic")
    for _ in range(30):
        plan = L.plan(rng, module=L.position(1))
        L.learn(plan, plan.m, world.execute(plan.m))
    hand = L.modules[L.position(1)].interest
    c = hand.competences[-10:]
    assert len(hand) == 30 and L.interests()[0] == pytest.approx(abs(c[5:].mean() - c[:5].mean()))
    assert L.interests()[1:].sum() == 0.0                     # only the babbling module scores


# --- rules from outside the package ---------------------------------------------------------

def always_second(params):
    """A test rule: the module at position 1 (module 2 in 2D), whatever the interests."""
    def rule(learner, rng):
        return 1
    return rule


def off_by_one(params):
    def rule(learner, rng):
        return learner.n_modules
    return rule


def no_update(low, high, params):
    return object()


def test_a_rule_registered_from_outside_runs_in_a_condition():
    strategies.register("model_babbling", "test-always-second", always_second, "always module 2")
    strategies.register("model_babbling", "test-always-second", always_second)   # again: fine
    with pytest.raises(ValueError, match="already registered .*test_strategies.always_second"):
        strategies.register("model_babbling", "test-always-second", off_by_one)
    with pytest.raises(ValueError, match="already registered"):
        strategies.register("model_babbling", "greedy", always_second)   # built-ins cannot change
    mine = Condition("H-mine", model_babbling="test-always-second")
    assert mine.as_dict()["model_babbling"] == "test-always-second"
    log = hacob_mj.run_trial("planar_tools_kinematic", mine, 50, 0).log
    assert (log.babbling_module[100:] == 2).all()
    assert (log.interests[100:, 1] > 0).any() and (log.interests[100:, [0, 2, 3, 4, 5]] == 0).all()


def test_bad_rules_are_named():
    strategies.register("model_babbling", "test-off-by-one", off_by_one)
    L = Learner(SPEC, Condition("H-bad", model_babbling="test-off-by-one"))
    with pytest.raises(ValueError, match="model_babbling 'test-off-by-one' chose 6; a module position"):
        L.choose_module(np.random.default_rng(0))
    strategies.register("interest_measure", "test-no-update", no_update)
    with pytest.raises(ValueError, match="'test-no-update' built a object without interest, sample, update"):
        Learner(SPEC, Condition("H-bad", interest_measure="test-no-update"))
    with pytest.raises(ValueError, match="the factory must be callable"):
        strategies.register("tool_choice", "test-none", None)
    with pytest.raises(ValueError, match="non-empty string"):
        strategies.register("tool_choice", " padded", always_second)
    with pytest.raises(ValueError, match="'model_babbling' must be one of .*test-off-by-one"):
        Condition("H-typo", model_babbling="test-of-by-one")


def test_a_tool_choice_from_outside_must_pick_a_child():
    def factory(params):
        def rule(learner, chooser, goal, rng):
            return chooser.children[-1] if goal[0] > 0 else chooser.children[0] + 100
        return rule
    strategies.register("tool_choice", "test-last-or-wrong", factory)
    L, m4, m3, m6 = tools("H-P-AMB", tool_choice="test-last-or-wrong")
    rng = np.random.default_rng(0)
    assert L.choose_child(m4, np.ones(2), rng) == L.position(6)
    with pytest.raises(ValueError, match="for module 4; its children are at positions"):
        L.choose_child(m4, -np.ones(2), rng)


def test_softmax_at_another_temperature_is_a_parameter():
    L = Learner(SPEC, Condition("H-SM1", model_babbling={"rule": "softmax", "temperature": 1.0}))
    for mod, w in zip(L.modules, [1.0, 0, 0, 0, 0, 0]):
        mod.interest.interest = w
    n = 20000
    rng = np.random.default_rng(5)
    p = np.mean([L.choose_module(rng) == 0 for _ in range(n)])
    assert within([p], [math.e / (math.e + 5)], n)


def test_a_rule_declares_its_parameters_and_gets_them_all():
    seen = []

    def factory(params):
        seen.append(params)

        def rule(learner, rng):
            return params["module"]
        return rule
    strategies.register("model_babbling", "test-fixed", factory, "a fixed module",
                        params={"module": strategies.at_least_one(1), "label": "x", "loud": False})
    assert [(p, v.default) for p, v in strategies.get("model_babbling", "test-fixed").params.items()] == \
        [("module", 1), ("label", "x"), ("loud", False)]
    L = Learner(SPEC, make_condition("H-P-AMB", {"model_babbling": {"rule": "test-fixed", "module": 3}}))
    assert seen[-1] == {"module": 3, "label": "x", "loud": False}
    assert L.choose_module(np.random.default_rng(0)) == 3
    for value, problem in ((0, "must be at least 1; got 0"), (2.0, "must be an integer")):
        with pytest.raises(ValueError, match=f"'model_babbling.module' \\(model_babbling 'test-fixed'\\) {problem}"):
            make_condition("H-P-AMB", {"model_babbling": {"rule": "test-fixed", "module": value}})
    with pytest.raises(ValueError, match="'model_babbling.loud' .* must be true or false"):
        make_condition("H-P-AMB", {"model_babbling": {"rule": "test-fixed", "loud": 1}})
    with pytest.raises(ValueError, match=r"'model_babbling.modul' is not a parameter of model_babbling "
                                         r"'test-fixed' \(its parameters: module, label, loud\)"):
        make_condition("H-P-AMB", {"model_babbling": {"rule": "test-fixed", "modul": 2}})
    # what a parameter may be called and default to
    for params, problem in (({"rule": 1}, "'rule' cannot name a parameter"),
                            ({"a-b": 1}, "a parameter name is an identifier"),
                            ({"x": [1]}, "a parameter's default is")):
        with pytest.raises(ValueError, match=problem):
            strategies.register("model_babbling", "test-bad-params", factory, params=params)
    with pytest.raises(ValueError, match="is a probability"):
        strategies.probability(1.5)


def test_registry_interfaces_describe_the_learner_a_rule_is_given():
    # the rules' view of the learner lives in the registry, which imports no part of the
    # learner; the learner and its modules have what the view names
    from hacob_mj.agent.strategies import registry
    for condition in ("H-P-AMB", "H-P-AMB-global", "F-RGB"):
        L = Learner(SPEC, make_condition(condition))
        assert isinstance(L, registry.Learner) and isinstance(L.spec, registry.Spec)
        for mod in L.modules:
            assert isinstance(mod, registry.Module) and isinstance(mod.sm, registry.NearestOutputs)
            assert isinstance(mod.interest, registry.InterestMeasure)
    assert not isinstance(object(), registry.Module)


# --- by import path, in a suite's worker processes -----------------------------------------

OUTSIDE = '''"""Curiosity rules of a user, outside hacob_mj: a suite's workers import this module."""


def least_babbled(params):
    """The module that has babbled least, ties to the first: a round robin."""
    def rule(learner, rng):
        goals = [len(mod.interest) for mod in learner.modules]
        return goals.index(min(goals))
    return rule


def every_nth(params):
    """Module 1 every n-th iteration, else module 2."""
    n, count = params["n"], [0]

    def rule(learner, rng):
        count[0] += 1
        return 0 if count[0] % n == 0 else 1
    return rule


every_nth.params = {"n": 2}
'''

SUITE = '''world = "planar_tools_kinematic"
iterations = 60
trials = 2
conditions = [{{ name = "H-P-AMB", label = "H-RR-AMB", overrides = {{ model_babbling = "{rule}" }} }},
              "H-P-AMB"]
'''


def test_a_rule_by_import_path_declares_its_parameters(tmp_path, monkeypatch):
    (tmp_path / "outside_params.py").write_text(OUTSIDE)
    monkeypatch.syspath_prepend(str(tmp_path))
    log = hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 12, 0, overrides={
        "model_babbling": {"rule": "outside_params:every_nth", "n": 3}}).log
    assert list(log.babbling_module[100:]) == [2, 2, 1] * 4
    assert log.meta["config"]["model_babbling"] == "outside_params:every_nth"
    assert log.meta["config"]["model_babbling.n"] == 3            # not its default: recorded
    log = hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 4, 0,
                             overrides={"model_babbling": "outside_params:every_nth"}).log
    assert list(log.babbling_module[100:]) == [2, 1, 2, 1] and "model_babbling.n" not in log.meta["config"]
    with pytest.raises(ValueError, match="'model_babbling.n' .* must be an integer"):
        make_condition("H-P-AMB", {"model_babbling": {"rule": "outside_params:every_nth", "n": "3"}})


def test_a_rule_from_outside_runs_in_a_two_worker_suite(tmp_path, monkeypatch, capsys):
    from hacob_mj.cli import main
    from hacob_mj import trial_log
    (tmp_path / "outside_rules.py").write_text(OUTSIDE)
    monkeypatch.syspath_prepend(str(tmp_path))             # spawned workers get this sys.path
    suite = tmp_path / "rr.toml"
    suite.write_text(SUITE.format(rule="outside_rules:least_babbled"))
    out = tmp_path / "out"
    assert main(["run", str(suite), "--out", str(out), "--workers", "2", "--no-progress", "--no-report"]) == 0
    for seed in (0, 1):
        path = out / f"H-RR-AMB/trial-{seed}.npz"
        log = trial_log.load(path)
        assert log.meta["config"]["model_babbling"] == "outside_rules:least_babbled"
        assert np.array_equal(log.babbling_module[100:], np.tile(np.arange(1, 7), 10))   # round robin
        # the workers built the same rule this process builds: the same bytes
        here = hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 60, seed,
                                  overrides={"model_babbling": "outside_rules:least_babbled"})
        here.log.meta["label"] = "H-RR-AMB"
        assert here.save(tmp_path / f"here-{seed}.npz").read_bytes() == path.read_bytes()
    assert strategies.get("model_babbling", "outside_rules:least_babbled").summary == \
        "The module that has babbled least, ties to the first: a round robin."
    # a path that does not resolve is refused before anything runs, naming the key
    for rule, problem in (("outside_rules:nope", "'outside_rules' has no 'nope'"),
                          ("not_a_module_here:rule", "cannot import 'not_a_module_here'")):
        suite.write_text(SUITE.format(rule=rule))
        capsys.readouterr()
        assert main(["run", str(suite), "--out", str(tmp_path / "bad"), "--workers", "2",
                     "--no-progress", "--no-report"]) != 0
        err = capsys.readouterr().err
        assert "conditions[0]" in err and "'model_babbling'" in err and problem in err, err
        assert not (tmp_path / "bad").exists()
