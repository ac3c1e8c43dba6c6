"""The Ritz basis of the active-control study: modes plus static actuator and input shapes.

Time responses and the exported state space of :mod:`wheeliso.control.study.run` run on
this basis (66 states instead of ~900 on the paper's platform, see :func:`control_basis`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import project_onto_basis, undamped_modes
from wheeliso.models.sparse_linalg import factorize_spd
from wheeliso.models.system import SecondOrderSystem

__all__ = ["project_loops", "control_basis"]


def project_loops(loops: FeedbackLoops, basis: ArrayLike) -> FeedbackLoops:
    """The loops on modal coordinates ``q = Phi eta``: ``S_v Phi`` and ``Phi^T B_a``.

    ``basis`` is ``modal_reduction(...).basis.vectors`` (n, N). The projected active
    damping is ``Phi^T C_c Phi``, so a positive semi-definite ``C_c`` stays so.
    """
    phi = np.asarray(basis, dtype=float)
    if phi.ndim != 2 or phi.shape[0] != loops.n_dofs:
        raise InputError(f"basis must be ({loops.n_dofs}, N), got shape {phi.shape}")
    return FeedbackLoops(loops.S_v @ phi, phi.T @ loops.B_a, loops.names)


def control_basis(
    system: SecondOrderSystem, loops: FeedbackLoops, n_modes: int, *,
    modes: NDArray[np.float64] | None = None,
) -> tuple[SecondOrderSystem, FeedbackLoops]:
    """``system`` and ``loops`` on a Ritz basis: ``n_modes`` undamped modes plus the static
    shapes ``K^-1 B_a`` (actuators) and ``K^-1 B`` (disturbance inputs).

    Why not modes alone: the piezo pairs act on beam curvature, which the low modes carry
    only in part; on a pure modal basis the controlled steady ``Fx_out`` of the paper's
    platform at the critical speed (Gc = 200, Rf = 1e5 Ohm, 4 elements per segment)
    converges slowly and not monotonically (1.11 / 1.20 / 1.42 / 1.60 N with 12 / 24 / 40 /
    200 modes, 1.3435 N full). With the static shapes added (residual flexibility, the
    usual mode-acceleration correction) it is 1.34352 / 1.34359 N with 12 / 24 modes
    against 1.34353 N for the full model. The basis is mass-orthonormalised and diagonalises
    ``K`` within its span (dofs ``q1..qN``, ``basis``, ``rotor_map`` projected).
    ``modes``: the ``n_modes`` undamped mode shapes (n, n_modes), when already solved
    (``modal_reduction(system, n_modes).basis.vectors[:, :n_modes]``, the same ones).
    """
    if not 1 <= n_modes <= system.n_dofs:
        raise InputError(f"n_modes must be in 1..{system.n_dofs}, got {n_modes}")
    phi = undamped_modes(system, n_modes)[1] if modes is None else np.asarray(modes)
    rhs = np.hstack([loops.B_a, system.B])
    static = factorize_spd(system.K, system.dofs, what=system.name).solve(
        rhs) if system.is_sparse else np.linalg.solve(system.K, rhs)
    Q, r = np.linalg.qr(np.hstack([phi, static]))
    keep = np.abs(np.diag(r)) > 1e-10 * np.abs(np.diag(r)).max()  # drop dependent shapes
    Q = Q[:, keep]
    w2, v = scipy.linalg.eigh(Q.T @ (system.K @ Q), Q.T @ (system.M @ Q))
    basis = Q @ v  # v^T (Q^T M Q) v = I
    red = project_onto_basis(system, w2, basis)
    red = replace(red, name=f"{system.name} [{n_modes} modes + {basis.shape[1] - n_modes} "
                  "static shapes]")
    return red, project_loops(loops, basis)
