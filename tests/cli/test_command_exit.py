"""``wheeliso.cli.command``, the console script and ``python -m wheeliso``: the exit status
of :func:`wheeliso.cli.main`, then the interpreter's last collection skipped
(``gc.freeze``; issue 28, docstring of ``command``)."""

from __future__ import annotations

import gc
import subprocess
import sys
import tomllib
from pathlib import Path

import wheeliso.cli as cli

ROOT = Path(__file__).resolve().parents[2]


def test_command_returns_mains_status_and_freezes(monkeypatch):
    frozen: list[bool] = []
    monkeypatch.setattr(cli, "main", lambda: 7)
    monkeypatch.setattr(gc, "freeze", lambda: frozen.append(True))
    assert cli.command() == 7
    assert frozen == [True]


def test_the_console_script_and_python_m_use_it():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"wheeliso": "wheeliso.cli:command"}
    for module in ("wheeliso", "wheeliso.cli"):
        done = subprocess.run([sys.executable, "-m", module, "analyze", "--speed", "x"],
                              capture_output=True, text=True, check=False, timeout=120)
        assert done.returncode == 2, done.stderr  # bad input: main's status comes out
        assert "--speed" in done.stderr
