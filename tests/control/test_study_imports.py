"""The active-control study runs without python-control: the closed loop it keeps is
plain matrices (``ActiveControlResult.closed_loop``), and the named ``control.StateSpace``
is made only when asked for (``result.state_space``, checked against the steady state in
tests/control/test_study.py). python-control and ``scipy.signal`` cost about a second of
CPU to import (issue 28), which a run that never asks for the system should not pay."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

_RUN = """
import sys
from wheeliso.cli import main
code = main(["analyze", sys.argv[1], "--out", sys.argv[2], "--quiet", "--no-figures"])
print(code, "control" in sys.modules, "scipy.signal" in sys.modules)
"""


@pytest.mark.slow
@pytest.mark.parametrize("example", ["zhou_li_2012_intelligent", "zhou_li_2012_control_laws"])
def test_the_control_examples_do_not_import_python_control(tmp_path, example):
    # control_laws designs LQG (scipy's Riccati solver) and H2 (slycot's sb10hd) without
    # python-control too (control/laws/lqg.py, h2.py)
    design = ROOT / "examples" / f"{example}.toml"
    done = subprocess.run([sys.executable, "-c", _RUN, str(design), str(tmp_path / "out")],
                          capture_output=True, text=True, check=False, timeout=600)
    assert done.returncode == 0, done.stderr[-800:]
    code, control, signal = done.stdout.split()[-3:]
    assert code == "0"
    assert control == "False" and signal == "False"
    # the state count the summary reads of the loop: [q, q'] of the Ritz basis (the
    # velocity law has no states of its own)
    model = json.loads((tmp_path / "out" / "summary.json").read_text())["active_control"]
    assert model["model"]["state_space_states"] == 2 * model["model"]["basis_dofs"]
