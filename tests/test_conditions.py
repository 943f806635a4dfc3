"""The six conditions, the 2016 code's unused options, the specification's constants as defaults,
what a trial records, and override validation."""
import dataclasses
import pickle

import pytest

from hacob_mj.agent.conditions import CONDITIONS, Condition, make_condition, with_overrides
from hacob_mj.agent.strategies import Rule

PAPER = ["F-RmB", "F-RGB", "F-RGB-all", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC"]


def test_the_six_conditions_of_the_paper_and_the_texts_f_rgb():
    assert list(CONDITIONS) == PAPER + ["H-SM-AMB", "H-P-AMB-GTC", "H-P-AMB-global"]
    assert CONDITIONS["F-RGB"].flat_outputs == "spec" and CONDITIONS["F-RGB-all"].flat_outputs == "all"
    assert dataclasses.replace(CONDITIONS["F-RGB-all"], name="F-RGB", flat_outputs="spec") == CONDITIONS["F-RGB"]
    table = {name: (c.architecture, c.motor_babbling, c.model_babbling.name, c.tool_choice.name)
             for name, c in CONDITIONS.items()}
    assert table["F-RmB"][:2] == ("flat", True)
    assert table["F-RGB"][:2] == ("flat", False)
    assert table["H-RMB"] == ("hierarchical", False, "random", "competence")
    assert table["H-P-AMB"] == ("hierarchical", False, "proportional", "competence")
    assert table["H-GR-AMB"] == ("hierarchical", False, "greedy", "competence")
    assert table["H-P-AMB-CTC"] == ("hierarchical", False, "proportional", "curiosity")
    assert {CONDITIONS[name].interest_measure.name for name in PAPER} == {"local"}


def test_the_2016_codes_unused_options_each_change_one_rule_of_h_p_amb():
    base = CONDITIONS["H-P-AMB"]
    for name, field, value in (("H-SM-AMB", "model_babbling", "softmax"),
                               ("H-P-AMB-GTC", "tool_choice", "interest_greedy"),
                               ("H-P-AMB-global", "interest_measure", "global")):
        assert CONDITIONS[name] == dataclasses.replace(base, name=name, **{field: value})


RECORDED = ["name", "architecture", "motor_babbling", "model_babbling", "tool_choice", "noise_ratio",
            "k", "competence_window", "interest_rate", "epsilon", "ctc_uniform_probability",
            "ctc_epsilon", "bootstrap", "competence_floor", "flat_outputs", "nn_tie_rule", "nn_buffer",
            "babbling_tie_rule", "tool_tie_rule", "tool_query", "motor_storage", "interest_measure"]


def test_recorded_configuration_is_the_flat_one_trials_always_recorded():
    # results/ and the analysis read these keys (the analysis compares a trial's record with
    # its condition's as_dict()), so every condition records what it did before its rules
    # had parameters of their own
    old = {"noise_ratio": 0.01, "k": 20, "competence_window": 200, "interest_rate": 200, "epsilon": 0.1,
           "ctc_uniform_probability": 0.1, "ctc_epsilon": 0.1, "bootstrap": 100, "competence_floor": 0.1,
           "flat_outputs": "spec", "nn_tie_rule": "buffered", "nn_buffer": 200, "babbling_tie_rule": "first",
           "tool_tie_rule": "first", "tool_query": "tiled", "motor_storage": "sent", "architecture": "hierarchical",
           "motor_babbling": False, "tool_choice": "competence", "interest_measure": "local"}
    for c in CONDITIONS.values():
        assert list(c.as_dict()) == RECORDED
    assert CONDITIONS["H-P-AMB"].as_dict() == {**old, "name": "H-P-AMB", "model_babbling": "proportional"}
    assert CONDITIONS["H-SM-AMB"].as_dict() == {**old, "name": "H-SM-AMB", "model_babbling": "softmax"}
    assert CONDITIONS["H-P-AMB-global"].as_dict()["interest_measure"] == "global"
    assert CONDITIONS["F-RmB"].as_dict() == {**old, "name": "F-RmB", "architecture": "flat",
                                             "motor_babbling": True, "model_babbling": "random"}
    # a rule's parameters under their recorded names; one without such a name as
    # "kind.parameter", where it is not the rule's default
    c = make_condition("H-P-AMB", {"model_babbling": {"rule": "greedy", "epsilon": 0.3, "tie_rule": "random"},
                                   "tool_choice": {"query": "direct"}, "interest_measure": {"k": 5, "floor": 0.2}})
    assert {k: v for k, v in c.as_dict().items() if old.get(k, "-") != v} == {
        "name": "H-P-AMB", "model_babbling": "greedy", "epsilon": 0.3, "babbling_tie_rule": "random",
        "tool_query": "direct", "k": 5, "competence_floor": 0.2}
    assert make_condition("H-SM-AMB", {"model_babbling.temperature": 0.1}).as_dict() == CONDITIONS["H-SM-AMB"].as_dict()
    hot = make_condition("H-SM-AMB", {"model_babbling.temperature": 1.0}).as_dict()
    assert list(hot) == RECORDED + ["model_babbling.temperature"] and hot["model_babbling.temperature"] == 1.0


def test_design_constants_are_the_defaults():
    for c in CONDITIONS.values():
        assert (c.noise_ratio, c.bootstrap, c.nn_buffer) == (0.01, 100, 200)
        assert c.interest_measure.params == ({"k": 20, "window": 200, "rate": 200, "floor": 0.1}
                                             if c.interest_measure.name == "local" else {"window": 200, "floor": 0.1})
    rules = {name: (c.model_babbling, c.tool_choice) for name, c in CONDITIONS.items()}
    assert rules["H-P-AMB"] == (Rule("proportional", epsilon=0.1), Rule("competence", tie_rule="first", query="tiled"))
    assert rules["H-GR-AMB"][0] == Rule("greedy", epsilon=0.1, tie_rule="first")
    assert rules["H-SM-AMB"][0] == Rule("softmax", temperature=0.1)
    assert rules["H-P-AMB-CTC"][1] == Rule("curiosity", uniform_probability=0.1, epsilon=0.1)
    assert rules["H-P-AMB-GTC"][1] == Rule("interest_greedy", uniform_probability=0.1, tie_rule="first")
    assert CONDITIONS["H-GR-AMB"].rules()["model_babbling"] == {"rule": "greedy", "epsilon": 0.1, "tie_rule": "first"}


def test_the_2016_semantics_are_the_defaults():
    # docs/model.md#the-learner: ties as the 2016 code broke them, the tiled tool query, the motor
    # vector stored as sent; F-RGB's goal space as run (the world spec's flat_spaces)
    for c in CONDITIONS.values():
        assert (c.nn_tie_rule, c.motor_storage) == ("buffered", "sent")
        assert c.as_dict()["babbling_tie_rule"] == c.as_dict()["tool_tie_rule"] == "first"
        assert c.as_dict()["tool_query"] == "tiled"


def test_overrides_replace_fields_and_keep_types():
    c = make_condition("H-P-AMB", {"nn_tie_rule": "first", "model_babbling": {"epsilon": 0},
                                   "interest_measure.k": 10, "bootstrap": 0})
    assert (c.nn_tie_rule, c.model_babbling["epsilon"], c.interest_measure["k"], c.bootstrap, c.name) == \
        ("first", 0.0, 10, 0, "H-P-AMB")
    assert isinstance(c.model_babbling["epsilon"], float)
    assert c.interest_measure == Rule("local", k=10, window=200, rate=200, floor=0.1)   # the others kept
    assert make_condition("F-RGB") == CONDITIONS["F-RGB"]
    assert make_condition("F-RGB", {}) == CONDITIONS["F-RGB"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.bootstrap = 3
    with pytest.raises(AttributeError):
        c.model_babbling.name = "greedy"
    assert hash(c) == hash(make_condition("H-P-AMB", {"nn_tie_rule": "first", "model_babbling.epsilon": 0.0,
                                                       "interest_measure": {"k": 10}, "bootstrap": 0}))
    assert pickle.loads(pickle.dumps(c)) == c


def test_a_rule_is_named_alone_or_with_its_parameters():
    # a name: the rule at its defaults; a table with rule: the parameters it leaves out at
    # their defaults; a table without rule, or kind.parameter keys: the condition's rule changed
    greedy = make_condition("H-P-AMB", {"model_babbling": "greedy"}).model_babbling
    assert greedy == Rule("greedy", epsilon=0.1, tie_rule="first")
    assert make_condition("H-GR-AMB", {"model_babbling": {"epsilon": 0.3}}).model_babbling == \
        Rule("greedy", epsilon=0.3, tie_rule="first")
    assert make_condition("H-GR-AMB", {"model_babbling": {"rule": "softmax", "temperature": 0.5}}).model_babbling == \
        Rule("softmax", temperature=0.5)
    assert make_condition("H-P-AMB", {"model_babbling": "softmax", "model_babbling.temperature": 2}).model_babbling == \
        Rule("softmax", temperature=2.0)
    assert make_condition("H-P-AMB", {"model_babbling": Rule("greedy", tie_rule="random")}).model_babbling == \
        Rule("greedy", epsilon=0.1, tie_rule="random")
    # switching rule starts from the new rule's defaults, not the old rule's values
    eps = make_condition("H-GR-AMB", {"model_babbling.epsilon": 0.4})
    assert with_overrides(eps, {"model_babbling": "proportional"}).model_babbling == Rule("proportional", epsilon=0.1)
    # a Condition takes the same forms
    assert Condition("x", model_babbling={"rule": "greedy", "epsilon": 0.3}).model_babbling == \
        Condition("x", model_babbling=Rule("greedy", epsilon=0.3)).model_babbling


def test_unknown_condition_lists_the_known_ones():
    with pytest.raises(KeyError, match="H-P-AMB-CTC"):
        make_condition("H-AMB")


@pytest.mark.parametrize("overrides,match", [
    ({"noise": 0.02}, "unknown condition field 'noise'"),
    ({"interest_measure": {"k": 2.5}}, r"'interest_measure.k' \(interest_measure 'local'\) must be an integer"),
    ({"interest_measure.k": True}, "'interest_measure.k' .* must be an integer"),
    ({"interest_measure.k": 0}, "'interest_measure.k' .* must be at least 1"),
    ({"interest_measure.rate": 0}, "'interest_measure.rate' .* must be at least 1"),
    ({"interest_measure.window": 0}, "'interest_measure.window' .* must be at least 1"),
    ({"interest_measure.floor": -0.1}, "'interest_measure.floor' .* must be finite and >= 0"),
    ({"model_babbling.epsilon": "0.1"}, "'model_babbling.epsilon' .* must be a number"),
    ({"model_babbling.epsilon": 1.5}, r"'model_babbling.epsilon' \(model_babbling 'proportional'\) is a probability"),
    ({"model_babbling": {"rule": "softmax", "temperature": 0}}, "'model_babbling.temperature' .* must be finite and > 0"),
    ({"model_babbling": {"rule": "greedy", "tie_rule": "buffered"}},
     "'model_babbling.tie_rule' .* must be one of first, random"),
    ({"model_babbling.tie_rule": "random"},
     r"'model_babbling.tie_rule' is not a parameter of model_babbling 'proportional' \(its parameters: epsilon\)"),
    ({"model_babbling": {"rule": "random", "epsilon": 0.2}}, r"not a parameter of model_babbling 'random' \(its parameters: none\)"),
    ({"model_babbling": {"epsilon": 0.2, "model_babbling.epsilon": 0.3}}, "not a parameter"),
    ({"model_babbling": {"epsilon": 0.2}, "model_babbling.epsilon": 0.3}, "'model_babbling.epsilon' is given twice"),
    ({"model_babbling": 3}, "'model_babbling' must be a rule: its name, or a table"),
    ({"model_babbling": {"rule": 3}}, "'model_babbling': a table names its rule"),
    ({"tool_choice": {"rule": "curiosity", "uniform_probability": -0.1}}, "'tool_choice.uniform_probability' .* is a probability"),
    ({"tool_choice.query": "swapped"}, "'tool_choice.query' .* must be one of tiled, direct"),
    ({"nn_tie_rule": "last"}, "'nn_tie_rule' must be one of buffered, random, first"),
    ({"tie_rule": "first"}, "split by place: use nn_tie_rule"),
    ({"motor_storage": "raw"}, "'motor_storage' must be one of sent, clipped"),
    ({"flat_outputs": 25}, "'flat_outputs' must be a string"),
    ({"nn_buffer": 0}, "'nn_buffer' must be at least 1"),
    ({"model_babbling": "boltzmann"}, "'model_babbling' must be one of random, proportional, "
                                      "greedy, softmax"),
    ({"interest_measure": "lp"}, "'interest_measure' must be one of local, global"),
    ({"architecture": "deep"}, "'architecture'"),
    ({"tool_choice": "best"}, "'tool_choice' must be one of competence, curiosity, interest_greedy"),
    ({"motor_babbling": 1}, "'motor_babbling' must be true or false"),
    ({"motor_babbling": True}, "needs architecture 'flat'"),
    ({"bootstrap": -1}, "'bootstrap' must be >= 0"),
    ({"noise_ratio": float("nan")}, "'noise_ratio' must be finite"),
    ({"name": "X"}, "'name' cannot be overridden"),
    ({"color.x": 1}, "unknown condition field 'color.x'"),
])
def test_bad_overrides_name_the_key(overrides, match):
    with pytest.raises(ValueError, match=match):
        make_condition("H-P-AMB", overrides)


@pytest.mark.parametrize("flat,where", [
    ("k", "interest_measure.k"), ("competence_window", "interest_measure.window"),
    ("interest_rate", "interest_measure.rate"), ("competence_floor", "interest_measure.floor"),
    ("epsilon", "model_babbling.epsilon"), ("babbling_tie_rule", "model_babbling.tie_rule"),
    ("ctc_uniform_probability", "tool_choice.uniform_probability"), ("ctc_epsilon", "tool_choice.epsilon"),
    ("tool_tie_rule", "tool_choice.tie_rule"), ("tool_query", "tool_choice.query")])
def test_the_flat_names_of_a_rules_parameters_point_to_the_rule(flat, where):
    # trials still record them so (results/ and the analysis read them); as input they
    # say where the parameter is now
    with pytest.raises(ValueError, match=f"'{flat}' is a parameter of the .* rule: give it as '{where}'"):
        make_condition("H-P-AMB", {flat: 1})


def test_overrides_must_be_a_table():
    with pytest.raises(ValueError, match="table"):
        make_condition("H-P-AMB", [("k", 3)])


def test_direct_construction_is_validated():
    with pytest.raises(ValueError, match="interest_measure.rate"):
        Condition("mine", interest_measure=Rule("local", rate=0))
    with pytest.raises(ValueError, match="nn_buffer"):
        Condition("mine", nn_buffer=0)
