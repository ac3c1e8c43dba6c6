"""Piezo-laminated Euler-Bernoulli beam element (Zhou & Li 2012, Eqs. 9-23).

One element bends in one plane. Local axis ``x`` along the beam, ``z`` across the
thickness; element dofs in the order ``[w1, theta1, w2, theta2]`` with
``theta = +dw/dx`` (cubic Hermite shape functions). The section is a host strip
(thickness ``tb``, may be zero) with piezo layers stacked outward on its top (+z) and
bottom (-z) faces, all of width ``b``; perfect bonding, bond layers neglected (paper
section 4.2).

Sign conventions (see ``docs/control.md``):

* Axial strain ``eps = -z w''`` with ``z`` measured from the modulus-weighted neutral
  axis (= the host mid-plane for the paper's symmetric section).
* A layer's voltage ``V`` is positive when its field is along its poling direction,
  ``E3 = V / tp``. Layer ``i`` with signed arm ``z_i`` (mid-plane of the layer) gives the
  coupling column (Eqs. 14-15)::

      K_uf[:, i] = e31 b z_i [0, 1, 0, -1]^T           e31 = d31 cp   (Eq. 12)
      K_ff[i, i] = eps33_beam b L / tp

  and the element equations read::

      M_uu d'' + K_uu d - K_uf V = F          (mechanical: the actuator load is +K_uf V)
      K_uf^T d + K_ff V = Q                   (electrical: Q = charge on the electrodes)

  With open electrodes (Q = 0) the layer voltage is ``-K_ff^-1 K_uf^T d`` and
  ``K*_uu = K_uu + K_uf K_ff^-1 K_uf^T`` (Eq. 16), stiffer than ``K_uu``.
* Sensor with a current amplifier (virtual ground, Eqs. 18-19):
  ``V_s = Rf dQ/dt = Rf K_uf[:, s]^T d'``. For a sensor on the bottom face of the
  paper's section (``z_s = -(tb + ts)/2``) this is exactly Eq. (20),
  ``V_s = Rf cp d31 z b (theta2' - theta1')`` with ``z = (tb + ts)/2``.
* Velocity feedback ``V_a = Gc V_s`` (Eq. 21) on an actuator ``a`` gives the load
  ``K_uf[:, a] Gc Rf K_uf[:, s]^T d'``; moved to the left-hand side it is the active
  damping (Eq. 23) ``C_eda = -Gc Rf K_uf[:, a] K_uf[:, s]^T``, rank one on the rotation
  dofs and positive semi-definite for ``Gc Rf > 0`` when sensor and actuator lie on
  opposite faces (``z_a z_s < 0``): the paper's ``C_eda = Gc Rf K_ufa K_fus`` with its
  (opposite) sign for ``K_uf``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.control.piezo.section import LaminatedSection
from wheeliso.errors import InputError, check_positive

FloatArray = NDArray[np.float64]

__all__ = [
    "PiezoBeamElement",
    "InPlaneMatrices",
    "in_plane_matrices",
    "embed_in_frame",
    "frame_dofs",
    "ELEMENT_DOFS",
]

#: Order of the element's in-plane dofs (node 1 then node 2), ``theta = +dw/dx``.
ELEMENT_DOFS = ("w1", "theta1", "w2", "theta2")

_ROT = np.array([0.0, 1.0, 0.0, -1.0])  # -(N'(L) - N'(0)) picks theta1 - theta2


@dataclass(frozen=True)
class InPlaneMatrices:
    """The element's bending-plane matrices, dofs ``[w1, theta1, w2, theta2]``.

    ``K`` is the stiffness with the chosen electrode condition, ``K_uu`` the
    short-circuit (purely mechanical) one, ``M`` the consistent mass, ``K_uf`` the
    coupling (4, n_layers), ``K_ff`` the dielectric diagonal (n_layers, n_layers).
    """

    K: FloatArray
    K_uu: FloatArray
    M: FloatArray
    K_uf: FloatArray
    K_ff: FloatArray
    layers: tuple[str, ...]
    dofs: tuple[str, ...] = ELEMENT_DOFS


@dataclass(frozen=True)
class PiezoBeamElement:
    """A two-node piezo-laminated Euler-Bernoulli beam element of ``length`` [m]."""

    section: LaminatedSection
    length: float

    def __post_init__(self) -> None:
        check_positive("element length", self.length)

    # ------------------------------------------------------------ mechanical (Eq. 14)
    def stiffness_uu(self) -> FloatArray:
        """Short-circuit stiffness ``K_uu`` of host and layers (Hermite cubic)."""
        L = self.length
        k = self.section.EI / L**3
        return k * np.array(
            [
                [12.0, 6 * L, -12.0, 6 * L],
                [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                [-12.0, -6 * L, 12.0, -6 * L],
                [6 * L, 2 * L**2, -6 * L, 4 * L**2],
            ]
        )

    def mass(self) -> FloatArray:
        """Consistent mass ``M_uu`` of host and layers (rotary inertia neglected)."""
        L = self.length
        m = self.section.mass_per_length * L / 420.0
        return m * np.array(
            [
                [156.0, 22 * L, 54.0, -13 * L],
                [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                [54.0, 13 * L, 156.0, -22 * L],
                [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
            ]
        )

    # ------------------------------------------------------------ electrical (Eq. 15)
    def coupling(self) -> FloatArray:
        """``K_uf`` (4, n_layers): column i = ``e31 b z_i [0, 1, 0, -1]`` [C/m or N m/V]."""
        sec = self.section
        cols = [
            layer.material.e31 * sec.width * sec.layer_arm(i) * _ROT
            for i, layer in enumerate(sec.layers)
        ]
        return np.array(cols).T.reshape(4, len(cols))

    def dielectric(self) -> FloatArray:
        """``K_ff`` (n_layers, n_layers), diagonal ``eps33_beam b L / tp`` [F]."""
        b, L = self.section.width, self.length
        return np.diag(
            [lay.material.eps33_beam * b * L / lay.thickness for lay in self.section.layers]
        )

    def stiffness(self, *, electrodes: str | Sequence[str] = "open") -> FloatArray:
        """Stiffness with open (condensed, Eq. 16) or short-circuited electrodes.

        ``electrodes`` is ``"open"`` (every layer: ``K*_uu``, the paper's choice),
        ``"short"`` (``K_uu``) or one of those per layer.
        """
        n = len(self.section.layers)
        cond = [electrodes] * n if isinstance(electrodes, str) else list(electrodes)
        if len(cond) != n or any(c not in ("open", "short") for c in cond):
            raise InputError(
                f"electrodes must be 'open', 'short' or a list of those per layer ({n}), "
                f"got {electrodes!r}"
            )
        K = self.stiffness_uu()
        Kuf, Kff = self.coupling(), self.dielectric()
        for i, c in enumerate(cond):
            if c == "open":
                K = K + np.outer(Kuf[:, i], Kuf[:, i]) / Kff[i, i]
        return K

    # ------------------------------------------------------------ sensing / actuation
    def sensor_row(self, layer: int | str, Rf: float) -> FloatArray:
        """Row ``s`` (4,) with ``V_s = s @ d'`` for a current amplifier (Eqs. 19-20) [V s/m]."""
        check_positive("Rf", Rf)
        return float(Rf) * self.coupling()[:, self.section.layer_index(layer)].copy()

    def actuator_column(self, layer: int | str) -> FloatArray:
        """Nodal loads per actuator volt ``K_uf[:, a]`` (4,) (Eq. 22-23) [N m/V]."""
        return self.coupling()[:, self.section.layer_index(layer)].copy()

    def active_damping(
        self, *, sensor: int | str, actuator: int | str, Rf: float, Gc: float
    ) -> FloatArray:
        """Element active damping ``C_eda = -Gc Rf K_uf[:, a] K_uf[:, s]^T`` (Eq. 23)."""
        return -float(Gc) * np.outer(self.actuator_column(actuator), self.sensor_row(sensor, Rf))

    def actuator_loads(self, voltages: ArrayLike) -> FloatArray:
        """Equivalent nodal loads ``K_uf V`` (4,) for one voltage per layer [N, N m]."""
        V = np.asarray(voltages, dtype=float).reshape(-1)
        if V.size != len(self.section.layers):
            raise InputError(
                f"voltages must hold one value per layer ({len(self.section.layers)}), "
                f"got {V.size}"
            )
        for lay, v in zip(self.section.layers, V, strict=True):
            lay.material.check_voltage(v, lay.thickness, name=f"voltage of layer {lay.name!r}")
        return self.coupling() @ V


def in_plane_matrices(
    element: PiezoBeamElement, *, electrodes: str | Sequence[str] = "open"
) -> InPlaneMatrices:
    """The 4x4 bending-plane matrices of ``element`` for embedding in a 3-D frame."""
    return InPlaneMatrices(
        K=element.stiffness(electrodes=electrodes),
        K_uu=element.stiffness_uu(),
        M=element.mass(),
        K_uf=element.coupling(),
        K_ff=element.dielectric(),
        layers=tuple(lay.name for lay in element.section.layers),
    )


def frame_dofs(plane: str) -> tuple[list[int], FloatArray]:
    """Indices and signs of ``[w1, theta1, w2, theta2]`` in a 12-dof frame element.

    The frame's dofs are ``[ux, uy, uz, rx, ry, rz]`` at node 1 then node 2 (local axes,
    right-handed). Bending in the local ``x-y`` plane: ``w = uy``, ``theta = rz``
    (``= +dv/dx``). Bending in ``x-z``: ``w = uz``, ``theta = -ry`` (``ry = -dw/dx``).
    """
    if plane == "xy":
        return [1, 5, 7, 11], np.array([1.0, 1.0, 1.0, 1.0])
    if plane == "xz":
        return [2, 4, 8, 10], np.array([1.0, -1.0, 1.0, -1.0])
    raise InputError(f"bending plane must be 'xy' or 'xz', got {plane!r}")


def embed_in_frame(matrix: ArrayLike, plane: str) -> FloatArray:
    """Place a (4, 4) matrix, a (4,) vector or a (4, k) block into the 12-dof frame."""
    A = np.asarray(matrix, dtype=float)
    idx, sgn = frame_dofs(plane)
    if A.shape == (4, 4):
        out = np.zeros((12, 12))
        out[np.ix_(idx, idx)] = sgn[:, None] * A * sgn[None, :]
        return out
    if A.ndim in (1, 2) and A.shape[0] == 4:
        out = np.zeros((12,) + A.shape[1:])
        out[idx] = (sgn * A.T).T
        return out
    raise InputError(f"matrix must have shape (4, 4), (4,) or (4, k), got {A.shape}")
