"""Campbell branches and crossing types on a coarse speed grid, against references that
use no code of the Campbell tracking.

Cases: damped reduced designs of a random study (2026-12-25: 300 designs drawn as
tests/property/test_properties.py draws them, on its 9-speed grid from -W to W), given
here to 4 digits. On them the tracking matched branches crosswise over the grid steps
next to rest (a whirl turning linear near rest, two branches exchanging their shapes
within one step, even where the step's end shapes match clearly), so crossings carried
another branch's index and its whirl label, or could not be refined; and a crossing was
typed by its branch at a grid speed, not at the crossing (a whirl can turn within a
coarse step).

References:

- a crossing's type: the mode of ``modal`` at the crossing's own speed whose frequency is
  ``k |W|`` there (one eig at that speed);
- a crossing's branch: the modes followed here over 4001 speeds (16001 where that is too
  coarse), numpy's ``eig`` of the first-order form and the kinetic-energy MAC with scipy's
  assignment, every step's match above MAC 0.99 (asserted: the followed branches are
  continuous), numbered as
  ``campbell`` numbers them (by frequency at the first speed, none degenerate there).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from wheeliso import ElasticSupport, RigidBody, Wheel, campbell, critical_speeds, modal
from wheeliso import reduced_model as reduced
from wheeliso.analysis.modal import row_solver

#: (flywheel mass, (It, Ip)), base mass, base inertias, support stiffnesses (3 N/m,
#: 3 N m/rad), h_AS, h_AF, h_AO [m], stiffness-proportional damping [s], top speed W.
CASES = [
    (1.029, (0.2709, 0.1764), 10.4, (0.1059, 0.00229, 0.1056),
     (13130.0, 2093.0, 27350.0, 9.234, 10.68, 5.482), -0.02092, 0.08138, 0.09037, 2.559e-05,
     618.8),
    (0.7028, (0.1959, 0.07734), 0.4911, (0.001647, 0.0006333, 0.001867),
     (2214.0, 488600.0, 375300.0, 1.026, 146.5, 2.676), -0.01131, 0.04169, 0.09619,
     4.681e-05, 971.3),
    (7.751, (0.02577, 0.04857), 0.2697, (0.02518, 0.1612, 0.1602),
     (10360.0, 63920.0, 155600.0, 2.812, 2.72, 354.0), -0.04365, 0.004771, 0.07066,
     2.112e-05, 812.9),
    (0.9407, (0.1146, 0.05747), 0.5683, (0.0873, 0.0003082, 0.08718),
     (2603.0, 37990.0, 595700.0, 137.1, 12.03, 6341.0), 0.01329, 0.02609, 0.1164, 9.424e-05,
     926.4),
    (8.95, (0.03783, 0.04563), 3.574, (0.003077, 0.001398, 0.003126),
     (186100.0, 1039.0, 13930.0, 45.55, 87.7, 1969.0), 0.07614, 0.01533, 0.05198, 4.536e-05,
     380.7),
    (2.672, (0.01479, 0.01364), 21.24, (0.007996, 0.01312, 0.006189),
     (8757.0, 74980.0, 1576.0, 6.183, 1.574, 279.1), 0.005707, 0.05401, 0.06181, 2.099e-05,
     990.3),
    # a veering (a forward whirl rising through a flat mode, 1 rad/s apart at least) inside
    # one step whose end shapes match crosswise with MACs above 0.9
    (3.342, (0.1335, 0.1039), 4.617, (0.0005452, 0.05624, 0.05587),
     (1047.0, 10450.0, 1288.0, 11.73, 1.062, 23.72), -0.04186, 0.04667, 0.08504, 2.27e-05,
     706.6),
]


def _system(case):
    mf, (it, ip), mb, base, k, h_as, h_af, h_ao, beta, _ = case
    wheel = Wheel(flywheel=RigidBody(mf, (it, it, ip), name="flywheel"),
                  base=RigidBody(mb, base, name="base"))
    return reduced(wheel, ElasticSupport.proportional(k, h_AS=h_as, h_AF=h_af, h_AO=h_ao,
                                                      beta=beta))


def _followed(system, w):
    """Frequencies [rad/s] (len(w), branches) of the modes followed over ``w`` by the
    kinetic-energy MAC, and the smallest MAC of a match."""
    n = system.n_dofs
    A0, A1 = system.state_matrices(0.0)[0], system.state_matrices(1.0)[0]
    A = A0 + w[:, None, None] * (A1 - A0)  # the first-order form is affine in the speed
    lam, vec = np.linalg.eig(A)
    order = np.argsort(np.where(lam.imag > 0, lam.imag, np.inf), axis=1)[:, :n]
    rows = np.arange(w.size)[:, None]
    lam, v = lam[rows, order], np.swapaxes(vec, 1, 2)[rows, order, :n]  # each mode a row
    v /= np.sqrt(np.einsum("ski,ij,skj->sk", v.conj(), system.M, v).real)[:, :, None]
    mac = np.abs(np.einsum("sid,de,sje->sij", v[:-1].conj(), system.M, v[1:])) ** 2
    cols = np.argmax(mac, axis=2)  # mode i at one speed is mode cols[i] at the next
    for s in np.flatnonzero(np.any(np.sort(cols, axis=1) != np.arange(n), axis=1)):
        cols[s] = linear_sum_assignment(-mac[s])[1]  # where two pick one: the assignment
    low = float(np.take_along_axis(mac, cols[:, :, None], axis=2).min())
    perm = [np.arange(n)]
    for c in cols:
        perm.append(c[perm[-1]])
    f = np.abs(lam.imag)[rows, np.array(perm)]
    return f[:, np.argsort(f[0])], low


@pytest.mark.parametrize("case", CASES, ids=[f"case{i}" for i in range(len(CASES))])
def test_coarse_crossings_have_the_branch_and_type_of_the_mode_at_their_speed(case):
    system = _system(case)
    grid = np.linspace(-case[-1], case[-1], 9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # every crossing refined (no warning)
        got = critical_speeds(system, campbell(system, grid))
    for size in (4001, 16001):  # the first whose every match is above MAC 0.99
        dense = np.linspace(grid[0], grid[-1], size)
        f, low = _followed(system, dense)
        if low > 0.99:
            break
    assert low > 0.99
    g = f - np.abs(dense)[:, None]
    want = [(b, i) for b in range(f.shape[1])
            for i in np.nonzero(np.sign(g[:-1, b]) * np.sign(g[1:, b]) < 0)[0]]
    assert len(got) == len(want)
    for c in got:
        # the branch: the followed one that crosses in the dense step holding the root
        i = int(np.searchsorted(dense, c.speed)) - 1
        assert (c.branch, i) in want
        # the type: the mode whose frequency is |W| at the root (Brent's XTOL on the
        # speed, slope below 10: a frequency within 1e-5 rad/s; the next mode is farther)
        res = modal(system, c.speed)
        d = np.abs(res.frequencies_hz * 2 * np.pi - abs(c.speed))
        j = int(np.argmin(d))
        assert d[j] < 1e-5 and np.partition(d, 1)[1] > 1e-3
        assert c.mode_type == res.types[j]


def test_a_resolved_grid_is_tracked_without_solving_between_its_speeds(paper_system,
                                                                       monkeypatch):
    # the paper's design over 1000 speeds: every step matches above MAC_CLEAR but the one
    # from rest, where the x/y pairs are degenerate (any mix of a pair is a mode there, so
    # no finer path tells them apart), and none is wider than the span / RESOLUTION: the
    # grid's speeds are all that is solved, by the Campbell diagram and critical speeds
    from wheeliso.analysis import campbell as campbell_module
    from wheeliso.analysis import critical

    solved = []

    def counted(system):
        solve = row_solver(system)
        return lambda w: (solved.append(np.size(w)), solve(w))[1]

    monkeypatch.setattr(campbell_module, "row_solver", counted)
    monkeypatch.setattr(critical, "row_solver", counted)
    w = np.linspace(0.0, 6600.0, 1000) * np.pi / 30  # benchmarks/bench_reduced.py's grid
    got = critical_speeds(paper_system, campbell(paper_system, w), orders=(1.0, 2.0))
    assert len(got) == 11 and all(c.refined for c in got)
    assert sum(solved) == 1000
