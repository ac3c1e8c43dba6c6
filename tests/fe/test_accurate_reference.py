"""The full model solved to working accuracy on an ill-conditioned mesh
(``FullSolves.accurate``: iterative refinement with the residual in extended precision,
``Pencil.residual``; docs/fe.md, "The floor of the basis check").

Sources of the expected numbers: the residual against exact rational arithmetic
(``fractions.Fraction`` holds every double exactly); the refined outputs against a second,
independent refinement of the same ``Z`` from a factor of another column ordering
(SuperLU's MMD on ``Z^T + Z`` instead of COLAMD: other pivots, other round-off), which
converges to the same numbers only if both are the solution of ``Z`` itself.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.analysis import basis_check
from wheeliso.analysis.basis_check import FullSolves, select_by_response
from wheeliso.analysis.response_solve import dynamic_stiffness, modulus_ratios, output_map
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.errors import InputError
from wheeliso.fe.model import wheel_on_platform
from wheeliso.models.modal_basis import mode_set
from wheeliso.models.pencil import EXTENDED, Pencil
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import speed_grid
from wheeliso.units import rpm

pytestmark = pytest.mark.skipif(not EXTENDED, reason="numpy's longdouble is double here")
DESIGN = zhou_li_2012_platform()


@pytest.fixture(scope="module")
def fine():  # type: ignore[no-untyped-def]
    return _platform(128)


def _platform(elements: int):  # type: ignore[no-untyped-def]
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    platform = pd.platform.with_elements_per_segment(elements)
    return wheel_on_platform(platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                             rayleigh=pd.rayleigh)


def test_residual_is_exact_to_extended_round_off() -> None:
    """At the solution of ``Z x = b`` the residual is all cancellation: in double its
    error reaches 1e-17 of ``|Z| |x|``; in extended precision it stays within
    ``nnz_row * 5.4e-20`` of it, checked against the exact rational residual."""
    s = _platform(4)  # 462 dofs
    pencil = Pencil.of(s)
    w = float(rpm(643.5))
    z = pencil.values(w, w, modulus_ratios(s, [w])[:, 0])
    b = np.asarray(s.B[:, 0], dtype=complex)
    x = spla.splu(pencil.csc(z)).solve(b)
    got = pencil.residual(z, x, b)
    Z = pencil.csr(z)
    double = b - Z @ x
    bound = np.asarray(abs(Z) @ np.abs(x))
    worst_ext = worst_dbl = 0.0
    for i in range(0, s.n_dofs, 7):  # every seventh row, exactly
        lo, hi = Z.indptr[i], Z.indptr[i + 1]
        exact = [Fraction(b[i].real), Fraction(b[i].imag)]
        for zij, j in zip(Z.data[lo:hi], Z.indices[lo:hi], strict=True):
            a, c = Fraction(zij.real), Fraction(zij.imag)
            xr, xi = Fraction(x[j].real), Fraction(x[j].imag)
            exact[0] -= a * xr - c * xi
            exact[1] -= a * xi + c * xr
        ref = complex(float(exact[0]), float(exact[1]))
        worst_ext = max(worst_ext, abs(complex(got[i]) - ref) / bound[i] / (hi - lo))
        worst_dbl = max(worst_dbl, abs(double[i] - ref) / bound[i] / (hi - lo))
    assert worst_ext <= 5.4e-20
    assert worst_dbl > 1e3 * worst_ext  # the test tells the two apart


def test_accurate_outputs_agree_with_an_independent_factor(fine) -> None:  # type: ignore[no-untyped-def]
    """Paper's platform at 128 elements per segment (15,342 dofs; the smallest eigenvalue
    of its scaled K 4e-13, docs/fe.md "Where the mesh limits come from"), the imbalance's
    resonance at 643.5 rpm: the direct solve's force at O is 1.2e-2 off (measured), the
    refined one agrees with the refinement from an independent factor to 6e-7, within
    a few of its own last step (the accuracy extended precision leaves, 3.5e-7)."""
    s = fine
    assert s.n_dofs == 15342
    w = float(rpm(643.5))
    solves = FullSolves(s)
    direct = solves.outputs(1.0, w)
    accurate, moved = solves.accurate(1.0, w)
    assert moved < 1e-5
    # the independent refinement: another ordering, so another factor and round-off
    pencil = Pencil.of(s)
    z = pencil.values(w, w, modulus_ratios(s, [w])[:, 0])
    lu = spla.splu(pencil.csc(z), permc_spec="MMD_AT_PLUS_A")
    B = np.asarray(s.B, dtype=complex)
    x = lu.solve(B)
    Y = output_map(s, w)
    other_direct = Y @ x
    xe = x.astype(np.clongdouble)
    for _ in range(8):
        xe = xe + lu.solve(np.asarray(pencil.residual(z, xe, B), dtype=complex))
    other = np.asarray(Y.astype(np.clongdouble) @ xe, dtype=complex)
    forces = slice(0, 3)  # Fx, Fy, Fz for unit Fx, Fy inputs at the CoM
    scale = np.abs(accurate[forces, :2]).max()

    def dev(a: np.ndarray) -> float:
        return float(np.abs(a[forces, :2] - accurate[forces, :2]).max() / scale)

    assert dev(direct) > 3e-3  # the old reference: 1.2e-2 off at the peak
    assert dev(other_direct) > 1e-4  # 4.5e-4 (another factor, another error)
    # each refinement stagnates at its extended residual's round-off times the condition
    # (the last step, ``moved``: 3.5e-7); the two agree within a few of it (5.8e-7)
    assert dev(other) < 4 * moved


def test_dense_system_is_returned_as_solved() -> None:
    """A dense (massless, condensed) model has nothing to refine: the direct outputs."""
    s = _platform(4)
    dense = replace(s, M=s.M.toarray(), C=s.C.toarray(), K=s.K.toarray(),
                    G1=s.G1.toarray())
    w = float(rpm(643.5))
    got, moved = FullSolves(dense).accurate(1.0, w)
    assert moved == 0.0
    np.testing.assert_array_equal(got, FullSolves(dense).outputs(1.0, w))


def _check_args(speeds: np.ndarray) -> tuple:  # type: ignore[type-arg]
    return (DESIGN.wheel, check_disturbances(DESIGN.disturbances), speeds,
            DESIGN.wheel.abs_speed_range)


def _old_floor(s, rows, speeds: np.ndarray) -> float:  # type: ignore[no-untyped-def]
    """The floor the check accepted by before: one refinement step in double written out
    (SuperLU on ``dynamic_stiffness``'s sum), relative to each panel's largest output."""
    B = np.asarray(s.B, dtype=complex)
    panels = basis_check._panels(s.outputs)
    worst = 0.0
    for order, F, idx, _ in rows:
        for i in idx:
            w = order * speeds[i]
            Z = sp.csc_array(dynamic_stiffness(s, speeds[i], w), dtype=complex)
            lu = spla.splu(Z)
            X = lu.solve(B)
            Y = output_map(s, w)
            out, step = Y @ X @ F[i], Y @ lu.solve(B - Z @ X) @ F[i]
            worst = max(worst, max(float(np.abs(step[p]).max() / np.abs(out[p]).max())
                                   for p in panels))
    return worst


@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_a_basis_the_old_floor_passed_on_a_fine_mesh_is_refused(fine) -> None:  # type: ignore[no-untyped-def]
    """128 elements per segment (past the design file's cap; through the API): the 8
    modes are 1e-2 from the direct solves, within 10 times the old floor (4.9e-3: the old
    check passed them "at the solver's floor"), 5.5e-3 from the accurate solves (the
    model solved accurately, the test above; measured): refused, naming the model."""
    speeds = speed_grid(DESIGN, AnalysisSettings())[::4]
    red = mode_set(fine, 10).reduction(8)
    solves = FullSolves(fine)
    err, rows, _ = basis_check._compared(red, solves, *_check_args(speeds))
    assert 1e-4 < err <= 10 * _old_floor(fine, rows, speeds)  # the old check's pass
    with pytest.raises(InputError, match=r"error 0\.005\d* against the full model of 15342 "
                                         r"dofs solved accurately"):
        select_by_response([(8, red)], fine, *_check_args(speeds), tol=1e-4, solves=solves)


def test_a_basis_within_the_tolerance_of_the_accurate_solves_is_accepted() -> None:
    """48 elements per segment, the whole sweep: the direct solves are 1.4e-4 off at the
    speeds compared (measured: docs/fe.md, "Where the mesh limits come from"), the 8
    modes 1.7e-4 from them and 3.6e-5 from the accurate solves (the model's own error
    at 16 elements, where the direct solves are accurate, is 3.6e-5 too): accepted."""
    s = _platform(48)
    speeds = speed_grid(DESIGN, AnalysisSettings())
    red = mode_set(s, 10).reduction(8)
    n, check = select_by_response([(8, red)], s, *_check_args(speeds), tol=1e-4)
    assert n == 8 and check.accurate and check.errors[0] > 1e-4
    assert check.error < 1e-4
