"""``wheeliso.control`` re-exports its names lazily (wheeliso._lazy.lazy_exports; its map
against the names mypy sees is checked with the other lazy packages in
tests/unit/test_import_cost.py), and importing the study does not import the law
comparison (issue 28)."""

from __future__ import annotations

import subprocess
import sys


def test_the_study_imports_no_comparison_or_limits():
    code = ("import sys, wheeliso.control.study.run; "
            "print(sorted(m for m in sys.modules if m.startswith('wheeliso.control.')"
            " and m.rsplit('.', 1)[-1] in ('compare', 'margins', 'h2', 'limits')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == "[]"
