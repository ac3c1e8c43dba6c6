"""The piezo-laminated section of a beam (Zhou & Li 2012, Eqs. 9-13, Fig. 9).

A host strip (thickness ``tb``, may be zero) with piezo layers stacked outward on its
top (+z) and bottom (-z) faces, all of width ``b``; perfect bonding, bond layers
neglected (paper section 4.2). Axial strain ``eps = -z w''`` with ``z`` measured from
the modulus-weighted neutral axis (= the host mid-plane for the paper's symmetric
section). The element built on it is :class:`~wheeliso.control.piezo.beam.PiezoBeamElement`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.piezo.materials import DEFAULT_MATERIAL, PiezoMaterial
from wheeliso.errors import InputError, check_positive
from wheeliso.fe.section import RectangularSection

FloatArray = NDArray[np.float64]

__all__ = ["PiezoLayer", "LaminatedSection", "intelligent_section", "bimorph_section"]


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
