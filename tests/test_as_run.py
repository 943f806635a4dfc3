"""The 2016 semantics the published runs had (docs/model.md#the-learner), each against a
hand-made case or a literal re-statement of what the authors' code did."""
import numpy as np
import pytest
from scipy.spatial import cKDTree

import hacob_mj
from hacob_mj import envs
from hacob_mj.agent import Learner, make_condition
from hacob_mj.agent.sensorimotor import SensorimotorModel

SPEC = envs.load("planar_tools_kinematic").spec


class BufferedDataset2016:
    """explauto's BufferedDataset as the 2016 NearestNeighbor used it, stated literally:
    a bulk list with a KD-tree rebuilt after each merge, a buffer with its own tree, the
    buffer merged when a point arrives at a full buffer, the bulk winning equal distances."""

    def __init__(self, size):
        self.size, self.bulk, self.buffer, self.tree = size, [], [], None

    def add(self, y):
        if len(self.buffer) < self.size:
            self.buffer.append(y)
        else:
            self.bulk, self.buffer, self.tree = self.bulk + self.buffer, [y], None

    def nn(self, y) -> int:
        def query(points):
            d, i = cKDTree(points, compact_nodes=False, balanced_tree=False).query(y, k=1)
            return d, int(i)
        if not self.bulk:
            return query(self.buffer)[1]
        if self.tree is None:
            self.tree = cKDTree(self.bulk, compact_nodes=False, balanced_tree=False)
        d, i = self.tree.query(y, k=1)
        if self.buffer:
            du, iu = query(self.buffer)
            if du < d:
                return len(self.bulk) + iu
        return int(i)


@pytest.mark.parametrize("seed,buffer,dim", [(0, 5, 2), (1, 16, 2), (2, 7, 6), (3, 200, 2)])
def test_buffered_ties_answer_what_explauto_answered(seed, buffer, dim):
    rng = np.random.default_rng(seed)
    values = rng.uniform(-1, 1, (6, dim))           # few distinct outcomes: ties everywhere
    rest = values[0]
    sm = SensorimotorModel(np.zeros(1), np.full(1, 1e9), dim, tie_rule="buffered", buffer=buffer)
    ref = BufferedDataset2016(buffer)
    changed = 0
    last = None
    for row in range(700):
        y = rest if rng.random() < 0.8 else values[rng.integers(1, 6)]
        sm.add([float(row)], y)
        ref.add(tuple(y))
        for _ in range(3):
            goal = rng.uniform(-1.2, 1.2, dim)
            got = int(sm.inverse(goal, rng)[0])
            assert got == ref.nn(goal), (row, goal)
        # the answer for the rest value is one fixed row between rebuilds
        answer = int(sm.inverse(rest, rng)[0])
        changed += answer != last
        last = answer
    if buffer < 100:
        assert changed > 1        # ... and it may change as the data grow


def test_buffered_bulk_wins_equal_distances_and_holds_until_merge():
    sm = SensorimotorModel(np.zeros(1), np.full(1, 1e9), 2, tie_rule="buffered", buffer=3)
    rng = np.random.default_rng(0)
    for row in range(3):
        sm.add([row], [0.0, 0.0])
    first = int(sm.inverse([0.5, 0.5], rng)[0])        # all in the buffer, one of them
    assert all(int(sm.inverse([0.5, 0.5], rng)[0]) == first for _ in range(20))
    sm.add([3], [0.0, 0.0])                 # merge: rows 0-2 are the bulk, row 3 the buffer
    sm.add([4], [0.0, 0.0])
    answers = {int(sm.inverse(g, rng)[0]) for g in rng.uniform(-1, 1, (50, 2))}
    assert len(answers) == 1 and answers < {0, 1, 2}    # the bulk's, never the buffer's
    sm.add([5], [0.1, 0.1])                 # nearer: the buffer answers
    assert int(sm.inverse([0.2, 0.2], rng)[0]) == 5


def test_random_and_first_ties_unchanged():
    X = np.arange(50.0)[:, None]
    for rule, want in (("first", {0}), ("random", set(range(50)))):
        sm = SensorimotorModel(np.zeros(1), np.full(1, 99.0), 2, tie_rule=rule)
        for x in X:
            sm.add(x, [0.0, 0.0])
        rng = np.random.default_rng(1)
        assert {int(sm.inverse([1.0, 1.0], rng)[0]) for _ in range(2000)} == want


def tool_learner(**overrides):
    L = Learner(SPEC, make_condition("H-P-AMB", overrides))
    return L, *(L.modules[L.position(n)] for n in (4, 3, 6))


@pytest.mark.parametrize("query,chosen", [("tiled", 6), ("direct", 3)])
def test_competence_tool_choice_looks_up_the_tiled_goal(query, chosen):
    # module 3 has seen the ball at (0.2, 0.8), module 6 at (0.8, 0.2). The goal (0.2, 0.8)
    # is module 3's; the 2016 supervisor looked up (0.8, 0.2), its mirror image
    L, m4, m3, m6 = tool_learner(tool_choice={"query": query})
    m3.sm.add(np.zeros(6), [0.2, 0.8])
    m6.sm.add(np.zeros(6), [0.8, 0.2])
    goal = np.array([0.2, 0.8])
    assert np.array_equal(L.tool_choice.query(L, m4, goal), [0.8, 0.2] if query == "tiled" else goal)
    rng = np.random.default_rng(0)
    assert {int(L.numbers[L.choose_child(m4, goal, rng)]) for _ in range(10)} == {chosen}


def test_tiled_query_is_numpy_cyclic_fill_in_other_worlds():
    # what assigning a short vector to many indices did in NumPy 1.9: repeat it
    spec = envs.load("arm3d_tools").spec
    L = Learner(spec, make_condition("H-P-AMB"))
    m4 = L.modules[L.position(4)]
    goal = np.arange(1.0, 1.0 + spec.spaces["object"].dim)
    sl = spec.spaces["object"].slice
    want = [goal[i % len(goal)] for i in range(sl.start, sl.stop)]
    assert np.array_equal(L.tool_choice.query(L, m4, goal), want)


def test_the_chosen_tool_gets_the_goal_itself():
    L, m4, m3, m6 = tool_learner()
    for m in (m3, m6):
        m.sm.add(np.full(6, 0.3 if m is m3 else 0.7), [0.8, 0.2] if m is m3 else [0.2, 0.8])
    m4.sm.add(np.array([0.2, 0.8]), [1.0, 0.1])
    m4.interest.sample = lambda rng: np.array([1.0, 0.1])
    plan = L.plan(np.random.default_rng(0), module=L.position(4))
    (_, goal, chosen), = plan.tools
    assert np.array_equal(goal, [0.2, 0.8]) and int(L.numbers[chosen]) == 3   # (0.8, 0.2) is 3's
    assert [int(L.numbers[p]) for p, _ in plan.chain] == [4, 3, 2, 1]
    assert np.array_equal(plan.chain[1][1], [0.2, 0.8])


@pytest.mark.parametrize("rule,winner", [("first", {0}), ("random", {0, 1, 2})])
def test_greedy_ties_to_the_lowest_numbered_module(rule, winner):
    L = Learner(SPEC, make_condition("H-GR-AMB", {"model_babbling": {"epsilon": 0.0, "tie_rule": rule}}))
    for mod, w in zip(L.modules, [0.3, 0.3, 0.3, 0.1, 0.0, 0.0]):
        mod.interest.interest = w
    rng = np.random.default_rng(2)
    assert {L.choose_module(rng) for _ in range(300)} == winner


def test_motor_vector_stored_as_sent_and_executed_clipped():
    trial = hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 3000, 1)
    log = trial.log
    assert np.abs(log.m).max() > 1.0          # noise took some vectors past the bounds
    world = envs.load("planar_tools_kinematic")
    out = np.abs(log.m).max(1) > 1
    assert np.allclose(world.execute_batch(np.clip(log.m[out], -1, 1)), log.s[out])
    clipped = hacob_mj.run_trial("planar_tools_kinematic", "H-P-AMB", 300, 1,
                                 overrides={"motor_storage": "clipped"}).log
    assert np.abs(clipped.m).max() <= 1.0


def test_learner_stores_the_unclipped_vector():
    L = Learner(SPEC, make_condition("H-P-AMB"))
    rng = np.random.default_rng(0)
    m = np.full(12, 1.2)
    s = envs.load("planar_tools_kinematic").execute(m)
    L.learn(L.plan_bootstrap(rng), m, s)
    assert np.array_equal(L.modules[0].sm.inputs[0], m)


@pytest.mark.parametrize("world,dims", [("planar_tools_kinematic", 15), ("arm3d_tools", None)])
def test_flat_goal_space_is_hand_and_stick1(world, dims):
    spec = envs.load(world).spec
    want = np.r_[np.arange(spec.sensory_dim)[spec.spaces["hand"].slice],
                 np.arange(spec.sensory_dim)[spec.spaces["stick1"].slice]]
    assert dims is None or len(want) == dims
    L = Learner(spec, make_condition("F-RGB"))
    mod = L.modules[0]
    s = np.arange(spec.sensory_dim, dtype=float)
    assert np.array_equal(s[mod.out_slice], want)
    assert np.array_equal(mod.interest.low, spec.sensory_low[want])
    assert np.array_equal(mod.interest.high, spec.sensory_high[want])
    assert L.plan(np.random.default_rng(0)).goal.shape == (len(want),)
    whole = Learner(spec, make_condition("F-RGB-all")).modules[0]
    assert np.array_equal(s[whole.out_slice], s)
