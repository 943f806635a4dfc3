"""models/ and tasks/ are found from a source checkout and from a built package (wheel),
whatever else lies beside the package."""
import subprocess
import sys
from pathlib import Path

from hacob_mj import paths

ROOT = Path(__file__).resolve().parents[1]


def test_checkout_finds_top_level_folders():
    assert paths.models_dir() == ROOT / "models"
    assert paths.tasks_dir() == ROOT / "tasks"
    assert paths.model_path("planar_tools.xml").is_file()


def test_built_package_carries_and_finds_its_data(tmp_path):
    # what the wheel contains: setup.py's build_py copies models/ and tasks/ into _data/
    subprocess.run([sys.executable, "setup.py", "-q", "build_py", "--build-lib", str(tmp_path)],
                   cwd=ROOT, check=True, capture_output=True)
    data = tmp_path / "hacob_mj" / "_data"
    assert {p.name for p in (data / "models").iterdir()} >= {"planar_tools.xml", "arm3d_tools.xml"}
    assert {p.stem for p in (data / "tasks").glob("*.toml")} >= {"cogsci2016", "quick", "smoke"}
    assert (tmp_path / "hacob_mj" / "analysis" / "waves_bias.json").is_file()   # the report's bias column
    assert (tmp_path / "hacob_mj" / "reference" / "authors.npz").is_file()      # hacob-mj fidelity
    # stray folders of the same names beside the package (as in a site-packages) are not
    # mistaken for its data
    for stray in ("models", "tasks"):
        (tmp_path / stray).mkdir()
        (tmp_path / stray / "planar_tools.xml").write_text("<not a model/>")
    code = ("import hacob_mj.paths as p, hacob_mj.experiment.suite_file as r; "
            "print(p.models_dir()); print(p.model_path('planar_tools.xml')); print(r.load_suite('quick').world)")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env={"PYTHONPATH": str(tmp_path)},
                         check=True, capture_output=True, text=True).stdout.split()
    assert out[0] == str(data / "models") and out[2] == "planar_tools"


def test_missing_model_is_named():
    import pytest
    with pytest.raises(FileNotFoundError, match="nope.xml"):
        paths.model_path("nope.xml")
