"""Every bound of io/designfile/bounds.py is named in docs/input.md, where its reason is stated
(issue 21: each value's range and resource bound stated with the reason)."""

from __future__ import annotations

import re
from pathlib import Path

import wheeliso.io.designfile.bounds as bounds

DOC = (Path(__file__).resolve().parents[2] / "docs" / "input.md").read_text("utf-8")


def test_every_bound_is_named_in_the_docs():
    names = [n for n in dir(bounds) if n.isupper() and not n.startswith("_")]
    assert len(names) > 40
    assert [n for n in names if not re.search(rf"\b{n}\b", DOC)] == []
