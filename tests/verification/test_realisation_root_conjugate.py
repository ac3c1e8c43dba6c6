"""A realisation's refined crossing where Newton reaches the conjugate eigenvalue
(analysis/critical_refine._root_between): the shape returned is the mode's of the
eigenvalue in the upper half-plane, not its conjugate's, whose whirl is the other way.

The branch is started at the conjugate of its mode at both ends of a bracket, so that
Newton lands in the lower half-plane; the reference is numpy's ``eig`` of the first-order
form of every coordinate (physical and internal) at the root, built here from the
matrices: its eigenvector of the eigenvalue nearest ``i k |W|``, physical rows."""

from __future__ import annotations

import warnings

import numpy as np

from realised_cases import first_order_eig, realised
from wheeliso import campbell, critical_speeds
from wheeliso.analysis.critical_refine import _root_between
from wheeliso.analysis.nonlinear_modes import pencil

#: tests/verification/test_realisation_critical_types.py's CASES[2] (a random design)
CASE = [3.148, 0.08786, 0.01644, 0.7904, 0.0456, 0.01301, 0.0409, 7.704e+04, 2.313e+04,
        3.864e+05, 14.85, 1074, 348.9, 0.06106, 0.03783, 0.1477, 0.6191, 1.814, 0.00012,
        0.8777, 799.5]


def _mode(system, speed, f):
    """Eigenvalue nearest ``i f`` of the full first-order form at ``speed`` and its
    physical rows."""
    lam, vec = first_order_eig(system, speed)
    j = int(np.argmin(np.abs(lam - 1j * f)))
    phys = np.setdiff1d(np.arange(system.n_dofs), np.asarray(system.internal_dofs))
    return complex(lam[j]), vec[:, j][phys]


def test_a_root_reached_at_the_conjugate_has_the_upper_half_plane_shape():
    system, grid = realised(CASE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        found = [c for c in critical_speeds(system, campbell(system, grid))
                 if c.refined and c.speed > 0 and c.mode_type in ("forward", "backward")]
    assert found
    p = pencil(system)
    assert p is not None
    for c in found:
        lo, hi, f = 0.995 * c.speed, 1.005 * c.speed, c.order * c.speed
        ends = [_mode(system, s, c.order * s) for s in (lo, hi)]
        start, end = ((lam.conjugate(), x.conj()) for lam, x in ends)
        got = _root_between(p, lo, hi, start, end, c.order)
        assert got is not None
        root, x = got
        assert abs(root - c.speed) <= 1e-5
        lam, v = _mode(system, root, f)
        assert abs(lam.imag - f) < 1e-4
        mac = abs(np.vdot(v, x)) ** 2 / (np.vdot(v, v).real * np.vdot(x, x).real)
        assert mac > 1 - 1e-8, (c, mac)
