"""A veering narrower than a coarse grid's resolution, on the example bus
(examples/zhou_li_2012_on_bus.toml: the wheel coupled to zhou_li_2012_bus.nc), followed
as a fine grid follows it.

Near 311 rpm (32.6 rad/s) the wheel's forward whirl (rising from 9.31 Hz) meets a flat
bus mode at 9.377 Hz and veers, 0.004 Hz apart at closest; the shapes exchange within
about 0.4 rad/s, less than the example grid's span over RESOLUTION (1.35 rad/s). Its
coarse step (31.4 to 34.6 rad/s), bisected to 0.79 rad/s, matched the two modes
crosswise (MACs 0.93 and 0.90, just above MAC_CLEAR), so the branches crossed where a 16x
denser grid has them veer.

Reference: the modes over that step at 1001 speeds (the eigenpairs of ``row_solver``, one
``eig`` per speed), followed by the kinetic-energy MAC with scipy's assignment, every
step's match above MAC 0.99 (asserted: the followed modes are continuous); no code of the
Campbell tracking.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from wheeliso import campbell, rpm
from wheeliso.analysis.modal import row_solver
from wheeliso.io.designfile.config import load_design
from wheeliso.models.six_dof import free_base_model
from wheeliso.structure.coupling import couple
from wheeliso.structure.modal_file import load_structure

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_a_veering_inside_one_coarse_step_is_followed_as_on_a_fine_grid():
    d = load_design(ROOT / "examples" / "zhou_li_2012_on_bus.toml")[0]
    system = couple(free_base_model(d.wheel, d.support),
                    load_structure(ROOT / "examples" / "zhou_li_2012_bus.nc"), at="wheel",
                    position_m=[0.0, 0.0, 0.4])
    w = rpm(np.linspace(0.0, 6600.0, 221))  # the example's grid
    diagram = campbell(system, w)
    i = 10  # the step from 300 to 330 rpm
    solve = row_solver(system)
    lam, _, wt, count = solve(np.linspace(w[i], w[i + 1], 1001))
    n = diagram.n_branches
    assert count.min() >= n
    lam, wt = lam[:, :n], wt[:, :n]
    # the diagram's branches at the step's start among the reference's modes there
    start = [int(np.argmin(np.abs(lam[0] - e))) for e in diagram.eigenvalues[i]]
    assert len(set(start)) == n
    cur = np.array(start)
    for k in range(lam.shape[0] - 1):
        mac = np.abs(np.conj(wt[k]) @ wt[k + 1].T) ** 2
        cols = linear_sum_assignment(-mac)[1]
        assert mac[np.arange(n), cols][cur].min() > 0.99  # continuous
        cur = cols[cur]
    np.testing.assert_allclose(lam[-1, cur], diagram.eigenvalues[i + 1], rtol=1e-9)
