"""The curiosity rules as registered strategies: the registry, and rules added from outside
the package."""
import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.agent import Learner, make_condition, strategies
from hacob_mj.agent.conditions import Condition

SPEC = envs.spec("planar_tools_kinematic")


def test_built_in_rules_and_their_kinds():
    assert strategies.names("model_babbling") == ("random", "proportional", "greedy")
    assert strategies.names("tool_choice") == ("competence", "curiosity")
    assert strategies.names("interest_measure") == ("local",)
    assert list(strategies.KINDS) == ["model_babbling", "tool_choice", "interest_measure"]
    with pytest.raises(ValueError, match="unknown kind of strategy 'babbling'"):
        strategies.names("babbling")
    with pytest.raises(ValueError, match="unknown tool_choice 'nearest'; registered: competence, "
                                         "curiosity \\(add one"):
        strategies.get("tool_choice", "nearest")


def tools(condition, **overrides):
    L = Learner(SPEC, make_condition(condition, overrides))
    return L, *(L.modules[L.position(n)] for n in (4, 3, 6))


# --- rules from outside the package ---------------------------------------------------------

def always_second(condition):
    """A test rule: the module at position 1 (module 2 in 2D), whatever the interests."""
    def rule(learner, rng):
        return 1
    return rule


def off_by_one(condition):
    def rule(learner, rng):
        return learner.n_modules
    return rule


def no_update(low, high, condition):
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
    import hacob_mj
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
    def factory(condition):
        def rule(learner, chooser, goal, rng):
            return chooser.children[-1] if goal[0] > 0 else chooser.children[0] + 100
        return rule
    strategies.register("tool_choice", "test-last-or-wrong", factory)
    L, m4, m3, m6 = tools("H-P-AMB", tool_choice="test-last-or-wrong")
    rng = np.random.default_rng(0)
    assert L.choose_child(m4, np.ones(2), rng) == L.position(6)
    with pytest.raises(ValueError, match="for module 4; its children are at positions"):
        L.choose_child(m4, -np.ones(2), rng)
