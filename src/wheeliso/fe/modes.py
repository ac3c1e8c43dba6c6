"""Mode shapes at every node, for drawing in 3-D (compute only; no plotting here)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError
from wheeliso.models.fe_data import MeshData
from wheeliso.models.modal_basis import oscillatory, undamped_modes
from wheeliso.models.system import SecondOrderSystem

__all__ = ["NodalModes", "nodal_mode_shapes"]


@dataclass(frozen=True, eq=False)
class NodalModes:
    """Modes of a FE system expanded to all nodes.

    Attributes
    ----------
    frequencies_hz : ndarray, shape ``(n_modes,)``
        Damped natural frequencies ``Im(lambda)/2 pi`` (undamped ``omega/2 pi`` at rest).
    eigenvalues : ndarray of complex, shape ``(n_modes,)``
        ``lambda`` [rad/s] (purely imaginary for the undamped case).
    shapes : ndarray, shape ``(n_modes, nn, 6)``
        Nodal displacements ``ux, uy, uz, rx, ry, rz`` of each mode (complex if rotating),
        normalised to a largest translation of 1; clamped nodes are zero.
    mesh : MeshData
        The undeformed mesh and its node sets (wheel node, plate nodes, clamps).
    """

    frequencies_hz: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    shapes: NDArray[np.complex128]
    mesh: MeshData

    @property
    def nodes(self) -> NDArray[np.float64]:
        """Undeformed node coordinates [m], shape (nn, 3)."""
        return self.mesh.nodes

    @property
    def elements(self) -> NDArray[np.int64]:
        """Element connectivity (0-based node indices), shape (ne, 2)."""
        return self.mesh.elements


def nodal_mode_shapes(
    system: SecondOrderSystem, *, n_modes: int = 7, speed: float = 0.0, damped: bool = False
) -> NodalModes:
    """The ``n_modes`` lowest modes of a FE system at spin ``speed`` [rad/s], at all nodes.

    Works for :func:`wheeliso.fe.model.wheel_on_platform` systems and their
    :func:`wheeliso.models.modal_basis.modal_reduction` (needs the system's ``fe`` data:
    mesh and expansion). With ``speed == 0`` and ``damped=False``
    the real undamped modes are returned; otherwise the complex modes of
    ``M q'' + (C + Omega G1) q' + K q = 0`` (``C`` included only if ``damped``; dense, so
    a full sparse system is bounded by ``MAX_DENSE_DOFS`` there).
    """
    fe = system.fe
    if fe is None:
        raise InputError(f"system {system.name!r} has no fe data: not a finite element system")
    X = fe.expansion
    nn = fe.mesh.n_nodes
    n = system.n_dofs
    if not 1 <= n_modes <= n:
        raise InputError(f"n_modes must be in [1, {n}], got {n_modes!r}")
    if speed == 0.0 and not damped:
        w2, phi = undamped_modes(system, n_modes)
        lam = 1j * np.sqrt(w2)
        vecs = phi.astype(complex)
    else:
        base = system if damped else system.with_damping(system.C * 0.0)
        A = base.state_matrices(speed)[0]
        lam_all, v_all = np.linalg.eig(A)
        pos = np.flatnonzero(oscillatory(lam_all))
        order = pos[np.argsort(lam_all.imag[pos])][:n_modes]
        lam, vecs = lam_all[order], v_all[:n, order]
    u = np.asarray(X @ vecs).T.reshape(len(lam), nn, 6)
    for i in range(len(lam)):
        tr = u[i, :, :3]
        j = np.unravel_index(np.argmax(np.abs(tr)), tr.shape)
        u[i] /= tr[j] if abs(tr[j]) > 0 else 1.0
    return NodalModes(
        frequencies_hz=lam.imag / (2 * np.pi), eigenvalues=lam, shapes=u, mesh=fe.mesh,
    )
