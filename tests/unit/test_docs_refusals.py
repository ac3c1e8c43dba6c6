"""docs/input.md's "What wheeliso refuses, and why" is what docs/make_refusals.py writes
from the bounds (wheeliso.reading, wheeliso.errors): a bound changed in the code without
regenerating the page fails here."""

from __future__ import annotations

import importlib.util
from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _generator():
    spec = importlib.util.spec_from_file_location("make_refusals", DOCS / "make_refusals.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_refusals_section_is_up_to_date():
    mod = _generator()
    page = (DOCS / "input.md").read_text(encoding="utf-8")
    # regenerate with: python docs/make_refusals.py
    assert page == mod.text(page)


def test_the_section_names_every_kind_and_bound():
    from wheeliso.reading import INPUT_KINDS, MAX_TOML_DEPTH, MAX_TOML_STRING

    block = _generator().block()
    for k in INPUT_KINDS:
        assert f"| {k.name} | {k.format} |" in block and f"({k.max_bytes} bytes)" in block
    assert f"at most {MAX_TOML_DEPTH} levels" in block
    assert f"at most {MAX_TOML_STRING} characters" in block
