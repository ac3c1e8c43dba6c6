"""The Campbell branches of a realisation (a viscoelastic design, models/realisation.py) on
a coarse grid are those of a 16x denser grid: the tracking bisects an unclear step with
the realisation's own physical modes, by the rule of a plain system (campbell_tracking).

Cases: random viscoelastic reduced designs drawn as in
tests/verification/test_realisation_critical_types.py (2026-12-25, a sweep of 120 on
9 speeds from -W to W), given to 4 digits: two whose coarse branches were matched
crosswise before (the tracking then did no bisection on a realisation; 1305 of 1350
branches of the sweep were the dense grid's). Each fails on the old code.

Reference: the diagram of the same design on 129 speeds (every 16th the coarse grid's),
whose branches change little from speed to speed; and, independent of the tracking, every
coarse eigenvalue is one of numpy's ``eig`` of the first-order form of all the realised
coordinates (physical and internal) at its speed.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from realised_cases import first_order_eig, realised
from wheeliso import campbell

#: flywheel mass, It, Ip; base mass, inertias; support stiffnesses (3 N/m, 3 N m/rad);
#: h_AS, h_AF, h_AO [m]; the material's share of the stiffness; its E_inf / E_0, tau [s],
#: alpha; top speed W [rad/s].
CASES = [
    # branches 1 and 3 crossed on the old code
    [0.9297, 0.2202, 0.2075, 4.654, 0.01617, 0.0004359, 0.0158, 17160.0, 195900.0,
     279000.0, 831.7, 2.837, 4502.0, 0.07031, 0.08777, 0.1094, 0.7494, 1.168, 0.0001233,
     0.3121, 476.9],
    # branches 0 and 1 crossed on the old code
    [4.292, 0.02069, 0.0282, 3.481, 0.205, 0.01299, 0.2009, 34560.0, 1138.0, 148700.0,
     596.6, 48.33, 2546.0, 0.06333, 0.03367, 0.02472, 0.2793, 1.395, 0.0008161, 0.5685,
     949.6],
]


def _full_eigenvalues(system, speed):
    """numpy's eig of the first-order form of every coordinate (upper half-plane)."""
    lam = first_order_eig(system, speed)[0]
    return lam[lam.imag > 0]


@pytest.mark.parametrize("case", CASES, ids=["case8", "case28"])
def test_coarse_branches_of_a_realisation_are_those_of_a_dense_grid(case):
    system, grid = realised(case)
    top = grid[-1]
    assert system.internal_dofs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the physical modes' convergence
        coarse = campbell(system, np.linspace(-top, top, 9))
        dense = campbell(system, np.linspace(-top, top, 129))
    lam, ref = coarse.eigenvalues, dense.eigenvalues[::16]
    assert lam.shape == ref.shape
    for i, speed in enumerate(coarse.speeds):
        full = _full_eigenvalues(system, speed)
        # Newton stopped at a relative step of 1e-13; eig of the realised state to
        # ~1e-9 relative (its condition with the minioscillators' spread)
        assert all(np.min(np.abs(full - v)) <= 1e-7 * abs(v) for v in lam[i])
    # the same speeds to rounding (linspace's steps), the same modes: branch by branch
    np.testing.assert_allclose(coarse.speeds, dense.speeds[::16], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(lam, ref, rtol=1e-6)
