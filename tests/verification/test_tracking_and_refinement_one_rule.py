"""The Campbell tracking and the critical speeds' refinement follow the same grid steps
over a finer path: the tracking looks for one where ``campbell_tracking.unsure`` holds on
a step's match and bisects it where ``_unresolved`` does (whose first test ``unsure`` is);
the refinement looks again, with ``critical_refine.unresolved_step`` (``unsure`` on the
diagram's modes at the step's ends), and refines a crossing on the finer path
``resolved_step`` makes there. Were either side to test another rule (the refinement's
own branch MAC below MAC_CLEAR, the tracking's gate on wide steps only, ...), a crossing
in a step the tracking bisected would be bracketed over a step on which its branch is no
one mode, or the other way round.

Case: the example bus (examples/zhou_li_2012_on_bus.toml: the wheel coupled to
zhou_li_2012_bus.nc), whose wheel whirls veer with bus modes (near 311 rpm within about
0.4 rad/s: tests/verification/test_campbell_narrow_veering.py). On 514 speeds 7.5 rpm
apart to 3847.5 rpm every step is narrower than the span over RESOLUTION, so only a match
below MAC_SURE makes a step looked at; some of the steps bisected match with every MAC
above MAC_CLEAR (the one from 2812.5 rpm: 0.976 and 0.993), bisected for the change of
order with a match below MAC_SURE alone, so a side that looked with a lower threshold
would miss them. On 9 speeds to 6600 rpm every step is wide. Reference: the speeds the
tracking's row solver is asked for between grid speeds (what it bisected), counted on the
solver itself.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wheeliso import campbell, rpm
from wheeliso.analysis import campbell as campbell_module
from wheeliso.analysis.campbell_tracking import MAC_CLEAR, RESOLUTION, match_macs
from wheeliso.analysis.critical_refine import resolved_step, unresolved_step
from wheeliso.analysis.modal import energy_factor, row_solver
from wheeliso.io.designfile.config import load_design
from wheeliso.models.six_dof import free_base_model
from wheeliso.structure.coupling import couple
from wheeliso.structure.modal_file import load_structure

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def bus_system():
    d = load_design(ROOT / "examples" / "zhou_li_2012_on_bus.toml")[0]
    return couple(free_base_model(d.wheel, d.support),
                  load_structure(ROOT / "examples" / "zhou_li_2012_bus.nc"), at="wheel",
                  position_m=[0.0, 0.0, 0.4])


def _point(diagram, U, j):
    """Grid speed ``j`` of ``diagram`` as a path point (rows, energy-weighted rows)."""
    vt = np.ascontiguousarray(diagram.shapes[j].T)
    return float(diagram.speeds[j]), diagram.eigenvalues[j], vt, vt @ U.T


@pytest.mark.parametrize(("n", "top_rpm", "narrow"), [(514, 3847.5, True), (9, 6600.0, False)],
                         ids=["narrow steps", "wide steps"])
def test_the_refinement_follows_the_steps_the_tracking_bisected(bus_system, monkeypatch, n,
                                                                top_rpm, narrow):
    solved: list[float] = []

    def counted(system):
        solve = row_solver(system)
        return lambda w: (solved.extend(np.atleast_1d(w)), solve(w))[1]

    monkeypatch.setattr(campbell_module, "row_solver", counted)
    w = rpm(np.linspace(0.0, top_rpm, n))
    diagram = campbell(bus_system, w)
    inside = [s for s in solved if not np.any(w == s)]
    bisected = set((np.searchsorted(w, inside) - 1).tolist())
    U, solve = energy_factor(bus_system), row_solver(bus_system)
    refined = {i for i in range(n - 1) if unresolved_step(U, diagram, i)
               and resolved_step(solve, U, diagram, i) is not None}
    assert refined == bisected
    width = (w[-1] - w[0]) / RESOLUTION
    if narrow:  # steps bisected for a change of order alone among them
        assert w[1] - w[0] < width
        sure = [i for i in bisected
                if match_macs(*(_point(diagram, U, j) for j in (i, i + 1))).min() > MAC_CLEAR]
        assert len(sure) >= 2
    else:
        assert w[1] - w[0] > width and len(bisected) > 2
