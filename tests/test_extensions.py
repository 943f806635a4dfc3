"""A world and a curiosity rule from outside the package, named by import path, through a
2-worker suite and a Ray suite: the module is docs/extending.md's example, as it stands,
written to a folder that only PYTHONPATH (and the driver's sys.path) points to."""
import os
import re
from pathlib import Path

import numpy as np
import pytest

from hacob_mj import envs
from hacob_mj import trial_log
from hacob_mj.analysis.trial_measures import load_summaries
from hacob_mj.experiment.suite import run_suite
from hacob_mj.experiment.suite_file import SuiteError, load_suite
from hacob_mj.experiment.trial import run_trial

DOC = Path(__file__).resolve().parents[1] / "docs" / "extending.md"
WORLD, CONDITION = "mylab_ext:MirroredArm", "mylab_ext:CURIOUS"
SUITE = f'''world = "{WORLD}"
iterations = 60
trials = {{trials}}
conditions = ["{CONDITION}", "H-P-AMB",
              {{{{ name = "{CONDITION}", label = "curious-k3", overrides = {{{{ interest_measure.k = 3 }}}} }}}}]
'''
QUIET = {"progress": False, "echo": lambda text: None}


def example_module() -> str:
    blocks = [b for b in re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
              if b.startswith("# mylab_ext.py")]
    assert len(blocks) == 1
    return blocks[0]


@pytest.fixture
def outside(tmp_path, monkeypatch):
    folder = tmp_path / "lab"
    folder.mkdir()
    (folder / "mylab_ext.py").write_text(example_module())
    monkeypatch.syspath_prepend(str(folder))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(folder), os.environ.get("PYTHONPATH")])))
    return tmp_path


def files(out):
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(Path(out).glob("*/trial-*.npz"))
            if not p.name.endswith(".summary.npz")}


def test_the_imported_world_and_condition(outside):
    world = envs.load(WORLD)
    assert world.name == WORLD and envs.spec(WORLD).name == WORLD and WORLD not in envs.names()
    M = np.random.default_rng(0).uniform(-1, 1, (200, 12))
    mirrored = M.copy()
    mirrored[:, [0, 1, 8]] *= -1
    kinematic = envs.load("planar_tools_kinematic")
    np.testing.assert_array_equal(world.execute_batch(M), kinematic.execute_batch(mirrored))
    assert not np.array_equal(world.execute_batch(M), kinematic.execute_batch(M))
    log = run_trial(WORLD, CONDITION, 100, 4).log
    assert log.meta["env"] == WORLD and log.meta["condition"] == CONDITION
    assert log.meta["config"]["model_babbling"] == "greedy" and log.meta["config"]["k"] == 10
    # the measures find the world's spec again from the file
    log.save(outside / "t" / "trial-4.npz")
    (summary,), bad = load_summaries([outside / "t" / "trial-4.npz"])
    assert not bad and summary.env == WORLD and summary.n == 200


def test_a_two_worker_suite_and_a_ray_suite_on_them(outside):
    (outside / "pool.toml").write_text(SUITE.format(trials=2))
    suite = load_suite(outside / "pool.toml")
    assert [c.label for c in suite.conditions] == ["CURIOUS", "H-P-AMB", "curious-k3"]
    pool = run_suite(suite, outside / "pool", workers=2, **QUIET)
    assert pool.ok and pool.done == 6, pool.failed
    got = files(outside / "pool")
    assert sorted(got) == [f"{label}/trial-{s}.npz" for label in ("CURIOUS", "H-P-AMB", "curious-k3") for s in (0, 1)]
    # the workers' trials are the trial run here (the suite records the label it gave)
    here = run_trial(WORLD, CONDITION, 60, 1).log
    here.meta["label"] = "CURIOUS"
    here.save(outside / "here.npz")
    assert got["CURIOUS/trial-1.npz"] == (outside / "here.npz").read_bytes()
    meta = trial_log.load(outside / "pool" / "curious-k3" / "trial-0.npz").meta
    assert (meta["env"], meta["condition"], meta["label"], meta["config"]["k"]) == (WORLD, CONDITION, "curious-k3", 3)
    # resumable: the plan knows its own files
    again = run_suite(suite, outside / "pool", workers=2, **QUIET)
    assert (again.reused, again.done) == (6, 0)

    pytest.importorskip("ray")
    ray_run = run_suite(suite, outside / "ray", workers=2, executor="ray", **QUIET)
    assert ray_run.ok and ray_run.done == 6, ray_run.failed
    assert files(outside / "ray") == got


def test_a_world_registered_at_run_time_is_refused_before_running(tmp_path, monkeypatch):
    from hacob_mj.envs import registry
    monkeypatch.setitem(registry._WORLDS, "my_world", registry._WORLDS["planar_tools_kinematic"])
    (tmp_path / "s.toml").write_text('world = "my_world"\niterations = 5\ntrials = 1\nconditions = ["H-RMB"]\n')
    suite = load_suite(tmp_path / "s.toml")            # known here ...
    with pytest.raises(ValueError, match="registered in this process.*import path"):
        run_suite(suite, tmp_path / "out", **QUIET)     # ... not in the workers
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("world,condition,match", [
    ("nope_mod:World", "H-RMB", r"world: world 'nope_mod:World': cannot import 'nope_mod'.*PYTHONPATH"),
    ("hacob_mj.envs:nope", "H-RMB", r"world: world 'hacob_mj.envs:nope': 'hacob_mj.envs' has no 'nope'"),
    ("hacob_mj.envs:_BUILTIN", "H-RMB", r"world: world 'hacob_mj.envs:_BUILTIN' must name a callable"),
    ("planar_tools_kinematic", "hacob_mj.envs:WorldSpec", r"conditions\[0\].*must name a Condition"),
    ("planar_tools_kinematic", "nope_mod:X", r"conditions\[0\].*cannot import 'nope_mod'"),
])
def test_bad_import_paths_are_named_when_the_suite_is_read(tmp_path, world, condition, match):
    (tmp_path / "s.toml").write_text(f'world = "{world}"\niterations = 5\ntrials = 1\nconditions = ["{condition}"]\n')
    with pytest.raises(SuiteError, match=match):
        load_suite(tmp_path / "s.toml")
