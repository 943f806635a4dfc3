"""Who babbles, who learns, who explores, which tool: docs/model.md#the-learner on the 2D
hierarchy, and the same learner on a made-up world of other dimensions."""
import dataclasses

import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj.agent import Learner, make_condition
from hacob_mj.envs.spec import BehaviourRule, Module, Space, WorldSpec

SPEC = envs.spec("planar_tools_kinematic")


@pytest.fixture(scope="module")
def episodes():
    world = envs.load("planar_tools_kinematic")
    rng = np.random.default_rng(0)
    M = rng.uniform(-1, 1, (400, 12))
    return M, world.execute_batch(M), world


def filled(condition="H-P-AMB", episodes=None, **overrides):
    learner = Learner(SPEC, make_condition(condition, overrides))
    M, S, _ = episodes
    for m, s in zip(M, S):
        learner.learn(learner.plan_bootstrap(np.random.default_rng(0)), m, s)
    return learner


def numbers(learner, positions):
    return sorted(int(learner.numbers[p]) for p in positions)


def test_hierarchy_links():
    L = Learner(SPEC, make_condition("H-P-AMB"))
    assert list(L.numbers) == [1, 2, 3, 4, 5, 6]
    by = {int(n): L.modules[L.position(n)] for n in L.numbers}
    assert numbers(L, by[4].children) == [3, 6] and [int(L.numbers[j]) for j in by[4].children] == [3, 6]
    assert numbers(L, by[3].children) == [2] and numbers(L, by[2].children) == [1]
    assert numbers(L, by[1].ancestors) == [2, 3, 4, 5, 6]
    assert numbers(L, by[2].ancestors) == [3, 4] and numbers(L, by[5].ancestors) == [4, 6]
    assert numbers(L, by[4].ancestors) == []
    assert by[1].is_motor and all(not by[n].is_motor for n in range(2, 7))


def test_learning_set_is_chain_plus_ancestors(episodes):
    L = filled(episodes=episodes)
    rng = np.random.default_rng(1)
    expected = {1: [1, 2, 3, 4, 5, 6], 2: [1, 2, 3, 4], 3: [1, 2, 3, 4],
                5: [1, 4, 5, 6], 6: [1, 4, 5, 6]}
    for number, want in expected.items():
        plan = L.plan(rng, module=L.position(number))
        assert numbers(L, plan.learners) == want, number
        assert int(L.numbers[plan.babbling]) == number
    # the ball never moved in 400 random episodes: the tools tie every time, won by
    # module 3 as in 2016, or either with random tool ties
    for L, tools in ((L, {3}), (filled(episodes=episodes, tool_choice={"tie_rule": "random"}), {3, 6})):
        seen = set()
        for _ in range(60):
            plan = L.plan(rng, module=L.position(4))
            chain = [int(L.numbers[p]) for p, _ in plan.chain]
            assert chain in ([4, 3, 2, 1], [4, 6, 5, 1])
            assert numbers(L, plan.learners) == sorted(chain)
            assert len(plan.tools) == 1 and int(L.numbers[plan.tools[0][2]]) == chain[1]
            seen.add(chain[1])
        assert seen == tools


def test_bootstrap_teaches_everyone_and_learn_stores_observations(episodes):
    L = filled(episodes=episodes)
    M, S, _ = episodes
    assert all(len(mod.sm) == 400 for mod in L.modules)
    assert all(len(mod.interest) == 0 for mod in L.modules)
    mod3 = L.modules[L.position(3)]
    assert np.array_equal(mod3.sm.inputs, S[:, 9:15])
    assert np.array_equal(L.modules[0].sm.inputs, M)
    rng = np.random.default_rng(2)
    plan = L.plan(rng, module=L.position(2))
    s = episodes[2].execute(plan.m)
    L.learn(plan, plan.m, s)
    assert [len(mod.sm) for mod in L.modules] == [401, 401, 401, 401, 400, 400]
    assert len(L.modules[L.position(2)].interest) == 1                # only the babbler scores
    assert sum(len(mod.interest) for mod in L.modules) == 1
    assert L.interests()[L.position(2)] > 0 and L.interests().sum() == L.interests()[L.position(2)]


def test_noise_only_at_the_motor_module(episodes):
    M, S, _ = episodes
    for ratio in (0.0, 0.01):
        L = filled(episodes=episodes, noise_ratio=ratio)
        rng = np.random.default_rng(3)
        for number in (3, 6, 4, 1):
            plan = L.plan(rng, module=L.position(number))
            for pos, goal in plan.chain[1:]:       # every goal passed down is a stored value
                out = L.modules[pos].out_slice
                assert (S[:, out] == goal).all(1).any()
            exact = (M == plan.m).all(1).any()
            assert exact == (ratio == 0.0)
            if ratio:
                assert np.abs(M - plan.m).max(1).min() < 0.02 * 6


def test_tool_choice_more_competent_and_its_ties():
    def chooser(tie_rule="random"):
        L = Learner(SPEC, make_condition("H-P-AMB", {"tool_choice": {"tie_rule": tie_rule, "query": "direct"}}))
        return L, L.modules[L.position(4)], L.modules[L.position(3)], L.modules[L.position(6)]

    L, m4, m3, m6 = chooser()
    m3.sm.add(np.zeros(6), [0.5, 0.5])
    m6.sm.add(np.zeros(6), [-0.5, 0.5])
    rng = np.random.default_rng(4)
    assert {int(L.numbers[L.choose_child(m4, np.array([0.4, 0.6]), rng)]) for _ in range(30)} == {3}
    assert {int(L.numbers[L.choose_child(m4, np.array([-0.4, 0.6]), rng)]) for _ in range(30)} == {6}
    # equally near (both saw only the ball at rest): uniform, or the first listed
    m3.sm.add(np.ones(6), [0.0, 1.2])
    m6.sm.add(np.ones(6), [0.0, 1.2])
    picks = [int(L.numbers[L.choose_child(m4, np.array([0.0, 1.5]), rng)]) for _ in range(4000)]
    assert abs(np.mean(np.array(picks) == 3) - 0.5) < 0.03
    L, m4, m3, m6 = chooser("first")
    m3.sm.add(np.ones(6), [0.0, 1.2])
    m6.sm.add(np.ones(6), [0.0, 1.2])
    assert {int(L.numbers[L.choose_child(m4, np.array([0.0, 1.5]), rng)]) for _ in range(30)} == {3}


def test_tool_choice_by_curiosity():
    L = Learner(SPEC, make_condition("H-P-AMB-CTC"))
    m4, m3, m6 = (L.modules[L.position(n)] for n in (4, 3, 6))
    m3.interest.interest, m6.interest.interest = 0.3, 0.1
    rng = np.random.default_rng(5)
    n = 20000
    p3 = np.mean([L.choose_child(m4, np.zeros(2), rng) == L.position(3) for _ in range(n)])
    # 0.1 uniform, else (0.1 uniform, else proportional 0.75)
    want = 0.1 * 0.5 + 0.9 * (0.1 * 0.5 + 0.9 * 0.75)
    assert abs(p3 - want) < 4 * np.sqrt(want * (1 - want) / n)
    m3.interest.interest = m6.interest.interest = 0.0     # all zero: uniform
    p3 = np.mean([L.choose_child(m4, np.zeros(2), rng) == L.position(3) for _ in range(4000)])
    assert abs(p3 - 0.5) < 0.04


def frequencies(L, rng, n):
    return np.bincount([L.choose_module(rng) for _ in range(n)], minlength=6) / n


@pytest.mark.parametrize("condition,weights,want", [
    ("H-RMB", [0.1, 0.2, 0.3, 0.0, 0.0, 0.4], np.full(6, 1 / 6)),
    ("H-P-AMB", [0.1, 0.2, 0.3, 0.0, 0.0, 0.4],
     0.1 / 6 + 0.9 * np.array([0.1, 0.2, 0.3, 0.0, 0.0, 0.4])),
    ("H-P-AMB", [0.0] * 6, np.full(6, 1 / 6)),
    ("H-GR-AMB", [0.1, 0.2, 0.3, 0.0, 0.0, 0.4], 0.1 / 6 + 0.9 * np.eye(6)[5]),
    ("H-GR-AMB", [0.4, 0.2, 0.3, 0.0, 0.0, 0.4], 0.1 / 6 + 0.9 * np.eye(6)[0]),   # 2016: lowest number
    ("H-GR-AMB-random-ties", [0.4, 0.2, 0.3, 0.0, 0.0, 0.4], 0.1 / 6 + 0.45 * (np.eye(6)[0] + np.eye(6)[5])),
])
def test_model_babbling_probabilities(condition, weights, want):
    if condition == "H-GR-AMB-random-ties":
        L = Learner(SPEC, make_condition("H-GR-AMB", {"model_babbling.tie_rule": "random"}))
    else:
        L = Learner(SPEC, make_condition(condition))
    for mod, w in zip(L.modules, weights):
        mod.interest.interest = w
    n = 30000
    f = frequencies(L, np.random.default_rng(6), n)
    assert np.all(np.abs(f - want) < 4 * np.sqrt(want * (1 - want) / n) + 1e-9)


def test_greedy_first_tie_rule_and_epsilon_zero():
    L = Learner(SPEC, make_condition("H-GR-AMB", {"model_babbling": {"tie_rule": "first", "epsilon": 0.0}}))
    for mod, w in zip(L.modules, [0.4, 0.2, 0.3, 0.0, 0.0, 0.4]):
        mod.interest.interest = w
    assert set(frequencies(L, np.random.default_rng(7), 200).nonzero()[0]) == {0}


def test_flat_architecture_is_one_module_on_hand_and_stick1_as_run(episodes):
    L = filled("F-RGB", episodes=episodes)
    assert list(L.numbers) == [1] and L.modules[0].out_slice == slice(0, 15)
    assert np.array_equal(L.modules[0].interest.low, SPEC.sensory_low[:15])
    plan = L.plan(np.random.default_rng(8))
    assert plan.goal.shape == (15,) and plan.learners == (0,) and plan.tools == ()
    whole = filled("F-RGB-all", episodes=episodes)
    assert whole.modules[0].out_slice == slice(0, 25)
    assert whole.plan(np.random.default_rng(8)).goal.shape == (25,)
    rmb = Learner(SPEC, make_condition("F-RmB"))
    plan = rmb.plan(np.random.default_rng(8))
    assert plan.goal is None and plan.learners == () and np.abs(plan.m).max() <= 1


def made_up_spec():
    """A world of other dimensions: 15 motor values, a 4-D effector, two 3-D tools, a 2-D
    object and a 2-D effect of the object; the top module chooses between the tools."""
    low = np.array([-1.0] * 4 + [0.0] * 6 + [-2.0] * 4)
    high = np.array([1.0] * 4 + [2.0] * 6 + [2.0] * 4)
    sp = lambda name, a, b: Space(name, slice(a, b), low[a:b], high[a:b])
    return WorldSpec(
        name="made_up", motor_dim=15, motor_low=-np.ones(15), motor_high=np.ones(15),
        sensory_low=low, sensory_high=high,
        spaces={"eff": sp("eff", 0, 4), "toolA": sp("toolA", 4, 7), "toolB": sp("toolB", 7, 10),
                "obj": sp("obj", 10, 12), "effect": sp("effect", 12, 14)},
        hierarchy=(Module(1, "arm", "motor", "eff"), Module(2, "a", "eff", "toolA"),
                   Module(3, "b", "eff", "toolB"), Module(4, "ao", "toolA", "obj"),
                   Module(5, "bo", "toolB", "obj"), Module(6, "top", "obj", "effect")),
        tool_choice={6: (5, 4)}, behaviour=BehaviourRule(object=(), stick=()), exploration={},
        exploration_bounds=(-2, 2, -2, 2))


class MadeUpWorld:
    def __init__(self, spec):
        self.spec = spec
        self.W = np.random.default_rng(0).normal(size=(15, 14))

    def execute(self, m):
        return np.clip(np.tanh(m @ self.W), self.spec.sensory_low, self.spec.sensory_high)


def test_bad_hierarchies_are_refused():
    spec = made_up_spec()
    bad = dataclasses.replace(spec, hierarchy=spec.hierarchy[:5] + (Module(6, "top", "obj", "nowhere"),))
    with pytest.raises(ValueError, match="nowhere"):
        Learner(bad, make_condition("H-P-AMB"))
    with pytest.raises(ValueError, match="tool_choice"):
        Learner(dataclasses.replace(spec, tool_choice={}), make_condition("H-P-AMB"))
    loop = dataclasses.replace(spec, hierarchy=spec.hierarchy[:5] + (Module(6, "top", "obj", "toolA"),),
                               tool_choice={4: (2, 6), 6: (5, 4)})
    with pytest.raises(ValueError, match="cycle"):
        Learner(loop, make_condition("H-P-AMB"))
    no_motor = dataclasses.replace(spec, hierarchy=spec.hierarchy[1:])
    with pytest.raises(ValueError, match="eff"):
        Learner(no_motor, make_condition("H-P-AMB"))


def test_the_learner_is_not_2d_specific():
    spec = made_up_spec()
    from hacob_mj.experiment.trial import run_trial
    log = run_trial(MadeUpWorld(spec), "H-P-AMB-CTC", 300, 0).log
    assert log.m.shape == (400, 15) and log.s.shape == (400, 14) and log.interests.shape == (400, 6)
    assert set(np.unique(log.tool_choice)) == {4, 5} and log.tool_goal.shape[1] == 2
    assert np.array_equal(log.tool_iteration, np.flatnonzero(log.babbling_module == 6))
    assert set(np.unique(log.babbling_module[100:])) == {1, 2, 3, 4, 5, 6}
    flat = run_trial(MadeUpWorld(spec), "F-RGB", 50, 0).log
    assert flat.interests.shape == (150, 1) and flat.tool_goal.shape == (0, 2)
