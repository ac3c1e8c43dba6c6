"""Sphinx configuration of the wheeliso documentation site.

Build it with ``python -m pip install ".[docs]" && python -m sphinx -W -b html docs
docs/_build/html`` (the README's Documentation section); tests/unit/test_sphinx_build.py
builds it with ``-W`` too, so the site has no warning. The pages are the Markdown files
of this folder (MyST); the API reference is generated from the docstrings (autodoc, NumPy
style via napoleon).
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wheeliso import __version__  # noqa: E402

project = "wheeliso"
author = "the wheeliso developers"
release = version = __version__
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon",
              "sphinx.ext.viewcode"]
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build", "notes/*.csv"]
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
myst_heading_anchors = 3
html_theme = "alabaster"
