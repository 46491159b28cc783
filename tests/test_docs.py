"""The docs render as written: every list stands apart from the paragraph before it."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).parent.parent
ITEM = re.compile(r"^\s*([-*]|\d+\.) ")


def _lists_glued_to_a_paragraph(text: str) -> list[int]:
    """Lines that open a list right under a paragraph line (Markdown runs them together)."""
    lines, bad, fence = text.splitlines(), [], False
    for i, line in enumerate(lines):
        if line.startswith("```"):
            fence = not fence
        if fence or i == 0 or not ITEM.match(line):
            continue
        j = i - 1
        while j >= 0 and lines[j].startswith("  ") and lines[j].strip():
            j -= 1  # the previous item's continuation lines
        prev = lines[i - 1]
        if prev.strip() and not prev.startswith(("|", "    ")) and not (
                j >= 0 and ITEM.match(lines[j])):  # fmt: skip
            bad.append(i + 1)
    return bad


def test_no_list_runs_into_the_paragraph_before_it():
    pages = [*sorted((ROOT / "docs").glob("*.md")), ROOT / "README.md",
             ROOT / "benchmarks" / "README.md"]  # fmt: skip
    bad = {p.name: rows for p in pages if (rows := _lists_glued_to_a_paragraph(p.read_text()))}
    assert not bad, bad


def test_the_check_sees_a_glued_list():
    assert _lists_glued_to_a_paragraph("Intro:\n- a\n- b\n") == [2]
    assert _lists_glued_to_a_paragraph("Intro:\n\n- a\n  more\n- b\n") == []
