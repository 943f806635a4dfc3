"""The committed studies hold what their documented commands need on a fresh clone."""
import re

from scripts_path import ROOT

SKIP = re.compile(r"--skip-summarized\s+(results/[\w./-]+)")


def test_every_folder_a_documented_run_skips_from_is_in_the_repository():
    """``hacob-mj run --skip-summarized DIR`` refuses a missing DIR, and git keeps no empty
    folder: a study's ``pending/`` holds a committed README so that its resume command
    works on a fresh clone."""
    pages = [ROOT / "README.md", *sorted((ROOT / "results").rglob("README.md"))]
    named = {m.group(1).rstrip(".") for page in pages for m in SKIP.finditer(page.read_text())}
    assert {"results/cogsci2016-mujoco/pending", "results/cogsci2016-fast/pending"} <= named
    missing = sorted(d for d in named if not any(p.is_file() for p in (ROOT / d).rglob("*")))
    assert not missing, f"documented --skip-summarized folders without a committed file: {missing}"
