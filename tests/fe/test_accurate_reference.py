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
import scipy.sparse.linalg as spla

from wheeliso.analysis.basis_check import FullSolves
from wheeliso.analysis.response_solve import modulus_ratios, output_map
from wheeliso.fe.model import wheel_on_platform
from wheeliso.models.pencil import EXTENDED, Pencil
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.units import rpm

pytestmark = pytest.mark.skipif(not EXTENDED, reason="numpy's longdouble is double here")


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


def test_accurate_outputs_agree_with_an_independent_factor() -> None:
    """Paper's platform at 128 elements per segment (15,342 dofs; the smallest eigenvalue
    of its scaled K 4e-13, docs/fe.md "Where the mesh limits come from"), the imbalance's
    resonance at 643.5 rpm: the direct solve's force at O is 1.2e-2 off (measured), the
    refined one agrees with the refinement from an independent factor to 6e-7, within
    a few of its own last step (the accuracy extended precision leaves, 3.5e-7)."""
    s = _platform(128)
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
