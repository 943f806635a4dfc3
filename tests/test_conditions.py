"""The six conditions, the 2016 code's unused options, the specification's constants as defaults,
what a trial records, and override validation."""
import dataclasses

import pytest

from hacob_mj.agent.conditions import CONDITIONS, Condition, make_condition

PAPER = ["F-RmB", "F-RGB", "F-RGB-all", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC"]


def test_the_six_conditions_of_the_paper_and_the_texts_f_rgb():
    assert list(CONDITIONS) == PAPER + ["H-SM-AMB", "H-P-AMB-GTC", "H-P-AMB-global"]
    assert CONDITIONS["F-RGB"].flat_outputs == "spec" and CONDITIONS["F-RGB-all"].flat_outputs == "all"
    assert dataclasses.replace(CONDITIONS["F-RGB-all"], name="F-RGB", flat_outputs="spec") == CONDITIONS["F-RGB"]
    table = {name: (c.architecture, c.motor_babbling, c.model_babbling, c.tool_choice)
             for name, c in CONDITIONS.items()}
    assert table["F-RmB"][:2] == ("flat", True)
    assert table["F-RGB"][:2] == ("flat", False)
    assert table["H-RMB"] == ("hierarchical", False, "random", "competence")
    assert table["H-P-AMB"] == ("hierarchical", False, "proportional", "competence")
    assert table["H-GR-AMB"] == ("hierarchical", False, "greedy", "competence")
    assert table["H-P-AMB-CTC"] == ("hierarchical", False, "proportional", "curiosity")
    assert {CONDITIONS[name].interest_measure for name in PAPER} == {"local"}


def test_the_2016_codes_unused_options_each_change_one_rule_of_h_p_amb():
    base = CONDITIONS["H-P-AMB"]
    for name, field, value in (("H-SM-AMB", "model_babbling", "softmax"),
                               ("H-P-AMB-GTC", "tool_choice", "interest_greedy"),
                               ("H-P-AMB-global", "interest_measure", "global")):
        assert CONDITIONS[name] == dataclasses.replace(base, name=name, **{field: value})


def test_recorded_configuration_is_every_field():
    keys = ["name", "architecture", "motor_babbling", "model_babbling", "tool_choice", "noise_ratio",
            "k", "competence_window", "interest_rate", "epsilon", "ctc_uniform_probability",
            "ctc_epsilon", "bootstrap", "competence_floor", "flat_outputs", "nn_tie_rule", "nn_buffer",
            "babbling_tie_rule", "tool_tie_rule", "tool_query", "motor_storage", "interest_measure"]
    for c in CONDITIONS.values():
        assert list(c.as_dict()) == keys and c.as_dict() == dataclasses.asdict(c)
    assert CONDITIONS["H-P-AMB-global"].as_dict()["interest_measure"] == "global"


def test_design_constants_are_the_defaults():
    for c in CONDITIONS.values():
        assert (c.noise_ratio, c.k, c.competence_window, c.interest_rate, c.epsilon,
                c.ctc_uniform_probability, c.ctc_epsilon, c.bootstrap, c.competence_floor,
                c.nn_buffer) == (0.01, 20, 200, 200, 0.1, 0.1, 0.1, 100, 0.1, 200)


def test_the_2016_semantics_are_the_defaults():
    # docs/model.md#the-learner: ties as the 2016 code broke them, the tiled tool query, the motor
    # vector stored as sent; F-RGB's goal space as run (the world spec's flat_spaces)
    for c in CONDITIONS.values():
        assert (c.nn_tie_rule, c.babbling_tie_rule, c.tool_tie_rule, c.tool_query,
                c.motor_storage) == ("buffered", "first", "first", "tiled", "sent")


def test_overrides_replace_fields_and_keep_types():
    c = make_condition("H-P-AMB", {"nn_tie_rule": "first", "epsilon": 0, "k": 10, "bootstrap": 0})
    assert (c.nn_tie_rule, c.epsilon, c.k, c.bootstrap, c.name) == ("first", 0.0, 10, 0, "H-P-AMB")
    assert isinstance(c.epsilon, float)
    assert make_condition("F-RGB") == CONDITIONS["F-RGB"]
    assert make_condition("F-RGB", {}) == CONDITIONS["F-RGB"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.k = 3


def test_unknown_condition_lists_the_known_ones():
    with pytest.raises(KeyError, match="H-P-AMB-CTC"):
        make_condition("H-AMB")


@pytest.mark.parametrize("overrides,match", [
    ({"noise": 0.02}, "unknown condition field 'noise'"),
    ({"k": 2.5}, "'k' must be an integer"),
    ({"k": True}, "'k' must be an integer"),
    ({"k": 0}, "'k' must be at least 1"),
    ({"epsilon": "0.1"}, "'epsilon' must be a number"),
    ({"epsilon": 1.5}, "'epsilon' is a probability"),
    ({"ctc_uniform_probability": -0.1}, "'ctc_uniform_probability' is a probability"),
    ({"nn_tie_rule": "last"}, "'nn_tie_rule' must be one of buffered, random, first"),
    ({"tie_rule": "first"}, "split by place: use nn_tie_rule"),
    ({"babbling_tie_rule": "buffered"}, "'babbling_tie_rule' must be one of first, random"),
    ({"tool_query": "swapped"}, "'tool_query' must be one of tiled, direct"),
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
    ({"competence_floor": -0.1}, "'competence_floor'"),
    ({"name": "X"}, "'name' cannot be overridden"),
])
def test_bad_overrides_name_the_key(overrides, match):
    with pytest.raises(ValueError, match=match):
        make_condition("H-P-AMB", overrides)


def test_overrides_must_be_a_table():
    with pytest.raises(ValueError, match="table"):
        make_condition("H-P-AMB", [("k", 3)])


def test_direct_construction_is_validated():
    with pytest.raises(ValueError, match="interest_rate"):
        Condition("mine", interest_rate=0)
