"""The documentation site builds with no warning: ``python -m sphinx -W`` (issue 23).

A warning is a broken page (a docstring's markup, an ambiguous cross-reference, a page
missing from the table of contents), so the build fails on the first one. sphinx and
myst-parser are pinned in the ``test`` extra, so this runs wherever the README's test
command runs; it skips, saying why, only where they are not installed.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_docs_build_without_a_warning(tmp_path):
    missing = [m for m in ("sphinx", "myst_parser") if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"{', '.join(missing)} not installed: python -m pip install \".[test]\" "
                    "installs the pinned sphinx and myst-parser that build the docs")
    # the build tree and the pickled environment go to tmp_path, never into docs/
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(tmp_path / "html")],
        capture_output=True, text=True, timeout=1200, cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-6000:]
    assert (tmp_path / "html" / "index.html").is_file()
