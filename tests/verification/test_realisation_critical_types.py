"""Critical speeds of realisations (viscoelastic designs, models/realisation.py) on a
coarse speed grid, typed by the mode at the crossing, against a reference that uses no
code of the Campbell diagram, the critical speeds or the physical modes' Newton iteration.

Cases: random viscoelastic reduced designs (2026-12-25: 120 drawn as
tests/property/test_properties.py draws the wheel and support, with part of the support's
stiffness of a fractional-derivative material, realised over the pipeline's band; on
9 speeds from -W to W), given here to 4 digits. Before, a realisation's crossing was
typed by its branch at a grid speed: 157 of 2529 crossings were typed otherwise than the
mode at the root (a whirl that is linear at the root typed backward or forward from the
bracket's spinning end; a forward whirl typed backward where Newton from a degenerate
pair at rest reached the other whirl), 61 refined crossings were not those of the 16x
denser grid; after, none (41 crossings not refined, with a warning, against 14). Here:
five of the designs with the most types that were wrong (each case fails on the old code).

Reference: the mode at the crossing's own speed whose frequency is ``k |W|`` there, from
numpy's ``eig`` of the first-order form of every coordinate (physical and internal)
built here from the matrices, its physical rows at unit kinetic energy of the full
vector, typed by ``modal.type_codes`` on the physical coordinates (the classification
itself is tested elsewhere: tests/unit/test_modal.py).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from realised_cases import first_order_eig, realised
from wheeliso import campbell, critical_speeds
from wheeliso.analysis.modal import MODE_TYPES, type_codes
from wheeliso.analysis.nonlinear_modes import physical_view

#: flywheel mass, It, Ip; base mass, inertias; support stiffnesses (3 N/m, 3 N m/rad);
#: h_AS, h_AF, h_AO [m]; the material's share of the stiffness; its E_inf / E_0, tau [s],
#: alpha; top speed W [rad/s].
CASES = [
    [0.5875, 0.0007249, 0.0004879, 1.979, 0.0001921, 0.04143, 0.04146, 7927, 1709,
     1.948e+05, 3.344, 3.411, 3.332, -0.03781, 0.09064, 0.06116, 0.3838, 3.223, 0.007241,
     0.4123, 604.4],
    [1.419, 0.003406, 0.002047, 1.652, 0.04803, 0.0001833, 0.04795, 2.736e+04, 1.068e+05,
     8.665e+04, 794.2, 2.637, 5.285, -0.003653, 0.02817, 0.1536, 0.796, 2.657, 0.0001256,
     0.4786, 862.1],
    # a forward crossing (54.29 rad/s) typed backward and a backward one forward
    [3.148, 0.08786, 0.01644, 0.7904, 0.0456, 0.01301, 0.0409, 7.704e+04, 2.313e+04,
     3.864e+05, 14.85, 1074, 348.9, 0.06106, 0.03783, 0.1477, 0.6191, 1.814, 0.00012,
     0.8777, 799.5],
    [0.2928, 0.1346, 0.186, 1.277, 0.08438, 0.05899, 0.06469, 3.481e+05, 6.14e+05,
     7.239e+04, 25.53, 4003, 5908, 0.002093, 0.008629, 0.1749, 0.5989, 1.484, 0.005021,
     0.4849, 943.4],
    [0.4463, 0.01349, 0.001443, 0.2392, 0.006171, 0.004179, 0.009664, 7.721e+04, 3.486e+04,
     3.095e+04, 9.774, 1.115, 5.883, 0.0538, 0.02006, 0.08021, 0.2022, 3.212, 0.0002907,
     0.4606, 916.2],
]

#: The cases of the fast run (the others with --full): the whirls exchanged.
FAST = (2,)


def _mode_at(system, speed, k):
    """Type of the mode of frequency ``k |speed|`` at ``speed``, its distance to that
    frequency [rad/s] and the next mode's (numpy eig of every coordinate)."""
    M = np.asarray(system.M, dtype=float)
    n = M.shape[0]
    lam, vec = first_order_eig(system, speed)
    up = lam.imag > 0
    lam, v = lam[up], vec[:, up]
    d = np.abs(lam.imag - k * abs(speed))
    j = int(np.argmin(d))
    x = v[:, j] / np.sqrt((v[:, j].conj() @ M @ v[:, j]).real)
    phys = np.setdiff1d(np.arange(n), np.asarray(system.internal_dofs))
    code = type_codes(physical_view(system), [speed], x[phys][None, :, None])[0, 0]
    return MODE_TYPES[int(code)], float(d[j]), float(np.partition(d, 1)[1])


@pytest.mark.parametrize("case", [pytest.param(c, id=f"case{i}", marks=[pytest.mark.slow]
                                               if i not in FAST else [])
                                  for i, c in enumerate(CASES)])
def test_coarse_crossings_of_a_realisation_have_the_type_of_the_mode_at_their_speed(case):
    system, grid = realised(case)
    assert system.internal_dofs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the physical modes' convergence, unrefined ones
        got = critical_speeds(system, campbell(system, grid))
    refined = [c for c in got if c.refined]
    assert len(refined) >= 8
    for c in refined:
        kind, d, gap = _mode_at(system, c.speed, c.order)
        # Brent's XTOL on the speed, the residual's slope below 10: a frequency within
        # 1e-5 rad/s of the line; the next mode farther (the reference is one mode)
        assert d < 1e-5 and gap > 1e-3
        assert c.mode_type == kind


@pytest.mark.parametrize("steps", [1, None], ids=["straight across", "continued"])
def test_a_crossing_newton_reaches_from_neither_end_is_refined_on_the_continued_branch(
        steps, monkeypatch):
    # CASES[3]: branch 5's crossings (a forward whirl) at +-222.3 rad/s, in the grid's
    # steps from rest to +-235.9 rad/s, where Newton from either end of the step reaches
    # another mode at the root; continued over CONTINUATION_STEPS steps inside, the branch
    # reaches its own mode at the other end, and the crossing is refined on that path; with
    # one step (Newton straight across) it is not. Refined on the grid step itself
    # (critical_speeds refines it on the tracking's finer path inside, where Newton from
    # the ends of a sub-step reaches it)
    from wheeliso.analysis import critical_refine
    from wheeliso.analysis.modal import energy_factor
    from wheeliso.analysis.nonlinear_modes import pencil

    if steps is not None:
        monkeypatch.setattr(critical_refine, "CONTINUATION_STEPS", steps)
    system, grid = realised(CASES[3])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d = campbell(system, grid)
    p, U = pencil(system), energy_factor(physical_view(system))
    f = np.abs(d.eigenvalues.imag)
    g = f[:, 5] - np.abs(grid)
    brackets = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)
    assert brackets.tolist() == [3, 4]
    got = [critical_refine.pencil_root(p, U, d, f, int(i), 5, 1.0) for i in brackets]
    assert all(r is not None for r in got) == (steps is None)
    for r in got if steps is None else ():
        assert r is not None
        kind, dist, gap = _mode_at(system, r[0], 1.0)
        assert dist < 1e-5 and gap > 1e-3 and 0 < abs(r[0]) < grid[5]
        assert kind == "forward"
