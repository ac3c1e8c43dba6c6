"""The rows of ``[wheel]``, ``[wheel.bearing]`` and ``[support]`` (docs/input.md, "Keys").

Read by :mod:`wheeliso.io.designfile.config` and :mod:`wheeliso.io.designfile.bearing`,
written back by :mod:`wheeliso.io.designfile.provenance`, listed by docs/make_input.py.
"""

from __future__ import annotations

from typing import Any

from wheeliso.io.designfile import bounds
from wheeliso.io.designfile.schema import OMIT, Key, Limit, Table, floats, in_unit, limit, record
from wheeliso.units import to_deg, to_g_cm, to_g_cm2, to_rpm
from wheeliso.wheel import DEFAULT_BEARING_DAMPING_RATIO

__all__ = ["WHEEL", "BEARING", "SUPPORT"]

_MASS: dict[str, Any] = {
    "kind": "number", "unit": "kg", "lo": limit("MIN_MASS_KG"), "hi": limit("MAX_MASS_KG"),
         "why": "1 g, below the smallest CubeSat flywheel, to 10x the heaviest spacecraft "
                "rotors",
         "reason": "1 g is below the flywheel of the smallest CubeSat wheels (tens of grams; "
                   "1e-300 kg is a slip); 1000 kg is 10x the rotor of the ISS control moment "
                   "gyroscopes"}
_INERTIA: dict[str, Any] = {
    "kind": "vector", "size": 3, "names": ("Ix", "Iy", "Iz"), "unit": "kg m^2",
            "lo": limit("MIN_INERTIA_KG_M2"), "hi": limit("MAX_INERTIA_KG_M2"),
            "why": "a 1 g ring of 1 mm radius to a 1000 kg disc of 1.4 m radius",
            "rule": "the triangle inequality Ii + Ij >= Ik",
            "reason": "a 1 g ring of 1 mm radius to a 1000 kg disc of 1.4 m radius; every "
                      "rigid body has Ii + Ij >= Ik"}
_PHASE: dict[str, Any] = {"kind": "number", "unit": "deg", "default": 0.0,
          "lo": Limit("MAX_PHASE_DEG", -bounds.MAX_PHASE_DEG), "hi": limit("MAX_PHASE_DEG"),
          "why": "one turn", "reason": "one turn either way"}

_STIFFNESS: dict[str, Any] = {
    "kind": "number", "lo": 0.0, "lo_open": True,
    "rule": "the rigid-mount frequency it gives 1 .. 10 000 Hz (`MIN_BEARING_FREQUENCY_HZ`, "
            "`MAX_BEARING_FREQUENCY_HZ`); the three stiffness keys or the three frequency "
            "keys, not both",
    "reason": "as the support's; the eigenproblem spans the isolator's few Hz to the "
              "bearing's", "doc": "the bearing's stiffness"}
_FREQUENCY: dict[str, Any] = {
    "kind": "number", "unit": "Hz", "lo": limit("MIN_BEARING_FREQUENCY_HZ"),
              "hi": limit("MAX_BEARING_FREQUENCY_HZ"),
              "why": "below every isolator mode is no bearing; above any wheel's own modes "
                     "is the rigid wheel", "rule": "all three or none",
              "reason": "below every isolator's modes a bearing holds nothing (the flywheel "
                        "would hang loose); above any wheel's own modes (tens to hundreds of "
                        "Hz) a stiffer bearing is the rigid wheel: omit `[wheel.bearing]` "
                        "([wheel.md](wheel.md))",
              "unwritten": "written as the stiffness it gives",
              "doc": "the flywheel's frequency on a rigid mount (base fixed, at rest)"}
_DAMPING: dict[str, Any] = {"kind": "number", "lo": 0.0, "hi": limit("MAX_DAMPING"),
            "default_doc": "from damping_ratio", "rule": "all three or none; not with "
            "damping_ratio", "reason": "as the support's", "doc": "the bearing's damping"}

BEARING = Table("wheel.bearing", (
    Key("radial_stiffness_N_per_m", unit="N/m", hi=limit("MAX_STIFFNESS_N_PER_M"),
        write=lambda b: float(b.radial_stiffness), **_STIFFNESS),
    Key("axial_stiffness_N_per_m", unit="N/m", hi=limit("MAX_STIFFNESS_N_PER_M"),
        write=lambda b: float(b.axial_stiffness), **_STIFFNESS),
    Key("rocking_stiffness_N_m_per_rad", unit="N m/rad",
        hi=limit("MAX_ROTATIONAL_STIFFNESS_N_M_PER_RAD"),
        write=lambda b: float(b.rocking_stiffness), **_STIFFNESS),
    Key("radial_frequency_hz", **_FREQUENCY),
    Key("axial_frequency_hz", **_FREQUENCY),
    Key("rocking_frequency_hz", **_FREQUENCY),
    Key("radial_damping_N_s_per_m", unit="N s/m", write=lambda b: float(b.radial_damping),
        **_DAMPING),
    Key("axial_damping_N_s_per_m", unit="N s/m", write=lambda b: float(b.axial_damping),
        **_DAMPING),
    Key("rocking_damping_N_m_s_per_rad", unit="N m s/rad",
        write=lambda b: float(b.rocking_damping), **_DAMPING),
    Key("damping_ratio", default=DEFAULT_BEARING_DAMPING_RATIO, lo=0.0, hi=1.0,
        why="an underdamped bearing mode", allowed="0 .. < 1",
        reason="each bearing mode's on a rigid mount at rest; underdamped",
        doc="each bearing mode's damping ratio on a rigid mount at rest",
        unwritten="written as the damping coefficients it gives"),
), doc="the flywheel on its bearing in the base: the two-body wheel (docs/wheel.md)")

WHEEL = Table("wheel", (
    Key("preset", kind="other", default=None, allowed="the name of a shipped preset "
        "(`wheeliso presets` lists them)", doc="fills the `[wheel]` keys its source gives; "
        "the file's own `[wheel]` keys override them",
        unwritten="resolved into the keys it fills"),
    Key("kind", kind="choice", default="MWA", choices=("MWA", "RWA"),
        allowed="\"MWA\" (momentum wheel, one spin direction) or \"RWA\" (reaction wheel, "
                "both directions)", doc="an MWA spins one way: its speeds are >= 0",
        write=lambda w: w.kind),
    Key("flywheel_mass_kg", write=lambda w: float(w.flywheel.mass),
        doc="the flywheel, the only spinning part", **_MASS),
    Key("flywheel_inertia_kg_m2", write=lambda w: floats(w.flywheel.inertia),
        doc="Ifx, Ify, Ifz about the common CoM (z the spin axis)", **_INERTIA),
    Key("base_mass_kg", write=lambda w: float(w.base.mass), doc="the wheel's housing",
        **_MASS),
    Key("base_inertia_kg_m2", write=lambda w: floats(w.base.inertia), doc="Ibx, Iby, Ibz",
        **_INERTIA),
    Key("static_imbalance_g_cm", unit="g cm", default=0.0, lo=0.0,
        why="Us = mf e with mf e^2 <= Ifz: at most sqrt(mf Ifz)",
        allowed="0 .. sqrt(mf Ifz) (40 000 g cm for the paper's wheel)",
        reason="Us = mf e with e the flywheel CoM's offset from the spin axis, and "
               "mf e^2 <= Ifz", doc="Us, Eq. 2",
        write=lambda w: in_unit(to_g_cm(w.static_imbalance))),
    Key("static_imbalance_phase_deg", write=lambda w: in_unit(to_deg(w.static_phase)),
        **_PHASE),
    Key("dynamic_imbalance_g_cm2", unit="g cm^2", default=0.0, lo=0.0,
        why="a product of inertia: at most sqrt(Ifx Ifz)",
        allowed="0 .. sqrt(Ifx Ifz) (2.9e5 g cm^2 for the paper's wheel)",
        reason="Ud is a product of inertia; a positive semi-definite inertia tensor has "
               "Ixz^2 <= Ix Iz", doc="Ud, Eq. 4",
        write=lambda w: in_unit(to_g_cm2(w.dynamic_imbalance))),
    Key("dynamic_imbalance_phase_deg", write=lambda w: in_unit(to_deg(w.dynamic_phase)),
        **_PHASE),
    Key("speed_range_rpm", kind="vector", size=2, unit="rpm",
        allowed="[R1, R2] with R1 < R2, each abs <= 100 000 rpm (`MAX_SPEED_RPM`), >= 0 "
                "for an MWA", doc="the working speed range",
        reason="an MWA spins in one direction; spacecraft wheels run below ~10 000 rpm, "
               "energy-storage flywheels near 60 000 rpm",
        write=lambda w: [in_unit(to_rpm(v)) for v in w.speed_range]),
    Key("bearing", kind="other", default=None, allowed="a `[wheel.bearing]` table",
        default_doc="none: the rigid wheel", doc="the two-body wheel (below)",
        write=lambda w: OMIT if w.bearing is None else record(BEARING, w.bearing)),
), doc="the wheel: two rigid bodies about their common CoM, z the spin axis")

_KS_WHY = "a 6 kg wheel on 1 N/m sways at 0.07 Hz; 50x a 10 cm steel cube"
_DAMP: dict[str, Any] = {"kind": "vector", "size": 3, "lo": 0.0, "hi": limit("MAX_DAMPING"),
         "default_doc": "damping_beta_s x the stiffness",
         "reason": "200x critical damping of a 6 kg wheel on the stiffest support",
         "doc": "explicit damping at S (both keys, not with damping_beta_s)"}

SUPPORT = Table("support", (
    Key("stiffness_N_per_m", kind="vector", size=3, names=("kx", "ky", "kz"), unit="N/m",
        lo=limit("MIN_STIFFNESS_N_PER_M"), hi=limit("MAX_STIFFNESS_N_PER_M"), why=_KS_WHY,
        reason="a 6 kg wheel on 1 N/m sways at 0.07 Hz, far below any isolator (the "
               "paper's first mode is near 14 Hz); 1e12 is 50x a solid 10 cm steel cube; "
               "keeps the eigenproblem scaled", doc="the diagonal stiffness at S",
        write=lambda s: floats(s.stiffness[:3])),
    Key("rotational_stiffness_N_m_per_rad", kind="vector", size=3, names=("ka", "kb", "kg"),
        unit="N m/rad", lo=limit("MIN_ROTATIONAL_STIFFNESS_N_M_PER_RAD"),
        hi=limit("MAX_ROTATIONAL_STIFFNESS_N_M_PER_RAD"),
        why="the paper's wheel rocks at 0.03 Hz on 1e-3; 500x a steel cube",
        reason="the paper's wheel rocks at 0.03 Hz on 1e-3 N m/rad; the same cube in "
               "bending is 2e7 N m/rad", doc="about x, y, z at S",
        write=lambda s: floats(s.stiffness[3:])),
    Key("h_AS_m", unit="m", lo=Limit("MAX_LENGTH_M", -bounds.MAX_LENGTH_M),
        hi=limit("MAX_LENGTH_M"), rule="-h_AF_m <= h_AS_m <= h_AO_m",
        reason="S lies between the mounting plane O (nothing of the platform is below it) "
               "and the wheel CoM", doc="S below the plate centre A",
        write=lambda s: float(s.h_AS)),
    Key("h_AF_m", unit="m", lo=0.0, hi=limit("MAX_LENGTH_M"),
        reason="the wheel CoM sits on top of the plate centre A",
        doc="the wheel CoM above A", write=lambda s: float(s.h_AF)),
    Key("h_AO_m", unit="m", lo=0.0, lo_open=True, hi=limit("MAX_LENGTH_M"),
        reason="the mounting plane O is below A", doc="A above the mounting-plane centre O",
        write=lambda s: float(s.h_AO)),
    Key("damping_beta_s", unit="s", default=1e-4, lo=0.0, hi=limit("MAX_DAMPING_BETA_S"),
        why="zeta = beta omega / 2 is 1 at 0.3 Hz",
        reason="zeta = beta omega / 2 is already 1 at 0.3 Hz",
        doc="stiffness-proportional damping Cs = beta Ks",
        unwritten="written as the damping it gives (damping_N_s_per_m, "
                  "rotational_damping_N_m_s_per_rad)"),
    Key("damping_N_s_per_m", names=("csx", "csy", "csz"), unit="N s/m",
        write=lambda s: floats(s.damping[:3]), **_DAMP),
    Key("rotational_damping_N_m_s_per_rad", names=("csa", "csb", "csg"), unit="N m s/rad",
        write=lambda s: floats(s.damping[3:]), **_DAMP),
), doc="the equivalent support: the diagonal Ks and Cs at S and the heights (section 3.3.1)")
