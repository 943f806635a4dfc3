"""The docs that cannot drift: every ```python block of the pages in DOCS runs.

Each ``## `` section of a page is one test: its blocks, in order, are saved as one script,
each block at its own line of the page (so that a traceback gives the page's line
numbers), and run as ``python section.py`` in an empty working directory, as a reader who
saves them would run them: under ``__name__ == "__main__"``, with worker processes that
import the script again (``exec`` or ``python -c`` would hide a missing guard). Only
fences tagged exactly ``python`` run; any other Python-looking tag (``py``, ``pycon``,
``python3``) is refused, so that a block cannot stop running by a typo. To cover a new
page, add it to DOCS; to make sure a section stays there, add its title to REQUIRED.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ["docs/extending.md"]
REQUIRED = {"docs/extending.md": ["A Gymnasium agent loop", "Adding a curiosity rule", "Adding a world",
                                  "A planar world variant: one module plus its MJCF",
                                  "A world and a condition by import path"]}

RUNS = "python"
FENCE = re.compile(r"^(```+|~~~+)\s*(\S*)")


def sections(text: str) -> list[tuple[str, list[tuple[int, str, str]]]]:
    """(title, [(first line, tag, code)]) per ``## `` section, blocks in order; the text
    before the first section is titled ''."""
    out = [("", [])]
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        match = FENCE.match(line)
        if match:
            fence, tag = match.groups()
            start = i + 1
            i += 1
            while i < len(lines) and not lines[i].startswith(fence):
                i += 1
            if i == len(lines):
                raise ValueError(f"line {start}: code block never closed")
            out[-1][1].append((start + 1, tag, "\n".join(lines[start:i])))
        elif line.startswith("## "):
            out.append((line[3:].strip(), []))
        i += 1
    return out


def runnable() -> list:
    cases = []
    for doc in DOCS:
        for title, blocks in sections((ROOT / doc).read_text()):
            code = [(line, src) for line, tag, src in blocks if tag == RUNS]
            if code:
                cases.append(pytest.param(doc, code, id=f"{Path(doc).name}::{title or '(top)'}"))
    return cases


def test_harness_reads_sections_and_tags():
    text = "intro\n```python\na = 1\n```\n## One\n```py\nb\n```\n```bash\nls\n```\n## Two\n````python\nc\n````\n"
    got = sections(text)
    assert [title for title, _ in got] == ["", "One", "Two"]
    assert got[0][1] == [(3, "python", "a = 1")]
    assert [tag for _, tag, _ in got[1][1]] == ["py", "bash"]
    assert got[2][1] == [(14, "python", "c")]
    with pytest.raises(ValueError, match="line 2: code block never closed"):
        sections("x\n```python\nopen")


@pytest.mark.parametrize("doc", DOCS)
def test_blocks_are_tagged_to_run(doc):
    text = (ROOT / doc).read_text()
    found = {title: blocks for title, blocks in sections(text)}
    for title in REQUIRED.get(doc, []):
        assert title in found, f"{doc}: section {title!r} is missing"
        assert any(tag == RUNS for _, tag, _ in found[title]), f"{doc}: section {title!r} runs no code"
    for title, blocks in found.items():
        for line, tag, _ in blocks:
            assert tag == RUNS or not tag.lower().startswith("py"), \
                f"{doc}:{line}: a ```{tag} block would not run; tag it ```python"


def script(blocks: list[tuple[int, str]]) -> str:
    """The blocks as one script, block by block at its first line on the page."""
    lines: list[str] = []
    for line, src in blocks:
        lines += [""] * (line - 1 - len(lines))
        lines += src.split("\n")
    return "\n".join(lines) + "\n"


def test_a_section_is_a_script_with_the_pages_line_numbers():
    text = "# t\n\n## S\n\n```python\na = 1\n```\nprose\n```python\nassert a == 2\n```\n"
    (_, blocks), = [(t, b) for t, b in sections(text) if t == "S"]
    code = script([(line, src) for line, _, src in blocks])
    assert code.split("\n")[5] == "a = 1" and code.split("\n")[9] == "assert a == 2"


@pytest.mark.parametrize("doc, blocks", runnable())
def test_section_runs(doc, blocks, tmp_path):
    path = tmp_path / (re.sub(r"\W+", "_", Path(doc).stem) + "_section.py")
    path.write_text(script(blocks))
    proc = subprocess.run([sys.executable, str(path)], cwd=tmp_path, capture_output=True, text=True,
                          env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}, timeout=600)
    # the page's own line numbers: the script's are the page's
    assert proc.returncode == 0, f"{doc} as a script:\n{proc.stderr.replace(str(path), doc)}"
