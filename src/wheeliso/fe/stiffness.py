"""Effective stiffness of the platform at A and its decoupled support at S.

Zhou & Li (2012) section 3.3.1 / Eq. (6), after Ref. [22]: unit loads at A on the rigid
upper plate (base clamped) give the 6x6 compliance ``B_A``; ``K_A = B_A^-1``. A diagonal
support ``Ks = diag(kx, ky, kz, ka, kb, kg)`` at a point S a distance ``hAS`` below A
gives ``K_A = T^T Ks T`` with the displacement transfer A -> S
``T = I + (T[0, 4] = -hAS, T[1, 3] = +hAS)``, hence::

    K_A[0,0] = kx   K_A[1,1] = ky   K_A[2,2] = kz   K_A[5,5] = kg
    K_A[3,3] = ka + hAS^2 ky        K_A[4,4] = kb + hAS^2 kx
    K_A[0,4] = -hAS kx              K_A[1,3] = +hAS ky
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError
from wheeliso.fe.assembly import assemble, check_constrained, constrain
from wheeliso.fe.mesh import FrameMesh
from wheeliso.models.six_dof import FREE_BASE_DOF_NAMES
from wheeliso.models.sparse_linalg import factorize_spd, is_sparse
from wheeliso.models.support import displacement_transfer

if TYPE_CHECKING:
    from wheeliso.fe.isolator import Isolator
    from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = [
    "EffectiveStiffness",
    "effective_stiffness",
    "model_effective_stiffness",
    "compliance_at_master",
    "support_transfer",
    "KS_LABELS",
    "KA_LABELS",
]

#: Labels of the diagonal of ``Ks`` (Zhou & Li 2012 notation).
KS_LABELS = ("kx", "ky", "kz", "ka", "kb", "kg")
#: Labels of the rows/columns of ``K_A``.
KA_LABELS = ("x", "y", "z", "alpha", "beta", "gamma")


#: The small-angle displacement transfer to a point ``h`` below (one definition, shared
#: with the reduced model: Zhou & Li 2012 appendix, ``Tsx1``).
support_transfer = displacement_transfer


@dataclass(frozen=True, eq=False)
class EffectiveStiffness:
    """Result of :func:`effective_stiffness`.

    Attributes
    ----------
    K_A : ndarray, shape (6, 6)
        Stiffness at A, rows/columns ``x, y, z, alpha, beta, gamma`` [N/m, N, N m/rad].
    Ks : ndarray, shape (6,)
        Diagonal support stiffness at S ``kx, ky, kz, ka, kb, kg``.
    h_AS : float
        Distance of S below A [m] (mean of the x-z and y-z plane values).
    h_AS_xz, h_AS_yz : float
        ``-K_A[0,4]/K_A[0,0]`` and ``K_A[1,3]/K_A[1,1]`` [m].
    residual : float
        Part of ``K_A`` a diagonal support at S cannot represent: relative Frobenius norm
        of ``K_A - T^T diag(Ks) T`` after scaling both by ``diag(K_A)^-1/2`` on each side
        (so the measure does not depend on the units of lengths and angles).
    """

    K_A: FloatArray
    Ks: FloatArray
    h_AS: float
    h_AS_xz: float
    h_AS_yz: float
    residual: float

    labels = KA_LABELS  # rows/columns of K_A
    ks_labels = KS_LABELS  # entries of Ks

    def as_dict(self) -> dict[str, float]:
        """``{"kx": ..., "kg": ..., "h_AS": ..., "residual": ...}``."""
        out = {k: float(v) for k, v in zip(KS_LABELS, self.Ks, strict=True)}
        out["h_AS"] = self.h_AS
        out["residual"] = self.residual
        return out

    def K_fit(self) -> FloatArray:
        """``T^T diag(Ks) T``: the stiffness at A of the fitted diagonal support."""
        T = support_transfer(self.h_AS)
        return T.T @ np.diag(self.Ks) @ T


def compliance_at_master(mesh: FrameMesh) -> FloatArray:
    """Compliance ``B_A`` (6x6) of the rigid master node 0 (unit loads at the master):
    one sparse factorisation of the constrained stiffness, six right-hand sides."""
    if 0 not in mesh.rigid:
        raise InputError("mesh: node 0 must be the rigid master (the plate centre A)")
    K, _ = assemble(mesh)
    cf = constrain(mesh)
    Kq = cf.T.T @ K @ cf.T
    factor = check_constrained(Kq, cf.dofs)
    sl = cf.node_slice(0)
    E = np.zeros((Kq.shape[0], 6))
    E[sl, :] = np.eye(6)
    X = factor.solve(E)
    B = X[sl, :]
    return 0.5 * (B + B.T)


def effective_stiffness(
    platform: Isolator | FrameMesh,
) -> EffectiveStiffness:
    """Effective stiffness ``K_A`` at A and its decomposition into ``Ks`` and ``hAS``.

    Parameters
    ----------
    platform : Isolator or FrameMesh
        An isolator (:class:`~wheeliso.fe.isolator.Isolator`, meshed with its master at
        A) or a mesh whose node 0 is the rigid master at A.
    """
    mesh = platform if isinstance(platform, FrameMesh) else platform.mesh(master_height=0.0)
    K_A = np.linalg.inv(compliance_at_master(mesh))
    return _decomposed(0.5 * (K_A + K_A.T))


def model_effective_stiffness(system: SecondOrderSystem) -> EffectiveStiffness | None:
    """:func:`effective_stiffness` of the isolator a wheel-on-platform model was built on
    (:func:`wheeliso.fe.model.wheel_on_platform`, clamped), from the model's own ``K``:
    no mesh or assembly of its own, and the factorisation of ``K`` the build's check made
    (:func:`~wheeliso.models.sparse_linalg.factorize_spd` keeps it by content).

    The model's node 1 (its first six dofs) is the rigid master at the wheel CoM F,
    ``h_AF`` above A on the same rigid plate: unit loads there give the compliance
    ``B_F``, and the rigid transfer ``u_F = T u_A`` (``T``: :func:`support_transfer` of
    ``-h_AF``) gives ``K_A = T^T B_F^-1 T`` (the same matrix as the mesh's with the master
    at A, to rounding). A condensed model (no beam mass) is ``B_F^-1`` already. ``None``
    for a model this does not describe: no FE data, a free base, a two-body wheel's
    flywheel dofs, a modal reduction.
    """
    fe = system.fe
    if (fe is None or system.basis is not None or system.n_dofs != fe.expansion.shape[1]
            or system.rotor_map is None or system.wheel_map is not None
            or not np.array_equal(system.rotor_map, np.eye(6, system.n_dofs))
            or system.dofs[-6:] == FREE_BASE_DOF_NAMES):
        return None
    K = system.K
    if not is_sparse(K) and (fe.include_beam_mass or K.shape != (6, 6)):
        return None
    if is_sparse(K):
        E = np.zeros((system.n_dofs, 6))
        E[:6, :] = np.eye(6)
        B = factorize_spd(K, system.dofs).solve(E)[:6, :]
        K_F = np.linalg.inv(0.5 * (B + B.T))
    else:  # the exact static condensation onto node 1
        K_F = np.asarray(K, dtype=float)
    T = support_transfer(-fe.h_AF)
    K_A = T.T @ (0.5 * (K_F + K_F.T)) @ T
    return _decomposed(0.5 * (K_A + K_A.T))


def _decomposed(K_A: FloatArray) -> EffectiveStiffness:
    """``K_A`` (symmetric) and its decomposition into ``Ks`` and ``hAS`` (Eq. 6)."""
    h_xz = -K_A[0, 4] / K_A[0, 0]
    h_yz = K_A[1, 3] / K_A[1, 1]
    h = 0.5 * (h_xz + h_yz)
    Ks = np.array([
        K_A[0, 0], K_A[1, 1], K_A[2, 2],
        K_A[3, 3] - h**2 * K_A[1, 1], K_A[4, 4] - h**2 * K_A[0, 0], K_A[5, 5],
    ])
    T = support_transfer(h)
    fit = T.T @ np.diag(Ks) @ T
    d = 1.0 / np.sqrt(np.abs(np.diag(K_A)))
    scale = np.outer(d, d)
    residual = float(np.linalg.norm((K_A - fit) * scale) / np.linalg.norm(K_A * scale))
    return EffectiveStiffness(
        K_A=K_A, Ks=Ks, h_AS=float(h), h_AS_xz=float(h_xz), h_AS_yz=float(h_yz),
        residual=residual,
    )
