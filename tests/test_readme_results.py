"""README.md's Results block is what the committed reports say (scripts/readme_results.py)."""
import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_script():
    spec = importlib.util.spec_from_file_location("readme_results", ROOT / "scripts" / "readme_results.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_results_block_matches_the_committed_reports():
    script = load_script()
    reports = {name: json.loads(path.read_text()) for name, path in script.STUDIES.items()}
    text = (ROOT / "README.md").read_text()
    inside = text.split(script.BEGIN, 1)[1].split(script.END, 1)[0].strip("\n")
    assert inside == script.block(reports), "README.md's Results are stale: run scripts/readme_results.py"
