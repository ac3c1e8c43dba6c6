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
LU of ``T`` per step), started from the dense solution's eigenpair, converges in two to
four steps to the eigenvalue of the data ``M, D, K`` to their own conditioning: a one-ulp
change of every entry of ``M, C, K`` moves the table's eigenvalues by < 1e-10 relative
(tests/control/test_damping_refined.py).
"""

from __future__ import annotations

import logging

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from wheeliso.models.system import SecondOrderSystem

__all__ = ["refine_eigenvalue"]

log = logging.getLogger("wheeliso.control")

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


def _pencil(system: SecondOrderSystem, speed: float
            ) -> tuple[sp.csc_array, sp.csc_array, sp.csc_array]:
    def csc(a: object) -> sp.csc_array:
        return sp.csc_array(a)

    return csc(system.M), csc(system.C) + speed * csc(system.G1), csc(system.K)


def refine_eigenvalue(system: SecondOrderSystem, speed: float, lam: complex,
                      q: NDArray[np.complex128]) -> complex:
    """The eigenvalue of ``M s^2 + (C + speed G1) s + K`` near ``lam`` [rad/s], Newton's
    method from the eigenpair ``(lam, q)`` (``q``: the displacement part of a dense
    eigenvector), normalised on ``q``'s largest entry. Returns ``lam`` unchanged (and
    logs why) if Newton does not settle within :data:`MAX_STEPS` or drifts further than
    :data:`DRIFT` from it."""
    from scipy.sparse.linalg import splu

    M, D, K = _pencil(system, speed)
    x = np.asarray(q, dtype=complex)
    j = int(np.argmax(np.abs(x)))
    x = x / x[j]
    lam0 = new = complex(lam)
    for _ in range(MAX_STEPS):
        T = (new * new) * M + new * D + K
        u = splu(T.tocsc()).solve((2 * new) * (M @ x) + D @ x)
        step = 1.0 / complex(u[j])
        new, x = new - step, u * step
        if abs(step) <= SETTLED * abs(new):
            break
    else:
        log.warning("eigenvalue %s: Newton on the pencil did not settle; kept LAPACK's", lam)
        return lam0
    if abs(new - lam0) > DRIFT * abs(lam0):
        log.warning("eigenvalue %s: Newton on the pencil went to %s; kept LAPACK's", lam, new)
        return lam0
    return new
