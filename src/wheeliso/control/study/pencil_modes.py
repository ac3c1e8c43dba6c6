"""The damping table's modes from eigenvalues alone: shapes by inverse iteration.

The active-control study needs, of the FE platform (462 dofs, a 924-state first-order
form) before and after control, every eigenvalue (stability) but the shapes of the
oscillatory modes only (27 to 34 of 924: the stiff beam modes are overdamped), to type
them and match them by MAC (:func:`~wheeliso.control.study.damping_table.damping_table`).
A dense ``eig`` with eigenvectors costs 1.7x the ``eigvals`` of the same matrix (0.46
against 0.27 s; with the shapes below and their types, 0.32 s instead of 0.45 s after
control and 0.34 s instead of 0.51 s for ``modal`` before); here the eigenvalues come
from ``eigvals`` and each oscillatory mode's shape from its own pencil,
``T(lam) q = (lam^2 M + lam D + K) q = 0`` with ``D = C + speed G1``: one sparse LU of
``T`` at the eigenvalue (0.5 ms on that platform) and :data:`STEPS` solves with it from a
fixed start (inverse iteration). The dense
eigenvalue is within about 1e-5 relative of the pencil's (``eps`` times the balanced norm,
:mod:`~wheeliso.control.study.refine`), and the nearest other mode of the table is 5e-3
away on the paper's platform, so each solve takes the other modes' share down by about
2e-3: three leave some 1e-8, which types and matches like the dense eigenvector (the
table's six eigenvalues are then refined on the pencil, as before). The shapes have unit
kinetic energy and are typed on ``plant``, as :func:`~wheeliso.analysis.modal.modal` and
:meth:`~wheeliso.control.laws.law.ClosedLoop.modes` type theirs.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from wheeliso.analysis.modal import ModalResult, classify, energy_factor
from wheeliso.analysis.mode_filters import rigid_body
from wheeliso.control.laws.law import ClosedLoop
from wheeliso.models.modal_basis import oscillatory
from wheeliso.models.system import SecondOrderSystem

__all__ = ["pencil_modes", "closed_modes", "STEPS", "COLLAPSED"]

ComplexArray = NDArray[np.complex128]

#: Solves of inverse iteration per mode (one LU): each takes the other modes' share down
#: by ``abs(lam - lam_dense) / gap``, about 2e-3 on the paper's platform.
STEPS = 3

#: Kinetic-energy MAC above which two shapes of distinct eigenvalues are taken as one
#: vector: inverse iteration from one start at the two eigenvalues of a (nearly)
#: degenerate pair (a symmetric platform at rest) converges to the same vector, which
#: spans half the pair's space. Distinct modes of the paper's platform at the study's
#: speed reach 0.15; such a set is solved by the dense ``eig`` instead.
COLLAPSED = 0.99


def _shapes(system: SecondOrderSystem, speed: float, lam: ComplexArray) -> ComplexArray:
    """``q`` (n, k) with ``T(lam[j]) q[:, j] ~ 0``, each scaled to a largest entry of 1."""
    from scipy.sparse.linalg import splu

    M, K = sp.csc_array(system.M), sp.csc_array(system.K)
    D = sp.csc_array(system.C) + speed * sp.csc_array(system.G1)
    start = np.random.default_rng(0).standard_normal(system.n_dofs).astype(complex)
    out = np.empty((system.n_dofs, lam.size), dtype=complex)
    for j, v in enumerate(lam):
        lu = splu(((v * v) * M + v * D + K).tocsc())
        x = start
        for _ in range(STEPS):
            x = lu.solve(x)
            x = x / x[np.argmax(np.abs(x))]
        out[:, j] = x
    return out


def pencil_modes(system: SecondOrderSystem, speed: float, lam: ComplexArray, *,
                 plant: SecondOrderSystem | None = None, drop_rigid: bool = True
                 ) -> ModalResult | None:
    """The oscillatory modes among the eigenvalues ``lam`` of ``system``'s first-order form
    at ``speed`` [rad/s] (a sparse system without internal coordinates), sorted by
    frequency, the shapes solved on the pencil (module docstring) with unit kinetic
    energy, typed on ``plant`` (default ``system``). ``drop_rigid``: leave out rigid-body
    modes as :func:`~wheeliso.analysis.modal.modal` does (``False``: keep them, as
    :meth:`~wheeliso.control.laws.law.ClosedLoop.modes` does). None where two shapes
    came out as one vector (:data:`COLLAPSED`): the caller solves them by ``eig``."""
    plant = system if plant is None else plant
    keep = np.flatnonzero(oscillatory(lam))
    keep = keep[np.argsort(lam[keep].imag, kind="stable")]
    ev = np.asarray(lam[keep], dtype=complex)
    q = _shapes(system, float(speed), ev)
    U = energy_factor(plant)
    q = q / np.linalg.norm(U @ q, axis=0)
    w = U @ q  # unit columns: their kinetic-energy MACs
    alike = np.abs(w.conj().T @ w) ** 2 - np.eye(ev.size)
    if ev.size > 1 and float(alike.max()) > COLLAPSED:
        return None
    if drop_rigid:
        alive = ~rigid_body(system, ev[None], q[None])[0]
        ev, q = ev[alive], q[:, alive]
    types = classify(plant, [speed], q[None])[0]
    return ModalResult(speed=float(speed), eigenvalues=ev, shapes=q,
                       types=tuple(str(t) for t in types), dofs=plant.dofs)


def closed_modes(closed: ClosedLoop) -> tuple[ComplexArray, ModalResult]:
    """Every eigenvalue of ``closed.A`` and its oscillatory modes
    (:meth:`~wheeliso.control.laws.law.ClosedLoop.modes`): for a static law on a sparse
    system, by ``eigvals`` and :func:`pencil_modes` on its second-order closed loop;
    otherwise (or where two shapes came out as one) from one ``eig``."""
    cs = closed.system
    if cs is not None and cs.is_sparse and not cs.internal_dofs:
        lam = np.asarray(np.linalg.eigvals(closed.A), dtype=complex)
        got = pencil_modes(cs, closed.speed, lam, plant=closed.plant, drop_rigid=False)
        if got is not None:
            return lam, got
    eig = np.linalg.eig(closed.A)
    return np.asarray(eig[0], dtype=complex), closed.modes(eig)
