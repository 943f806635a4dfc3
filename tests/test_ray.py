"""The Ray executor on a local Ray instance (2 CPUs) gives the same trial files as the
process pool, and reports a failing trial without stopping the others."""
import json
import os
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from hacob_mj import trial_log  # noqa: E402
from hacob_mj.experiment import suite as S  # noqa: E402
from hacob_mj.experiment.worker import learner_trial  # noqa: E402
from hacob_mj.experiment.suite_file import load_suite  # noqa: E402


def learner_unless_seed_2(task, on_progress):
    if task.seed == 2:
        raise RuntimeError("seed 2 fails on purpose")
    return learner_trial(task, on_progress)


SUITE = '''world = "planar_tools_kinematic"
iterations = 120
trials = {trials}
conditions = ["F-RmB", "H-P-AMB", "H-P-AMB-CTC",
              {{ name = "H-P-AMB", label = "H-P-AMB-eps", overrides = {{ model_babbling = {{ epsilon = 0.3 }} }} }}]
'''


def files(out):
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(Path(out).glob("*/trial-*.npz"))
            if not p.name.endswith(".summary.npz")}


def test_ray_gives_the_same_files_as_the_process_pool(tmp_path, monkeypatch):
    (tmp_path / "pool.toml").write_text(SUITE.format(trials=2))
    (tmp_path / "ray.toml").write_text(SUITE.format(trials="[0, 1, 2]"))
    quiet = {"progress": False, "echo": lambda text: None}
    pool = S.run_suite(load_suite(tmp_path / "pool.toml"), tmp_path / "pool", workers=2, **quiet)
    assert pool.ok and pool.done == 8

    # the Ray workers import this module to find the trial function
    here = str(Path(__file__).resolve().parent)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [here, os.environ.get("PYTHONPATH")])))
    assert not ray.is_initialized()
    out = tmp_path / "ray"
    outcome = S.run_suite(load_suite(tmp_path / "ray.toml"), out, workers=2, executor="ray",
                          trial_ref=f"{learner_unless_seed_2.__module__}:learner_unless_seed_2", **quiet)
    assert not ray.is_initialized()  # the local instance it started is shut down

    assert outcome.done == 8 and len(outcome.failed) == 4
    assert all("RuntimeError: seed 2 fails on purpose" in r["error"] for _, r in outcome.failed)
    assert files(out) == files(tmp_path / "pool")
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["executor"] == "ray" and manifest["counts"] == {"done": 8, "failed": 4}
    assert trial_log.load(out / "H-P-AMB-eps/trial-1.npz").meta["config"]["epsilon"] == 0.3

    # the process pool, resuming into the same folder, finds the Ray files complete
    again = S.run_suite(load_suite(tmp_path / "pool.toml"), out, workers=2, **quiet)
    assert again.ok and (again.reused, again.done) == (8, 0)
