"""The FE modes' solves (``sparse_linalg.lowest_modes``): QDLDL's ``L D L^T`` of the
Jacobi-scaled ``K`` in place of the build's SuperLU factor (issue 28, the modes stage at
10^5 dofs). Two checks on the paper's platform (Zhou & Li 2012), 4 and 16 elements per
segment (462 and 1902 dofs):

* against the old path, the same ARPACK call on the SuperLU factor's solves: the two are
  backward-stable factorisations of one matrix, so their eigenvalues differ by the solves'
  round-off, which the old path's own first-order error measures (each mode's Rayleigh
  quotient in the unfactored ``K``, ``M`` against its eigenvalue: the quotient's error is
  of second order in the vector's); the bound is 10x that, and 1e-12 at least;
* independent of any factor: each returned mode's Rayleigh quotient in the unfactored
  matrices equals its eigenvalue to the same bound, and the modes are ``M``-orthogonal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.fe.model import wheel_on_platform
from wheeliso.models import sparse_linalg as sl
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform

N_MODES = 40


def _system(eps: int) -> Any:
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    return wheel_on_platform(pd.platform.with_elements_per_segment(eps), design.wheel,
                             h_AF=pd.h_AF, h_AO=pd.h_AO, rayleigh=pd.rayleigh)


def _superlu_modes(K: Any, M: Any, factor: sl.SPDFactor) -> tuple[Any, Any]:
    w2, phi = spla.eigsh(sp.csr_array(K), k=N_MODES, M=sp.csr_array(M), sigma=0.0,
                         which="LM", OPinv=factor.operator(),
                         v0=sl._start_vector(factor.n), ncv=2 * N_MODES + 1, tol=0.0)
    order = np.argsort(w2)
    return w2[order], phi[:, order]


def _rayleigh(K: Any, M: Any, phi: Any) -> Any:
    return np.sum(phi * (K @ phi), 0) / np.sum(phi * (M @ phi), 0)


@pytest.mark.parametrize("eps", [4, 16])
def test_the_modes_equal_the_superlu_path_to_the_solves_accuracy(eps: int) -> None:
    system = _system(eps)
    K, M = system.K, system.M
    factor = sl.factorize_spd(K)
    w2_old, phi_old = _superlu_modes(K, M, factor)
    w2, phi = sl.lowest_modes(K, M, N_MODES, factor)
    bound = 10 * max(float(np.max(np.abs(_rayleigh(K, M, phi_old) / w2_old - 1))), 1e-13)
    assert np.max(np.abs(w2 / w2_old - 1)) <= bound
    assert np.max(np.abs(_rayleigh(K, M, phi) / w2 - 1)) <= bound
    mass = phi.T @ (M @ phi)
    d = np.sqrt(np.diag(mass))
    off = mass / np.outer(d, d) - np.eye(N_MODES)
    assert np.max(np.abs(off)) <= 1e-8  # ARPACK's M-orthogonal Lanczos basis, at tol 0


def test_a_zero_pivot_of_qdldl_falls_back_to_the_superlu_solves(
        monkeypatch: pytest.MonkeyPatch) -> None:
    system = _system(4)
    factor = sl.factorize_spd(system.K)

    def refuse(*_: object, **__: object) -> None:
        raise ValueError("Error in computing numerical factorization")

    monkeypatch.setattr(sl.qdldl, "Solver", refuse)
    w2, phi = sl.lowest_modes(system.K, system.M, N_MODES, factor)
    w2_old, phi_old = _superlu_modes(system.K, system.M, factor)
    np.testing.assert_array_equal(w2, w2_old)  # the same solves, the same ARPACK run
    np.testing.assert_array_equal(phi, phi_old)
