"""README.md's Results block is what the committed reports say (scripts/readme_results.py)."""
from scripts_path import ROOT, load_script


def test_readme_results_block_matches_the_committed_reports():
    script = load_script("readme_results")
    reports = script.load_reports()
    text = (ROOT / "README.md").read_text()
    inside = text.split(script.BEGIN, 1)[1].split(script.END, 1)[0].strip("\n")
    assert inside == script.block(reports), "README.md's Results are stale: run scripts/readme_results.py"
