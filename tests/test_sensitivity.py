"""The sensitivity table: a trial's variant read from its configuration and world, each
variant against the baseline, and its section in the report; the suites that run them."""
import numpy as np
import pytest

from hacob_mj.agent.conditions import make_condition
from hacob_mj.analysis.report import analyze
from hacob_mj.analysis.sensitivity import load, table, variant
from hacob_mj.analysis.synthetic import synthetic_log, waves_codes
from hacob_mj.experiment.suite_file import load_suite

N = 12_100
KIN = "planar_tools_kinematic"


def write(root, label, condition, overrides=None, env=KIN, seeds=(0, 1, 2), waves=True):
    for seed in seeds:
        codes = waves_codes(N, 1500, 5000 + 100 * seed, seed=seed) if waves else np.zeros(N, int)
        log = synthetic_log(codes, env=env, condition=condition, seed=seed)
        log.meta["config"] = make_condition(condition, overrides).as_dict()
        if label != condition:
            log.meta["label"] = label
        log.save(root / label / f"trial-{seed}.npz")


@pytest.fixture(scope="module")
def sens(tmp_path_factory):
    root = tmp_path_factory.mktemp("sens")
    write(root, "H-P-AMB", "H-P-AMB")
    write(root, "H-P-AMB+nn_tie_rule=random", "H-P-AMB", {"nn_tie_rule": "random"}, waves=False)
    write(root, "H-P-AMB+noise_ratio=0.02", "H-P-AMB", {"noise_ratio": 0.02})
    write(root, "F-RGB", "F-RGB", waves=False)
    write(root, "F-RGB-all", "F-RGB-all", waves=False)
    write(root, "unclipped-H-P-AMB", "H-P-AMB", env="planar_tools_kinematic_unclipped")
    return root


def test_variants_are_read_from_the_trials(sens):
    trials = load(sens)
    got = sorted({variant(t, KIN) for t in trials})
    assert got == [("F-RGB", "baseline"), ("F-RGB", "flat_outputs=all"), ("H-P-AMB", "baseline"),
                   ("H-P-AMB", "nn_tie_rule=random"), ("H-P-AMB", "noise_ratio=0.02"),
                   ("H-P-AMB", "world=planar_tools_kinematic_unclipped")]


def test_each_variant_is_tested_against_its_baseline(sens):
    t = table(load(sens), KIN)
    rows = {(r["condition"], r["variant"]): r for r in t["rows"]}
    base, ties = rows[("H-P-AMB", "baseline")], rows[("H-P-AMB", "nn_tie_rule=random")]
    assert base["waves_valid"] == 3 and ties["waves_valid"] == 0 and "vs_baseline" not in base
    assert ties["vs_baseline"]["waves_fisher_p"] == pytest.approx(0.1)    # 3/3 against 0/3, Fisher exact
    assert rows[("H-P-AMB", "noise_ratio=0.02")]["vs_baseline"]["waves_fisher_p"] == 1.0
    assert t["variants"][0] == "baseline" and t["iterations"] == N - 100


def test_the_report_carries_the_sensitivity_table_and_figure(sens, tmp_path):
    main = tmp_path / "main"
    write(main, "H-P-AMB", "H-P-AMB", seeds=(0, 1))
    report = analyze(main, tmp_path / "out", sensitivity=sens)
    assert report["sensitivity"]["source"] == str(sens)
    assert (tmp_path / "out" / "sensitivity.png").stat().st_size > 10_000
    md = (tmp_path / "out" / "report.md").read_text()
    assert "## Sensitivity" in md and "| H-P-AMB | nn_tie_rule=random | 3 | 0 [0, 56] | 0.1 |" in md
    write(tmp_path / "odd", "H-P-AMB", "H-P-AMB", seeds=(0,))
    short = synthetic_log(np.zeros(5100, int), condition="H-P-AMB", seed=4)
    short.save(tmp_path / "odd" / "H-P-AMB" / "trial-4.npz")
    with pytest.raises(ValueError, match="different lengths"):
        analyze(main, tmp_path / "out2", sensitivity=tmp_path / "odd")
    assert not (tmp_path / "out2").exists()            # refused before the long work


@pytest.mark.parametrize("name", ["sensitivity", "sensitivity_unclipped"])
def test_the_sensitivity_suites_vary_one_thing_each(name):
    suite = load_suite(name)
    assert suite.iterations == 30_000 and len(suite.seeds) == 20
    for c in suite.conditions:
        assert len(c.overrides) <= 1 and (c.label == c.name) == (not c.overrides)


def test_several_folders_are_read_as_their_union_and_a_trial_twice_is_refused(sens, tmp_path):
    """The DMP dimension reads its pydmps2014 rows from another study's folders: the
    trials of every folder, each once; the report names every folder."""
    other = tmp_path / "other"
    write(other, "dmp-H-P-AMB", "H-P-AMB", env="planar_tools_kinematic_explauto2016", seeds=(0, 1))
    trials = load([sens, other])
    assert len(trials) == len(load(sens)) + 2
    rows = {(r["condition"], r["variant"]): r for r in table(trials, KIN)["rows"]}
    assert rows[("H-P-AMB", "dmp=explauto2016")]["trials"] == 2         # the report's world, another DMP set
    main = tmp_path / "main"
    write(main, "H-P-AMB", "H-P-AMB", seeds=(0, 1))
    report = analyze(main, tmp_path / "out", sensitivity=[sens, other], figures=False)
    assert report["sensitivity"]["source"] == [str(sens), str(other)]
    md = (tmp_path / "out" / "report.md").read_text()
    assert f"trials from `{sens}`, `{other}`" in md
    # the DMP dimension side by side: the baseline's set first (3 trials, all meet the
    # criteria), then explauto2016's (2 trials, all meet them: waves codes)
    assert "Per set: `forestier2017` (the baseline's), `explauto2016`." in md
    assert "| H-P-AMB | 3 / 2 | 100 / 100 |" in md and "| F-RGB |" not in md.split("**The DMP set.**")[1]
    with pytest.raises(ValueError, match="the same trial as"):
        load([sens, sens / "H-P-AMB"])
    with pytest.raises(FileNotFoundError, match="nothing does not exist"):
        load([sens, tmp_path / "nothing"])
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="no trial files or summaries under the sensitivity folder .*empty"):
        load([sens, tmp_path / "empty"])


def test_a_dmp_variant_is_the_same_world_under_another_dmp_set():
    from hacob_mj.envs import split_dmp_world_name
    assert split_dmp_world_name("planar_tools_kinematic") == ("planar_tools_kinematic", "forestier2017")
    assert split_dmp_world_name("planar_tools_kinematic_pydmps2014") == ("planar_tools_kinematic", "pydmps2014")
    assert split_dmp_world_name("planar_tools_kinematic_unclipped_explauto2016") == \
        ("planar_tools_kinematic_unclipped", "explauto2016")
    from hacob_mj.envs.registry import dmp_world_name
    for name in ("planar_tools", "arm3d_tools", "planar_tools_kinematic_unclipped"):
        for dmp in ("forestier2017", "pydmps2014", "explauto2016"):
            assert split_dmp_world_name(dmp_world_name(name, dmp)) == (name, dmp)
