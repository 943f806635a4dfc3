"""README.md's Results block and contact block are what the committed reports say
(scripts/readme_results.py)."""
import copy

import pytest

from scripts_path import ROOT, load_script


def test_readme_results_block_matches_the_committed_reports():
    script = load_script("readme_results")
    reports = script.load_reports()
    text = (ROOT / "README.md").read_text()
    inside = text.split(script.BEGIN, 1)[1].split(script.END, 1)[0].strip("\n")
    assert inside == script.block(reports, script.load_comparison(), script.load_comparison(script.COMPARE_FAST)), \
        "README.md's Results are stale: run scripts/readme_results.py"
    assert "Kinematic against MuJoCo" in inside and "Holm's correction" in inside


def test_readme_contact_block_matches_the_committed_contact_report():
    script = load_script("readme_results")
    contact, comparison = script.load_contact()
    text = (ROOT / "README.md").read_text()
    inside = text.split(script.CONTACT_BEGIN, 1)[1].split(script.CONTACT_END, 1)[0].strip("\n")
    assert inside == script.contact_block(contact, script.load_reports()["MuJoCo"], comparison), \
        "README.md's contact answer is stale: run scripts/readme_results.py"


def test_the_contact_block_says_what_it_is_from_and_how_far_it_can_be_trusted():
    script = load_script("readme_results")
    contact, comparison = script.load_contact()
    magnets = script.load_reports()["MuJoCo"]
    few = copy.deepcopy(contact)
    for c in few["conditions"].values():
        c["trials"] = 2
    assert "judges nothing yet" in script.contact_block(few, magnets, comparison)
    many = copy.deepcopy(contact)
    for c in many["conditions"].values():
        c["trials"] = 20
    text = script.contact_block(many, magnets, comparison)
    assert "judges nothing yet" not in text
    # a difference that survives the correction is named with its numbers
    found = copy.deepcopy(comparison)
    found["significant_after_holm"] = [
        {"condition": "H-P-AMB", "measure": "exploration object", "a_median": 2122.0, "b_median": 4619.5,
         "p": 0.0001, "p_holm": 0.0066},
        {"condition": "H-RMB", "measure": "waves criteria met", "a_pct": 88.0, "b_pct": 50.0, "p": 1e-4, "p_holm": 0.01}]
    text = script.contact_block(contact, magnets, found)
    assert "H-P-AMB exploration object (2122 with magnets, 4619.5 with contact, p 0.0066 after correction); " \
        "H-RMB waves criteria met (88 % with magnets, 50 % with contact, p 0.01 after correction)" in text
    # one row per condition of both studies, in the paper's order, with the paper's values first
    rows = [line for line in text.splitlines() if line.startswith("| H-") or line.startswith("| F-")]
    assert [r.split(" | ")[0][2:] for r in rows] == ["F-RmB", "F-RGB", "H-RMB", "H-P-AMB", "H-GR-AMB", "H-P-AMB-CTC"]
    gr = next(r for r in rows if r.startswith("| H-GR-AMB |")).split(" | ")
    assert gr[3].startswith("7 / ") and gr[4].startswith("6 / ")


def test_a_readme_without_the_contact_markers_is_refused_naming_them():
    script = load_script("readme_results")
    with pytest.raises(ValueError, match="<!-- contact:begin --> ... <!-- contact:end -->"):
        script.rewrite("no markers here", script.CONTACT_BEGIN, script.CONTACT_END, "x")


def test_seeds_are_written_as_the_ranges_they_are():
    script = load_script("readme_results")
    report = {"conditions": {c: {"trials": 10, "seeds": [*range(9), 19]} for c in ("H-RMB", "F-RGB")}}
    assert script.seeds_text(report) == "seeds 0-8, 19: 20 trials of 100 000 iterations, 10 per condition"
    report["conditions"]["F-RGB"] = {"trials": 1, "seeds": [3]}
    assert script.seeds_text(report) == "seeds 0-8, 19: 11 trials of 100 000 iterations, 1-10 per condition"


def test_the_fast_study_gets_its_column_its_verdicts_and_its_comparison_line_once_it_has_a_report():
    script = load_script("readme_results")
    reports = script.load_reports()
    comparison = script.load_comparison()
    without = dict(reports, **{script.FAST: None})
    text = script.block(without, comparison, comparison)
    assert "planar_tools_fast" not in text and script.FAST not in text
    fast = copy.deepcopy(reports["MuJoCo"])
    for c in fast["conditions"].values():
        c["trials"], c["seeds"] = 20, list(range(20))
    found = copy.deepcopy(comparison)
    found["significant_after_holm"] = [{"condition": "H-RMB", "measure": "exploration object", "a_median": 2058.5,
                                        "b_median": 1500.0, "p": 1e-5, "p_holm": 0.0007}]
    text = script.block(dict(reports, **{script.FAST: fast}), comparison, found)
    assert "the MuJoCo study on `planar_tools_fast` has seeds 0-19: 120 trials of 100 000 iterations, 20 per condition" in text
    assert ("- Kinematic against `planar_tools_fast` ([`results/compare-fast/`](results/compare-fast/compare.md)): "
            "the differences that survive Holm's correction over its 66 tests: H-RMB exploration object "
            "(2058.5 kinematic, 1500 fast, p 0.0007 after correction).") in text
    assert f"- The report's verdicts on the paper's findings, {script.FAST} world: " in text
    header = next(line for line in text.splitlines() if line.startswith("| condition | trials meeting"))
    assert header.count(script.FAST) == 2          # its waves and its abrupt-changes columns
