"""Suite files: the schema, the shipped suites, and every error (named file and key)."""
import re

import pytest

from hacob_mj.experiment import suite_file
from hacob_mj.agent.conditions import CONDITIONS
from hacob_mj.paths import tasks_dir

SIX = ["F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC"]


def write(tmp_path, text, name="mine.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


BASE = 'world = "planar_tools_kinematic"\niterations = 50\ntrials = 2\n'


def test_shipped_suites():
    assert {"cogsci2016", "quick", "smoke"} <= set(suite_file.suite_names())
    paper = suite_file.load_suite("cogsci2016")
    assert (paper.world, paper.iterations, paper.seeds) == ("planar_tools", 100_000, tuple(range(100)))
    assert [c.name for c in paper.conditions] == SIX == [c.label for c in paper.conditions]
    quick = suite_file.load_suite("quick")
    assert (quick.iterations, len(quick.seeds), [c.name for c in quick.conditions]) == (5000, 2, SIX)
    smoke = suite_file.load_suite("smoke")
    assert len(smoke.seeds) == 1 and smoke.iterations <= 1000 and [c.name for c in smoke.conditions] == SIX
    assert paper.path == tasks_dir() / "cogsci2016.toml"


def test_full_schema_labels_overrides_and_seed_list(tmp_path):
    path = write(tmp_path, '''
description = "sensitivity of H-P-AMB to k"
world = "planar_tools_kinematic"
iterations = 200
trials = [3, 0, 11]
conditions = [
  "F-RmB",
  { name = "H-P-AMB" },
  { name = "H-P-AMB", label = "H-P-AMB-k5", overrides = { interest_measure = { k = 5 }, model_babbling.epsilon = 0.2 } },
  { name = "H-P-AMB", label = "H-SM-AMB-T0.05", overrides = { model_babbling = { rule = "softmax", temperature = 0.05 } } },
]
''')
    s = suite_file.load_suite(str(path))
    assert s.name == "mine" and s.description.startswith("sensitivity")
    assert s.seeds == (3, 0, 11) and s.seeds_explicit
    assert [(c.label, c.name, c.overrides) for c in s.conditions] == [
        ("F-RmB", "F-RmB", {}), ("H-P-AMB", "H-P-AMB", {}),
        ("H-P-AMB-k5", "H-P-AMB", {"interest_measure": {"k": 5}, "model_babbling": {"epsilon": 0.2}}),
        ("H-SM-AMB-T0.05", "H-P-AMB", {"model_babbling": {"rule": "softmax", "temperature": 0.05}})]
    assert s.with_trials(2).seeds == (3, 0)
    with pytest.raises(ValueError, match="lists only 3 seeds"):
        s.with_trials(4)
    assert s.with_iterations(7).iterations == 7
    with pytest.raises(ValueError, match="--iterations"):
        s.with_iterations(0)


def test_array_of_tables_form_and_counted_trials(tmp_path):
    path = write(tmp_path, BASE + '[[conditions]]\nname = "H-RMB"\n[[conditions]]\nname = "H-RMB"\n'
                 'label = "H-RMB-noisy"\noverrides = { noise_ratio = 0.05 }\n')
    s = suite_file.load_suite(path)
    assert [c.label for c in s.conditions] == ["H-RMB", "H-RMB-noisy"]
    assert s.seeds == (0, 1) and s.with_trials(5).seeds == tuple(range(5))


@pytest.mark.parametrize("body, key, problem", [
    (BASE + 'conditions = ["F-RmB"\n', None, "malformed TOML"),
    (BASE + 'conditions = ["F-RmB"]\nseeds = 3\n', "seeds", "unknown key"),
    ('iterations = 5\ntrials = 1\nconditions = ["F-RmB"]\n', "world", "missing"),
    (BASE.replace("planar_tools_kinematic", "no_such_world") + 'conditions = ["F-RmB"]\n', "world", "unknown world 'no_such_world'"),
    (BASE.replace("50", "0") + 'conditions = ["F-RmB"]\n', "iterations", "positive integer"),
    (BASE.replace("50", "5.5") + 'conditions = ["F-RmB"]\n', "iterations", "positive integer"),
    (BASE.replace("50", "true") + 'conditions = ["F-RmB"]\n', "iterations", "positive integer"),
    (BASE.replace("trials = 2", "trials = 0") + 'conditions = ["F-RmB"]\n', "trials", "positive number"),
    (BASE.replace("trials = 2", "trials = []") + 'conditions = ["F-RmB"]\n', "trials", "must not be empty"),
    (BASE.replace("trials = 2", "trials = [1, -2]") + 'conditions = ["F-RmB"]\n', r"trials\[1\]", "non-negative"),
    (BASE.replace("trials = 2", "trials = [1, 1]") + 'conditions = ["F-RmB"]\n', "trials", "repeated seeds"),
    (BASE + 'conditions = []\n', "conditions", "non-empty list"),
    (BASE + 'conditions = ["F-RmB", "H-XX"]\n', r"conditions\[1\]\.name", "unknown condition 'H-XX'"),
    (BASE + 'conditions = [3]\n', r"conditions\[0\]", "condition name or a table"),
    (BASE + 'conditions = [{ label = "x" }]\n', r"conditions\[0\]\.name", "missing"),
    (BASE + 'conditions = [{ name = "H-RMB", colour = 1 }]\n', r"conditions\[0\]\.colour", "unknown key"),
    (BASE + 'conditions = ["H-RMB", "H-RMB"]\n', r"conditions\[1\]\.label", "already used"),
    (BASE + 'conditions = [{ name = "H-RMB", label = "../up" }]\n', r"conditions\[0\]\.label", "folder name"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = 3 }]\n', r"conditions\[0\]\.overrides", "table"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { bootstrap = 5, kk = 1 } }]\n',
     r"conditions\[0\]\.overrides\.kk", "kk"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { interest_measure = { window = 9, k = "x" } } }]\n',
     r"conditions\[0\]\.overrides\.interest_measure\.k", "'interest_measure.k' .*must be an integer"),
    (BASE + 'conditions = [{ name = "H-P-AMB", overrides = { model_babbling.epsilon = 1.5 } }]\n',
     r"conditions\[0\]\.overrides\.model_babbling\.epsilon", "probability"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { model_babbling = { rule = "softmax", temprature = 1.0 } } }]\n',
     r"conditions\[0\]\.overrides\.model_babbling\.temprature",
     r"'model_babbling.temprature' is not a parameter of model_babbling 'softmax' \(its parameters: temperature\)"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { model_babbling.epsilon = 0.2 } }]\n',
     r"conditions\[0\]\.overrides\.model_babbling\.epsilon",
     r"is not a parameter of model_babbling 'random' \(its parameters: none\)"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { epsilon = 0.2 } }]\n',
     r"conditions\[0\]\.overrides\.epsilon", r"parameter of the model_babbling rule: give it as 'model_babbling.epsilon'"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { interest_measure = { floor = nan } } }]\n',
     r"conditions\[0\]\.overrides\.interest_measure\.floor", "finite"),
    (BASE + 'conditions = [{ name = "H-RMB", overrides = { noise_ratio = nan } }]\n',
     r"conditions\[0\]\.overrides\.noise_ratio", "finite"),
])
def test_every_error_names_the_file_and_the_key(tmp_path, body, key, problem):
    path = write(tmp_path, body)
    with pytest.raises(ValueError) as info:
        suite_file.load_suite(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    if key is not None:
        assert re.search(rf": {key}: ", message), message
    assert re.search(problem, message), message


def test_an_override_valid_alone_but_not_together_names_the_table(tmp_path):
    calls = []

    def check(name, overrides):
        calls.append(dict(overrides))
        if len(overrides) > 1:
            raise ValueError("a and b cannot be set together")

    path = write(tmp_path, BASE + 'conditions = [{ name = "H-RMB", overrides = { a = 1, b = 2 } }]\n')
    with pytest.raises(ValueError, match=r"conditions\[0\]\.overrides: a and b cannot"):
        suite_file.load_suite(path, check_condition=check)
    assert calls == [{"a": 1, "b": 2}, {"a": 1}, {"b": 2}]


def test_unknown_suite_name_and_missing_path(tmp_path):
    with pytest.raises(KeyError, match="unknown suite 'nope'.*quick"):
        suite_file.load_suite("nope")
    with pytest.raises(FileNotFoundError, match="absent.toml"):
        suite_file.load_suite(str(tmp_path / "absent.toml"))


def test_conditions_named_by_the_learner():
    assert list(CONDITIONS)[:7] == SIX[:2] + ["F-RGB-all"] + SIX[2:]


def test_list_command_shows_worlds_conditions_suites(capsys):
    from hacob_mj.cli import main
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for word in ("planar_tools_kinematic", "H-P-AMB-CTC", "cogsci2016", "quick", "smoke"):
        assert word in out
    assert "INVALID" not in out


def test_seed_slices_parse_and_restrict_the_suite():
    from hacob_mj.seeds import format_seeds, parse_seeds
    assert parse_seeds("10-19") == tuple(range(10, 20)) and parse_seeds(" 0, 5,7-8 ") == (0, 5, 7, 8)
    assert format_seeds((9, 0, 1, 2, 5, 7, 8)) == "0-2, 5, 7-9"
    for text, message in (("", "give seeds as A-B"), ("10-", "'10-' is not a seed"), ("-1", "'-1' is not a seed"),
                          ("4-2", "runs backwards"), ("1-3,3", "seed(s) 3 given twice"),
                          ("0-100000", "more than 100000 seeds")):
        with pytest.raises(ValueError, match=re.escape(message)):
            parse_seeds(text)
    paper = suite_file.load_suite("cogsci2016")
    assert paper.with_seeds(parse_seeds("50-59")).seeds == tuple(range(50, 60))
    assert paper.with_seeds((7, 3)).seeds == (3, 7)                     # in the suite's order
    with pytest.raises(ValueError, match=r"has no seed 100-101 \(its seeds: 0-99"):
        paper.with_seeds(parse_seeds("98-101"))
