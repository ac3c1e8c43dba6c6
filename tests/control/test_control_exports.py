"""``wheeliso.control`` re-exports its names lazily (wheeliso._lazy.lazy_exports): the
run-time map agrees with the names mypy sees, each name is the object of its module, and
importing the study does not import the law comparison (issue 28)."""

from __future__ import annotations

import ast
import importlib
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import wheeliso.control as control

INIT = Path(control.__file__)


def _type_checked() -> dict[str, str]:
    found: dict[str, str] = {}
    for node in ast.parse(INIT.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom) and imp.module
                found.update({a.name: imp.module for a in imp.names})
    return found


def test_lazy_names_are_the_type_checked_ones_and_resolve():
    assert control._LAZY == _type_checked()
    assert set(control._LAZY) == set(control.__all__)
    for name, source in control._LAZY.items():
        assert getattr(control, name) is getattr(importlib.import_module(source), name), name
    assert not set(control._LAZY) & {m.name for m in pkgutil.iter_modules(control.__path__)}
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        control.not_a_name  # noqa: B018


def test_the_study_imports_no_comparison_or_limits():
    code = ("import sys, wheeliso.control.study.run; "
            "print(sorted(m for m in sys.modules if m.startswith('wheeliso.control.')"
            " and m.rsplit('.', 1)[-1] in ('compare', 'margins', 'h2', 'limits')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == "[]"
