"""The damping table's modes from ``eigvals`` and inverse iteration on the pencil
(:mod:`wheeliso.control.study.pencil_modes`) against the dense eigensolution with
eigenvectors (``modal``, ``ClosedLoop.modes``; LAPACK's ``geev``), on the paper's piezo
platform at the study's speed, before and after control."""

from __future__ import annotations

import numpy as np

from wheeliso.analysis.campbell import mac_matrix
from wheeliso.analysis.modal import energy_factor, modal
from wheeliso.control.study.damping_table import damping_table
from wheeliso.control.study.pencil_modes import pencil_modes
from wheeliso.control.study.run import MODE_LABELS


def _same_modes(got, want, U):
    # the same oscillatory modes in the same order and typed alike; the eigenvalues those
    # given (eigvals) within the dense solutions' own accuracy (eps ||B|| ~ 1e-6 relative
    # of the low modes, refine.py; bound 1e-5); the six lowest shapes (the table's) the
    # dense eigenvectors' to a MAC of 1 - 1e-10 (measured 1e-14); every shape to
    # 1 - 1e-6: in the cluster of four local modes within 0.3 Hz at 302 Hz the dense
    # eigenvector is the less accurate one (1 - MAC = 2e-7 whatever the number of
    # inverse-iteration solves, and its pencil residual is 4000x the pencil shape's)
    assert got.eigenvalues.size == want.eigenvalues.size
    assert got.types == want.types
    assert np.all(np.abs(got.eigenvalues - want.eigenvalues) <= 1e-5 * np.abs(want.eigenvalues))
    mac = np.diag(mac_matrix(U, got.shapes, want.shapes))
    assert np.all(mac[:6] >= 1 - 1e-10), mac[:6].min()
    assert np.all(mac >= 1 - 1e-6), mac.min()


def test_modes_before_control_as_modal(paper_control_study):
    system, W = paper_control_study.platform.system, paper_control_study.speed
    lam = np.linalg.eigvals(system.state_matrices(W)[0])
    _same_modes(pencil_modes(system, W, lam), modal(system, W), energy_factor(system))


def test_modes_after_control_and_the_table_as_from_eig(paper_control_study):
    res = paper_control_study
    system, loops, W = res.platform.system, res.platform.loops, res.speed
    closed = res.law.close(system, loops, W)
    assert closed.system is not None and closed.system.is_sparse
    lam, vec = np.linalg.eig(closed.A)
    got = pencil_modes(closed.system, W, np.linalg.eigvals(closed.A), plant=closed.plant,
                       drop_rigid=False)
    want = closed.modes((lam, vec))
    _same_modes(got, want, energy_factor(system))
    # the table from either: the same rows, the refined eigenvalues to the Newton steps'
    # round-off (1e-12 to 8e-11 relative, refine.SETTLED; the one-ulp test's bound 5e-10)
    a = damping_table(system, closed, labels=MODE_LABELS, after=got)
    b = damping_table(system, closed, labels=MODE_LABELS, after=want)
    for r, s in zip(a, b, strict=True):
        assert (r.label, r.mode_type) == (s.label, s.mode_type)
        assert abs(r.eigenvalue_after_hz - s.eigenvalue_after_hz) <= 5e-10 * abs(
            s.eigenvalue_after_hz)
        assert abs(r.damping_after - s.damping_after) <= 5e-10


def test_a_degenerate_pair_at_rest_is_solved_by_eig(paper_control_fe):
    # the symmetric platform at rest: its radial pairs are degenerate (equal to round-off),
    # and inverse iteration from one start at both eigenvalues of a pair converges to one
    # vector (kinetic-energy MAC 1 between the two shapes, measured): such a set is left to
    # the dense eig, which spans each pair's space (the damping table falls back to modal)
    from wheeliso.control.study.damping_table import _modes

    system = paper_control_fe
    lam = np.linalg.eigvals(system.state_matrices(0.0)[0])
    assert pencil_modes(system, 0.0, lam) is None
    got, want = _modes(system, 0.0), modal(system, 0.0)
    U = energy_factor(system)
    assert got.types == want.types
    pair = mac_matrix(U, got.shapes[:, :2], got.shapes[:, :2])
    assert pair[0, 1] < 0.99  # two shapes, not one vector
