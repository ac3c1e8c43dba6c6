"""Piezoelectric material presets for laminated sensor/actuator beams.

A :class:`PiezoMaterial` holds the one-dimensional (beam) constants used by the
(e, E)-type constitutive law of Zhou & Li (2012) Eq. (12)::

    sigma_1 = cp eps_1 - e31 E_3          e31 = d31 cp              (Eq. 12)
    D_3     = e31 eps_1 + eps33_beam E_3  eps33_beam = eps33_T - d31^2 cp

``eps33_T`` is the stress-free permittivity of the datasheets (relative permittivity
``K3^T`` times ``EPS0``); ``eps33_beam`` is the permittivity at constant axial strain of a
beam layer (uniaxial stress), so that ``e31^2 / (cp eps33_beam) = k31^2 / (1 - k31^2)``
with the datasheet coupling ``k31^2 = d31^2 cp / eps33_T``.

Sign: ``d31`` is signed as on the datasheet (negative for PZT ceramics, positive for
the PVDF of the Tzou/Hwang benchmark); the field ``E_3`` is measured along the layer's
poling direction.

Presets (SI units):

* :data:`PZT_5A`, :data:`PZT_5H`: Berlincourt, Krueger & Near, "Properties of Morgan
  Electro Ceramic ceramics", Technical Publication TP-226 (Morgan Electro Ceramics),
  the standard table of the Navy Type II / VI ceramics: ``cp = 1/s11^E``,
  ``Gp = 1/s66^E = 1/(2 (s11^E - s12^E))``, ``d31``, ``K3^T``, density.
  The voltage limit is a conservative working field of about one third of the
  coercive field (assumption, not a datasheet value: check your supplier's limit).
  Coercive (depolarisation) fields ``Ec`` from CTS Corp., "PZT5A & 5H Materials
  Technical Data (Typical Values)", measured below 1 Hz: 14.9 kV/cm (1.49 MV/m) for the
  PZT-5A type 3195STD and 8.0 kV/cm (0.80 MV/m) for the PZT-5H type 3203HD; the working
  fields 0.5 and 0.3 MV/m are therefore deratings of 0.34 and 0.375 of ``Ec``
  (:attr:`PiezoMaterial.derating`).
* :data:`PVDF`: the benchmark of Tzou & Tseng (1990, J. Sound Vib. 138) and Hwang & Park
  (1993, AIAA J. 31): E = 2e9 Pa, d31 = 2.2e-11 m/V, eps33 = 0.1062e-9 F/m (Hwang & Park
  Table 1), density 1800 kg/m^3 (Hwang & Park). ``Gp`` from an assumed Poisson ratio
  0.3. Field limit 30 V/um: maximum operating field of Measurement Specialties,
  "Piezo Film Sensors Technical Manual" (1999), Table 1.
* :data:`ZHOU_LI_2012` (**the default**, :data:`DEFAULT_MATERIAL`): cp = 6.8e10 Pa and
  Gp = 2.6e10 Pa from Zhou & Li (2012) Table 1. The paper gives no d31, permittivity or
  density; we assume those of PZT-5A (the ceramic whose modulus is closest to the paper's
  cp, and the usual choice for space hardware for its higher Curie temperature and
  ageing stability than PZT-5H). It is the default because it is the only preset that
  reproduces the paper's layer stiffness, hence its critical-speed shift.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

from wheeliso.errors import InputError, check_finite, check_positive

__all__ = [
    "EPS0",
    "PiezoMaterial",
    "PZT_5A",
    "PZT_5H",
    "PVDF",
    "ZHOU_LI_2012",
    "DEFAULT_MATERIAL",
    "PRESETS",
    "get_material",
    "default_voltage_limit",
]

#: Vacuum permittivity [F/m] (CODATA 2018).
EPS0 = 8.8541878128e-12


@dataclass(frozen=True)
class PiezoMaterial:
    """A piezoelectric material for beam layers (immutable).

    Parameters
    ----------
    name : str
        Preset or user name, used in messages and reports.
    cp : float
        Young's modulus at constant field, ``1/s11^E`` [Pa] (paper symbol ``cp``).
    Gp : float
        Shear modulus [Pa] (paper ``Gp``; used by the 3-D frame for torsion).
    d31 : float
        Piezoelectric strain constant [m/V], signed.
    eps33_T : float
        Permittivity at constant stress [F/m].
    density : float
        Mass density [kg/m^3].
    max_field : float or None
        Largest allowed field magnitude along the poling axis [V/m]; ``None`` = no limit.
        The default actuator voltage limit (``[control] voltage_limit_V``) is this
        field times the actuator-layer thickness (:meth:`max_voltage`).
    source : str
        Where the numbers come from.
    coercive_field : float or None
        Coercive (depolarisation) field ``Ec`` [V/m] of the datasheet, when known;
        ``max_field`` is the working field derived from it (:attr:`derating`).
    """

    name: str
    cp: float
    Gp: float
    d31: float
    eps33_T: float
    density: float
    max_field: float | None = None
    source: str = ""
    coercive_field: float | None = None

    def __post_init__(self) -> None:
        check_positive(f"{self.name}: cp", self.cp)
        check_positive(f"{self.name}: Gp", self.Gp)
        check_finite(f"{self.name}: d31", self.d31)
        check_positive(f"{self.name}: eps33_T", self.eps33_T)
        check_positive(f"{self.name}: density", self.density)
        if self.max_field is not None:
            check_positive(f"{self.name}: max_field", self.max_field)
        if self.coercive_field is not None:
            check_positive(f"{self.name}: coercive_field", self.coercive_field)
        if self.eps33_beam <= 0.0:
            raise InputError(
                f"{self.name}: d31^2 cp = {self.d31**2 * self.cp:.3e} F/m must be below "
                f"eps33_T = {self.eps33_T:.3e} F/m (coupling factor k31 < 1)"
            )

    @property
    def e31(self) -> float:
        """Piezoelectric stress constant ``e31 = d31 cp`` [C/m^2] (Eq. 10/12)."""
        return self.d31 * self.cp

    @property
    def eps33_beam(self) -> float:
        """Permittivity of a beam layer at constant axial strain [F/m]."""
        return self.eps33_T - self.d31**2 * self.cp

    @property
    def k31_squared(self) -> float:
        """Transverse coupling factor squared ``d31^2 cp / eps33_T`` [-]."""
        return self.d31**2 * self.cp / self.eps33_T

    @property
    def derating(self) -> float | None:
        """``max_field / coercive_field`` [-] (None when either is unknown)."""
        if self.max_field is None or self.coercive_field is None:
            return None
        return self.max_field / self.coercive_field

    def max_voltage(self, thickness: float) -> float | None:
        """Largest allowed voltage across a layer of ``thickness`` [m], or ``None``."""
        t = check_positive("thickness", thickness)
        return None if self.max_field is None else self.max_field * t

    def check_voltage(
        self, voltage: float, thickness: float, *, name: str = "voltage", action: str = "warn"
    ) -> None:
        """Warn (``action="warn"``) or raise (``"raise"``) if ``|voltage|`` exceeds the limit."""
        if action not in ("warn", "raise"):
            raise InputError(f"action must be 'warn' or 'raise', got {action!r}")
        vmax = self.max_voltage(thickness)
        v = check_finite(name, voltage)
        if vmax is None or abs(v) <= vmax:
            return
        msg = (
            f"{name} = {v:.4g} V exceeds the {self.name} limit of {vmax:.4g} V for a "
            f"{thickness * 1e3:.4g} mm layer (max_field {self.max_field:.3g} V/m)"
        )
        if action == "raise":
            raise InputError(msg)
        warnings.warn(msg, stacklevel=2)


_MORGAN = "Berlincourt, Krueger & Near, Morgan Electro Ceramics TP-226"

#: PZT-5A (Navy Type II): s11E = 16.4e-12, s12E = -5.74e-12 m^2/N, d31 = -171e-12 m/V,
#: K3T = 1700, 7750 kg/m^3; working field 0.5 MV/m (assumed, ~1/3 coercive field
#: Ec = 1.49 MV/m of CTS 3195STD).
PZT_5A = PiezoMaterial(
    name="PZT-5A", cp=1.0 / 16.4e-12, Gp=1.0 / (2.0 * (16.4e-12 + 5.74e-12)), d31=-171e-12,
    eps33_T=1700.0 * EPS0, density=7750.0, max_field=5.0e5, source=_MORGAN,
    coercive_field=1.49e6,
)

#: PZT-5H (Navy Type VI): s11E = 16.5e-12, s12E = -4.78e-12 m^2/N, d31 = -274e-12 m/V,
#: K3T = 3400, 7500 kg/m^3; working field 0.3 MV/m (assumed, ~1/3 coercive field
#: Ec = 0.80 MV/m of CTS 3203HD).
PZT_5H = PiezoMaterial(
    name="PZT-5H", cp=1.0 / 16.5e-12, Gp=1.0 / (2.0 * (16.5e-12 + 4.78e-12)), d31=-274e-12,
    eps33_T=3400.0 * EPS0, density=7500.0, max_field=3.0e5, source=_MORGAN,
    coercive_field=8.0e5,
)

#: PVDF of the Tzou & Tseng (1990) / Hwang & Park (1993) bimorph benchmark.
PVDF = PiezoMaterial(
    name="PVDF", cp=2.0e9, Gp=2.0e9 / (2.0 * 1.3), d31=2.2e-11, eps33_T=0.1062e-9,
    density=1800.0, max_field=3.0e7,
    source="Hwang & Park (1993) Table 1; field limit: Measurement Specialties manual (1999)",
)

#: Zhou & Li (2012) Table 1 moduli; d31, permittivity, density and limit of PZT-5A (assumed).
ZHOU_LI_2012 = PiezoMaterial(
    name="zhou_li_2012", cp=6.8e10, Gp=2.6e10, d31=PZT_5A.d31, eps33_T=PZT_5A.eps33_T,
    density=PZT_5A.density, max_field=PZT_5A.max_field,
    source="Zhou & Li (2012) Table 1 (cp, Gp); d31, eps33_T, density assumed = PZT-5A",
    coercive_field=PZT_5A.coercive_field,
)

#: The default piezo material of wheeliso (see the module docstring for why).
DEFAULT_MATERIAL = ZHOU_LI_2012

#: Presets by name.
PRESETS: dict[str, PiezoMaterial] = {
    m.name.lower(): m for m in (PZT_5A, PZT_5H, PVDF, ZHOU_LI_2012)
}


def get_material(name: str) -> PiezoMaterial:
    """The preset called ``name`` (case-insensitive: pzt-5a, pzt-5h, pvdf, zhou_li_2012)."""
    try:
        return PRESETS[str(name).lower()]
    except KeyError:
        raise InputError(
            f"unknown piezo material {name!r}; available: {', '.join(PRESETS)}"
        ) from None


def default_voltage_limit(material: PiezoMaterial, actuator_thickness: float) -> float:
    """``material.max_field * actuator_thickness`` [V]: the derated depolarisation limit."""
    v = material.max_voltage(check_positive("actuator_thickness", actuator_thickness))
    if v is None:
        raise InputError(f"control.voltage_limit_V: the material {material.name!r} has no "
                         "field limit (max_field = None); give voltage_limit_V [V] > 0")
    return float(v)
