"""docs/architecture.md stays the one-page map (issue 24 section 8): at most 80 lines, and
every file it names exists, so a recipe cannot point at a module that moved."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "architecture.md"


def test_the_map_fits_on_one_page():
    assert len(DOC.read_text(encoding="utf-8").splitlines()) <= 80


def test_every_file_the_map_names_exists():
    text = DOC.read_text(encoding="utf-8")
    named = set(re.findall(r"(?<![\w./])((?:tests/|docs/)?[\w/]+\.(?:py|md))\b", text))
    assert named, "the map names no file: the pattern is wrong"
    missing = []
    for name in sorted(named):
        candidates = [ROOT / name, ROOT / "src" / "wheeliso" / name, ROOT / "docs" / name]
        if "/" not in name:  # a module named in its package's row of the table
            candidates += list((ROOT / "src" / "wheeliso").rglob(name))
        if not any(c.exists() for c in candidates):
            missing.append(name)
    assert not missing, f"docs/architecture.md names files that do not exist: {missing}"
