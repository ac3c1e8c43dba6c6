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
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.control.piezo.materials import DEFAULT_MATERIAL, PiezoMaterial
from wheeliso.errors import InputError, check_positive
from wheeliso.fe.section import RectangularSection

FloatArray = NDArray[np.float64]

__all__ = [
    "PiezoLayer",
    "LaminatedSection",
    "PiezoBeamElement",
    "InPlaneMatrices",
    "intelligent_section",
    "bimorph_section",
    "in_plane_matrices",
    "embed_in_frame",
    "frame_dofs",
    "ELEMENT_DOFS",
]

#: Order of the element's in-plane dofs (node 1 then node 2), ``theta = +dw/dx``.
ELEMENT_DOFS = ("w1", "theta1", "w2", "theta2")

_ROT = np.array([0.0, 1.0, 0.0, -1.0])  # -(N'(L) - N'(0)) picks theta1 - theta2


@dataclass(frozen=True)
class PiezoLayer:
    """A piezo layer bonded on one face of the host.

    Parameters
    ----------
    thickness : float
        Layer thickness ``tp`` [m], > 0.
    side : {"top", "bottom"}
        Face of the host (+z or -z); several layers on one face stack outward in order.
    role : {"sensor", "actuator"}
        How the layer is wired; used to pick defaults, not by the matrices.
    material : PiezoMaterial
        Defaults to :data:`~wheeliso.control.piezo.materials.DEFAULT_MATERIAL`.
    name : str
        Label used in output names (defaults to ``"<role>_<side>"``).
    """

    thickness: float
    side: Literal["top", "bottom"]
    role: Literal["sensor", "actuator"]
    material: PiezoMaterial = DEFAULT_MATERIAL
    name: str = ""

    def __post_init__(self) -> None:
        check_positive("piezo layer thickness", self.thickness)
        if self.side not in ("top", "bottom"):
            raise InputError(f"layer side must be 'top' or 'bottom', got {self.side!r}")
        if self.role not in ("sensor", "actuator"):
            raise InputError(f"layer role must be 'sensor' or 'actuator', got {self.role!r}")
        if not self.name:
            object.__setattr__(self, "name", f"{self.role}_{self.side}")


@dataclass(frozen=True)
class LaminatedSection:
    """Host strip plus piezo layers, all of width ``width`` (immutable).

    Parameters
    ----------
    width : float
        Strip width ``b`` [m].
    host_thickness : float
        Host depth ``tb`` [m], >= 0 (0 for a pure bimorph: the layers are the host).
    host_modulus, host_density : float
        Host ``E`` [Pa] and density [kg/m^3]; ignored when ``host_thickness == 0``.
    layers : tuple of PiezoLayer
    host_shear_modulus : float, optional
        Host ``G`` [Pa]; needed only for the torsion of the laminate (:attr:`GJ`), used
        by the 3-D frame.
    """

    width: float
    host_thickness: float
    host_modulus: float
    host_density: float
    layers: tuple[PiezoLayer, ...] = ()
    host_shear_modulus: float | None = None

    def __post_init__(self) -> None:
        check_positive("width", self.width)
        check_positive("host_thickness", self.host_thickness, allow_zero=True)
        if self.host_thickness > 0.0:
            check_positive("host_modulus", self.host_modulus)
            check_positive("host_density", self.host_density, allow_zero=True)
        elif not self.layers:
            raise InputError("host_thickness = 0 needs at least one piezo layer")
        object.__setattr__(self, "layers", tuple(self.layers))
        if self.host_shear_modulus is not None:
            check_positive("host_shear_modulus", self.host_shear_modulus)
        names = [layer.name for layer in self.layers]
        if len(set(names)) != len(names):
            raise InputError(f"piezo layer names must be unique, got {names}")

    # ---------------------------------------------------------------- geometry
    def layer_bounds(self) -> list[tuple[float, float]]:
        """``(z_low, z_high)`` of every layer from the host mid-plane [m]."""
        top = bottom = 0.5 * self.host_thickness
        out = []
        for layer in self.layers:
            if layer.side == "top":
                out.append((top, top + layer.thickness))
                top += layer.thickness
            else:
                out.append((-bottom - layer.thickness, -bottom))
                bottom += layer.thickness
        return out

    def _plies(self) -> list[tuple[float, float, float, float]]:
        """``(z_low, z_high, modulus, density)`` of host and layers."""
        h = 0.5 * self.host_thickness
        plies = [(-h, h, self.host_modulus, self.host_density)] if h > 0 else []
        for layer, (lo, hi) in zip(self.layers, self.layer_bounds(), strict=True):
            plies.append((lo, hi, layer.material.cp, layer.material.density))
        return plies

    @property
    def neutral_axis(self) -> float:
        """Modulus-weighted centroid from the host mid-plane [m] (0 when symmetric)."""
        num = sum(E * (hi**2 - lo**2) / 2.0 for lo, hi, E, _ in self._plies())
        return num / sum(E * (hi - lo) for lo, hi, E, _ in self._plies())

    def layer_arm(self, layer: int | str) -> float:
        """Signed arm ``z`` of a layer's mid-plane from the neutral axis [m]."""
        lo, hi = self.layer_bounds()[self.layer_index(layer)]
        return 0.5 * (lo + hi) - self.neutral_axis

    def layer_index(self, layer: int | str) -> int:
        """Index of a layer given by index or name; raises naming the known layers."""
        names = [lay.name for lay in self.layers]
        if isinstance(layer, str):
            if layer not in names:
                raise InputError(f"unknown piezo layer {layer!r}; available: {names}")
            return names.index(layer)
        i = int(layer)
        if not 0 <= i < len(names):
            raise InputError(f"piezo layer index {layer} out of range 0..{len(names) - 1}")
        return i

    # ---------------------------------------------------------------- resultants
    @property
    def EI(self) -> float:
        """Bending stiffness about the neutral axis (in the bending plane) [N m^2]."""
        zn = self.neutral_axis
        b = self.width
        return sum(
            E * b * ((hi - zn) ** 3 - (lo - zn) ** 3) / 3.0 for lo, hi, E, _ in self._plies()
        )

    @property
    def EI_host(self) -> float:
        """Bending stiffness of the host alone about its mid-plane [N m^2]."""
        return self.host_modulus * self.width * self.host_thickness**3 / 12.0

    @property
    def EA(self) -> float:
        """Axial stiffness [N]."""
        return sum(E * self.width * (hi - lo) for lo, hi, E, _ in self._plies())

    @property
    def EI_lateral(self) -> float:
        """Bending stiffness about the thickness axis (out of the bending plane) [N m^2]."""
        return sum(E * (hi - lo) * self.width**3 / 12.0 for lo, hi, E, _ in self._plies())

    @property
    def mass_per_length(self) -> float:
        """``rho A`` of host and layers [kg/m]."""
        return sum(rho * self.width * (hi - lo) for lo, hi, _, rho in self._plies())

    @property
    def total_thickness(self) -> float:
        """Host plus layers [m]."""
        return self.host_thickness + sum(layer.thickness for layer in self.layers)

    # ---------------------------------------------------------------- torsion
    def _shear_plies(self) -> list[tuple[float, float, float]]:
        """``(z_low, z_high, shear modulus)`` of host and layers."""
        h = 0.5 * self.host_thickness
        plies = []
        if h > 0:
            if self.host_shear_modulus is None:
                raise InputError("host_shear_modulus is needed for the torsion (GJ) of a "
                                 "laminate with a host; give the host's G [Pa]")
            plies.append((-h, h, self.host_shear_modulus))
        for layer, (lo, hi) in zip(self.layers, self.layer_bounds(), strict=True):
            plies.append((lo, hi, layer.material.Gp))
        return plies

    @property
    def shear_centre_height(self) -> float:
        """Shear-modulus-weighted centroid from the host mid-plane [m]: the height about
        which the plies twist (0 when symmetric; docs/control.md, "Torsion")."""
        plies = self._shear_plies()
        num = sum(G * (hi**2 - lo**2) / 2.0 for lo, hi, G in plies)
        return num / sum(G * (hi - lo) for lo, hi, G in plies)

    def _torsion_term(self, z: float) -> float:
        """``F(z) = sign(z) J_rect(b, 2 |z|) / 2`` [m^4]: half the corrected rectangle
        torsion constant of the strip of thickness ``2 |z|`` (odd in ``z``)."""
        if z == 0.0:
            return 0.0
        return float(np.sign(z)) * RectangularSection(self.width, 2.0 * abs(z)).J / 2.0

    @property
    def GJ(self) -> float:
        """Saint-Venant torsional stiffness of host and layers [N m^2].

        One formula for every ply: ``GJ = sum_i G_i (F(hi_i - zG) - F(lo_i - zG))``
        with :meth:`_torsion_term` ``F`` and ``zG`` the :attr:`shear_centre_height`;
        for one material it telescopes to ``G J`` of the steel strip's corrected
        rectangle formula (:attr:`wheeliso.fe.section.RectangularSection.J`) of the
        whole thickness (derivation: docs/control.md, "Torsion of the laminate").
        """
        zg = self.shear_centre_height
        return sum(G * (self._torsion_term(hi - zg) - self._torsion_term(lo - zg))
                   for lo, hi, G in self._shear_plies())

    @property
    def GJ_host(self) -> float:
        """Torsional stiffness of the host alone [N m^2], as the FE strip has it:
        ``G J_rect(b, tb)`` (0 without a host)."""
        if self.host_thickness == 0.0:
            return 0.0
        if self.host_shear_modulus is None:
            raise InputError("host_shear_modulus is needed for the torsion (GJ) of a "
                             "laminate with a host; give the host's G [Pa]")
        return self.host_shear_modulus * RectangularSection(self.width,
                                                            self.host_thickness).J


def intelligent_section(
    *,
    width: float,
    host_thickness: float,
    host_modulus: float,
    host_density: float,
    sensor_thickness: float,
    actuator_thickness: float,
    material: PiezoMaterial = DEFAULT_MATERIAL,
    host_shear_modulus: float | None = None,
) -> LaminatedSection:
    """The section of Zhou & Li (2012) Fig. 9: actuator on top, sensor on the bottom.

    Paper values (Table 1): ``width = 0.010``, ``host_thickness = 0.0015``,
    ``host_modulus = 2.1e11``, ``sensor_thickness = actuator_thickness = 0.00025`` m;
    the host density is not given.
    """
    layers = (
        PiezoLayer(actuator_thickness, "top", "actuator", material, "actuator"),
        PiezoLayer(sensor_thickness, "bottom", "sensor", material, "sensor"),
    )
    return LaminatedSection(
        width=width, host_thickness=host_thickness, host_modulus=host_modulus,
        host_density=host_density, layers=layers, host_shear_modulus=host_shear_modulus,
    )


def bimorph_section(
    *, width: float, layer_thickness: float, material: PiezoMaterial
) -> LaminatedSection:
    """Two equal piezo layers and no host (``layers: "top"``, ``"bottom"``)."""
    layers = (
        PiezoLayer(layer_thickness, "top", "actuator", material, "top"),
        PiezoLayer(layer_thickness, "bottom", "actuator", material, "bottom"),
    )
    return LaminatedSection(
        width=width, host_thickness=0.0, host_modulus=0.0, host_density=0.0, layers=layers
    )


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
