"""Eigenvalues of a few modes refined on the second-order pencil (the damping table's).

A dense eigensolution of the first-order matrix ``A = [[0, I], [-M^-1 K, -M^-1 D]]`` of an
FE platform gives each eigenvalue to about ``eps ||B||`` (``B`` the matrix LAPACK's
``geev`` balances ``A`` to), whatever the state scaling: with stiffness-proportional
damping the stiffest FE modes are overdamped with real eigenvalues near ``-bb w^2``
(about -5.5e10 1/s on the paper's platform at 4 elements per segment), so ``||B||`` is at
least that spectral radius and the low modes' damping ratios keep about five significant
digits (a one-ulp change of ``A`` moves them by up to 1e-5 relative). No diagonal
similarity lowers a spectral radius. Newton's method on the pencil itself,
``T(lambda) x = (lambda^2 M + lambda D + K) x = 0`` with ``D = C + Omega G1`` (one sparse
LU of ``T`` per step; a dense solve on a small dense model), started from the dense
solution's eigenpair, converges in two steps to the eigenvalue of the data ``M, D, K``
to their own conditioning: a one-ulp change of every entry of ``M, C, K`` moves the
table's eigenvalues by < 1e-10 relative (tests/control/test_damping_refined.py).
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from wheeliso.models.sparse_linalg import to_dense
from wheeliso.models.system import SecondOrderSystem

__all__ = ["refine_eigenvalues"]

log = logging.getLogger("wheeliso.control")
ComplexArray = NDArray[np.complex128]

#: Newton steps at most; from a dense eigenpair (1e-6 off) two reach round-off.
MAX_STEPS = 8
#: A step below this (relative) ends the iteration: Newton converges quadratically, so
#: the value after a step ``d`` is within about ``d^2`` of the root; the steps' own
#: round-off, from the sparse LU of ``T`` (whose entries reach ``||K||``), is 1e-12 to
#: 8e-11 relative on the paper's platform.
SETTLED = 1e-9
#: A refined eigenvalue further than this (relative) from its start is another mode's:
#: the dense solution is accurate to ~1e-5 relative, the nearest other mode of the table
#: on the paper's platform is 5e-3 away.
DRIFT = 1e-4


def _solver(system: SecondOrderSystem, speed: float
            ) -> Callable[[complex, ComplexArray], tuple[ComplexArray, ComplexArray]]:
    """``(lam, x) -> (T(lam)^-1 T'(lam) x, T'(lam) x)`` for ``system``'s pencil: a sparse LU on
    a sparse system (the FE platform), a dense solve on a dense one (a Ritz basis)."""
    if system.is_sparse:
        from scipy.sparse.linalg import splu

        M, K = sp.csc_array(system.M), sp.csc_array(system.K)
        D = sp.csc_array(system.C) + speed * sp.csc_array(system.G1)

        def sparse(lam: complex, x: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
            dTx = (2 * lam) * (M @ x) + D @ x
            T = ((lam * lam) * M + lam * D + K).tocsc()
            return np.asarray(splu(T).solve(dTx), dtype=complex), dTx

        return sparse
    Md, Cd, Kd, Gd = (to_dense(a, name=system.name)
                      for a in (system.M, system.C, system.K, system.G1))
    Dd = Cd + speed * Gd

    def dense(lam: complex, x: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
        dTx = (2 * lam) * (Md @ x) + Dd @ x
        return np.asarray(np.linalg.solve((lam * lam) * Md + lam * Dd + Kd, dTx),
                          dtype=complex), dTx

    return dense


def refine_eigenvalues(system: SecondOrderSystem, speed: float, lam: ArrayLike,
                       q: ArrayLike) -> ComplexArray:
    """The eigenvalues of ``M s^2 + (C + speed G1) s + K`` near ``lam`` [rad/s] (k,), each by
    Newton's method from its eigenpair ``(lam[i], q[:, i])`` (``q`` (n, k): the
    displacement parts of dense eigenvectors), normalised on the largest entry of the
    start vector. An eigenvalue whose iteration does not settle within
    :data:`MAX_STEPS`, or drifts further than :data:`DRIFT` from its start, is returned
    unchanged (and logged)."""
    lam0 = np.atleast_1d(np.asarray(lam, dtype=complex))
    Q = np.asarray(q, dtype=complex).reshape(system.n_dofs, lam0.size)
    solve = _solver(system, float(speed))
    return np.array([_newton(solve, complex(v), Q[:, i]) for i, v in enumerate(lam0)],
                    dtype=complex)


def _newton(solve: Callable[[complex, ComplexArray], tuple[ComplexArray, ComplexArray]],
            lam: complex, q: ComplexArray) -> complex:
    j = int(np.argmax(np.abs(q)))
    x = q / q[j]
    new = lam
    for _ in range(MAX_STEPS):
        u, _ = solve(new, x)
        step = 1.0 / complex(u[j])
        new, x = new - step, u * step
        if abs(step) <= SETTLED * abs(new):
            break
    else:
        log.warning("eigenvalue %s: Newton on the pencil did not settle; kept LAPACK's", lam)
        return lam
    if abs(new - lam) > DRIFT * abs(lam):
        log.warning("eigenvalue %s: Newton on the pencil went to %s; kept LAPACK's", lam, new)
        return lam
    return new
