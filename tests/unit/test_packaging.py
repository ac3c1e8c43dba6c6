"""Packaging facts kept in step: one version, a licence file matching the metadata."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from wheeliso import __version__

ROOT = Path(__file__).resolve().parents[2]


def test_citation_repeats_the_one_version():
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    (version,) = re.findall(r'^version:\s*"([^"]+)"', text, flags=re.M)
    assert version == __version__


def test_licence_file_matches_the_metadata():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert meta["license"] == {"text": "BSD-3-Clause"}
    assert (ROOT / "LICENSE").read_text(encoding="utf-8").startswith("BSD 3-Clause License")
    assert "License :: OSI Approved :: BSD License" in meta["classifiers"]
    cff = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(r"^license: BSD-3-Clause$", cff, flags=re.M)


def test_changelog_names_the_current_version():
    assert f"## {__version__}" in (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")


def test_no_merge_conflict_markers_are_left_in_the_tree():
    markers = ("<<<<<<< ", ">>>>>>> ", "||||||| ")
    suffixes = {".py", ".md", ".toml", ".cfg", ".txt", ".j2", ".css", ".csv", ".json", ""}
    bad = []
    for path in ROOT.rglob("*"):
        parts = set(path.relative_to(ROOT).parts)
        if not path.is_file() or parts & {".git", "build", "_build", ".venv"} or any(
                p.endswith(".egg-info") or p.startswith(".") and p != ".ci" for p in parts):
            continue
        if path.suffix not in suffixes:
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        bad += [f"{path.relative_to(ROOT)}:{i}" for i, line in enumerate(text.splitlines(), 1)
                if line.startswith(markers)]
    assert bad == []


def test_project_urls_cite_the_paper_that_citation_cff_cites():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    cff = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    (doi,) = re.findall(r"^\s*doi:\s*(\S+)$", cff, flags=re.M)
    assert meta["urls"]["Reference paper (Zhou & Li 2012)"] == f"https://doi.org/{doi}"


def _test_extra() -> dict[str, str]:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    reqs = meta["optional-dependencies"]["test"]
    return {re.split(r"[\[<>=!~ ]", r, maxsplit=1)[0].lower(): r for r in reqs}


def test_development_tools_are_pinned_and_libraries_bounded():
    """A fresh machine installs the same lint, type-check and test tools as CI (a new mypy
    release once failed the README's test command on a user's first run, issue 23)."""
    extra = _test_extra()
    for tool in ("pytest", "pytest-xdist", "ruff", "mypy", "hypothesis", "import-linter",
                 "sphinx", "myst-parser"):  # the last two: the docs build with -W in the suite
        assert re.fullmatch(rf"{tool}==\d+(\.\d+)+", extra[tool]), extra.get(tool)
    for req in extra.values():
        assert "==" in req or "<" in req, f"{req!r} has no upper bound"


def test_ci_runs_the_test_command_in_a_fresh_venv():
    """.ci/run makes a new virtual environment each run and activates it before the
    README's test command, so a missing install step fails CI (not a user)."""
    lines = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    make = next(i for i, ln in enumerate(lines) if re.match(r'python -m venv "\$CI_VENV"$', ln))
    enter = lines.index('source "$CI_VENV/bin/activate"')
    run = next(i for i, ln in enumerate(lines) if "pytest" in ln)
    assert make < enter < run
    assert any(re.match(r'CI_VENV="\$\(mktemp -d ', ln) for ln in lines[:make])
