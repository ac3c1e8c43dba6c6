"""Design files: versioned TOML with units in the keys, validated strictly.

Every key carries its unit (``static_imbalance_g_cm``, ``speed_range_rpm``,
``h_AS_m``); unknown keys are errors, with the nearest known key suggested, so a value
given in the wrong unit (``static_imbalance_kg_m``) is caught rather than misread.
Run ``wheeliso init-config`` for a commented template.
"""

from __future__ import annotations

import difflib
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from wheeliso.designs import CriteriaSettings, Design, PlatformDesign
from wheeliso.errors import InputError
from wheeliso.models.support import ElasticSupport
from wheeliso.units import deg, g_cm, g_cm2, rpm, to_rpm
from wheeliso.wheel import RigidBody, Wheel

__all__ = [
    "SCHEMA_VERSION", "AnalysisSettings", "load_default", "load_design", "parse_design",
    "template_text",
]

SCHEMA_VERSION = 1
#: Most speeds in a sweep (the tracked Campbell diagram holds every eigenvector).
MAX_SPEEDS = 20000

_TOP = {"schema_version", "name", "compare_with_paper", "wheel", "support", "platform",
        "control", "criteria", "analysis"}
_WHEEL = {
    "kind", "flywheel_mass_kg", "flywheel_inertia_kg_m2", "base_mass_kg",
    "base_inertia_kg_m2", "static_imbalance_g_cm", "static_imbalance_phase_deg",
    "dynamic_imbalance_g_cm2", "dynamic_imbalance_phase_deg", "speed_range_rpm",
}
_SUPPORT = {
    "stiffness_N_per_m", "rotational_stiffness_N_m_per_rad", "h_AS_m", "h_AF_m", "h_AO_m",
    "damping_beta_s", "damping_N_s_per_m", "rotational_damping_N_m_s_per_rad",
}
_PLATFORM_LENGTHS = ("lh1", "lv1", "lh2", "lv2", "lh3", "lh4")
_PLATFORM = {
    "layout", "n_beams", *(f"{n}_m" for n in _PLATFORM_LENGTHS), "strip_width_m",
    "strip_thickness_m", "width_orientation", "youngs_modulus_Pa", "shear_modulus_Pa",
    "density_kg_m3", "elements_per_segment", "shear_deformation", "include_beam_mass",
    "h_AF_m", "h_AO_m", "rayleigh_alpha_per_s", "rayleigh_beta_s", "modal_basis_tolerance",
}
_CONTROL = {
    "gain", "amplifier_constant_ohm", "material", "sensor_thickness_m",
    "actuator_thickness_m", "laminated_segments", "laminated_beams", "loops", "speed_rpm",
    "n_modes",
    "gain_study_max", "gain_study_points", "imbalance_duration_s", "harmonic_duration_s",
    "harmonic_amplitude_N", "impulse_speed_rpm", "impulse_amplitude_N", "impulse_width_s",
    "impulse_duration_s",
}
_CRITERIA = {"first_six_max_hz", "seventh_min_hz", "axial_rotation_min_hz"}
_ANALYSIS = {"campbell_max_rpm", "n_speeds", "harmonic_orders"}


@dataclass(frozen=True)
class AnalysisSettings:
    """Sweep settings of ``wheeliso analyze``.

    Parameters
    ----------
    campbell_max_rpm : float or None
        Top of the speed sweeps [rpm]; ``None``: 1.1 times the largest working |speed|.
    n_speeds : int
        Number of speeds in each sweep (>= 10).
    harmonic_orders : tuple of int
        Orders ``k`` of the lines ``omega = k Omega`` searched for critical speeds.
    """

    campbell_max_rpm: float | None = None
    n_speeds: int = 1201
    harmonic_orders: tuple[int, ...] = (1,)


def template_text() -> str:
    """The commented default design file (the paper's design)."""
    return resources.files("wheeliso").joinpath("data", "zhou_li_2012.toml").read_text("utf-8")


def load_default() -> tuple[Design, AnalysisSettings]:
    """The built-in default design (the paper's), from the shipped template."""
    return parse_design(tomllib.loads(template_text()))


def load_design(path: str | Path) -> tuple[Design, AnalysisSettings]:
    """Read and validate a design file; errors name the file and the key."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"config file {str(p)!r} does not exist")
    try:
        data = tomllib.loads(p.read_text("utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{p}: not valid TOML: {exc}") from None
    try:
        return parse_design(data)
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def _check_keys(table: dict[str, Any], allowed: set[str], where: str) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, sorted(allowed), n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}? (units are part of the key)" if close else ""
            raise InputError(
                f"unknown key '{where}{key}'{hint}; allowed keys: {', '.join(sorted(allowed))}"
            )


def _table(data: dict[str, Any], key: str, required: bool) -> dict[str, Any]:
    if key not in data:
        if required:
            raise InputError(f"missing table [{key}]")
        return {}
    value = data[key]
    if not isinstance(value, dict):
        raise InputError(f"[{key}] must be a table, got {type(value).__name__}")
    return value


def _number(table: dict[str, Any], key: str, where: str, default: float | None = None) -> float:
    if key not in table:
        if default is None:
            raise InputError(f"missing key {where}.{key}")
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise InputError(f"{where}.{key} must be a number, got {v!r}")
    return float(v)


def _vector(table: dict[str, Any], key: str, where: str, n: int) -> tuple[float, ...]:
    if key not in table:
        raise InputError(f"missing key {where}.{key}")
    v = table[key]
    if (not isinstance(v, list) or len(v) != n
            or any(isinstance(x, bool) or not isinstance(x, int | float) for x in v)):
        raise InputError(f"{where}.{key} must be a list of {n} numbers, got {v!r}")
    return tuple(float(x) for x in v)


def _build(where: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    try:
        return fn(*args, **kwargs)
    except InputError as exc:
        raise InputError(f"[{where}] {exc}") from None


def parse_design(data: dict[str, Any]) -> tuple[Design, AnalysisSettings]:
    """Validate a parsed TOML mapping and build the design and sweep settings."""
    _check_keys(data, _TOP, "")
    version = data.get("schema_version")
    if version != SCHEMA_VERSION:
        raise InputError(
            f"schema_version must be {SCHEMA_VERSION} (this wheeliso reads version "
            f"{SCHEMA_VERSION} design files), got {version!r}"
        )
    name = data.get("name", "user design")
    if not isinstance(name, str):
        raise InputError(f"name must be a string, got {name!r}")
    compare = data.get("compare_with_paper", False)
    if not isinstance(compare, bool):
        raise InputError(f"compare_with_paper must be true or false, got {compare!r}")

    w = _table(data, "wheel", True)
    _check_keys(w, _WHEEL, "wheel.")
    kind = w.get("kind", "MWA")
    flywheel = _build("wheel", RigidBody, _number(w, "flywheel_mass_kg", "wheel"),
                      _vector(w, "flywheel_inertia_kg_m2", "wheel", 3), name="flywheel")
    base = _build("wheel", RigidBody, _number(w, "base_mass_kg", "wheel"),
                  _vector(w, "base_inertia_kg_m2", "wheel", 3), name="base")
    r1, r2 = _vector(w, "speed_range_rpm", "wheel", 2)
    if not r1 < r2:
        raise InputError(f"wheel.speed_range_rpm must be [R1, R2] with R1 < R2, got "
                         f"[{r1:g}, {r2:g}] rpm")
    for key in ("static_imbalance_g_cm", "dynamic_imbalance_g_cm2"):
        if _number(w, key, "wheel", 0.0) < 0:
            raise InputError(f"wheel.{key} must be >= 0, got {w[key]!r}")
    wheel = _build(
        "wheel", Wheel, flywheel, base,
        static_imbalance=g_cm(_number(w, "static_imbalance_g_cm", "wheel", 0.0)),
        dynamic_imbalance=g_cm2(_number(w, "dynamic_imbalance_g_cm2", "wheel", 0.0)),
        static_phase=deg(_number(w, "static_imbalance_phase_deg", "wheel", 0.0)),
        dynamic_phase=deg(_number(w, "dynamic_imbalance_phase_deg", "wheel", 0.0)),
        speed_range=(rpm(r1), rpm(r2)), kind=kind,
    )

    platform = None
    if "platform" in data:
        if "support" in data:
            raise InputError(
                "give either [support] (Ks at S) or [platform] (geometry, FE model), not both"
            )
        platform = _platform(_table(data, "platform", True))
        support = _build("platform", platform.equivalent_support)
    else:
        support = _support(_table(data, "support", True))

    c_tab = _table(data, "criteria", False)
    _check_keys(c_tab, _CRITERIA, "criteria.")
    crit = CriteriaSettings(
        first_six_max_hz=_optional_positive(c_tab, "first_six_max_hz", "criteria"),
        seventh_min_hz=_optional_positive(c_tab, "seventh_min_hz", "criteria"),
        axial_rotation_min_hz=_number(c_tab, "axial_rotation_min_hz", "criteria", 8.0),
    )

    a_tab = _table(data, "analysis", False)
    _check_keys(a_tab, _ANALYSIS, "analysis.")
    settings = _analysis(a_tab)
    control = None
    if "control" in data:
        if platform is None:
            raise InputError("[control] needs a [platform] section: the piezo layers sit on "
                             "the FE platform's beams")
        control = _control(_table(data, "control", True), platform)
    return Design(name=name, wheel=wheel, support=support, criteria=crit,
                  compare_with_paper=compare, platform=platform, control=control), settings


def _support(s: dict[str, Any]) -> ElasticSupport:
    _check_keys(s, _SUPPORT, "support.")
    k = (_vector(s, "stiffness_N_per_m", "support", 3)
         + _vector(s, "rotational_stiffness_N_m_per_rad", "support", 3))
    heights = {h: _number(s, f"{h}_m", "support") for h in ("h_AS", "h_AF", "h_AO")}
    explicit = {"damping_N_s_per_m", "rotational_damping_N_m_s_per_rad"} & set(s)
    if explicit and "damping_beta_s" in s:
        raise InputError("give either support.damping_beta_s or explicit damping, not both")
    if explicit:
        c = (_vector(s, "damping_N_s_per_m", "support", 3)
             + _vector(s, "rotational_damping_N_m_s_per_rad", "support", 3))
        return _build("support", ElasticSupport, k, c, **heights)
    beta = _number(s, "damping_beta_s", "support", 1e-4)
    return _build(
        "support", ElasticSupport.proportional, k, beta=beta, **heights)


def _choice(table: dict[str, Any], key: str, where: str, allowed: tuple[str, ...],
            default: str | None) -> str | None:
    v = table.get(key, default)
    if v is not None and v not in allowed:
        raise InputError(f"{where}.{key} must be one of {', '.join(allowed)}, got {v!r}")
    return v


def _flag(table: dict[str, Any], key: str, where: str, default: bool) -> bool:
    v = table.get(key, default)
    if not isinstance(v, bool):
        raise InputError(f"{where}.{key} must be true or false, got {v!r}")
    return v


def _whole(table: dict[str, Any], key: str, where: str, default: int) -> int:
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise InputError(f"{where}.{key} must be a whole number >= 1, got {v!r}")
    return v


def _platform(p: dict[str, Any]) -> PlatformDesign:
    from wheeliso.fe.material import STEEL, Material
    from wheeliso.fe.platform import LAYOUTS, FoldedBeamPlatform

    _check_keys(p, _PLATFORM, "platform.")
    where = "platform"
    lengths = {n: _number(p, f"{n}_m", where, getattr(FoldedBeamPlatform, n))
               for n in _PLATFORM_LENGTHS}
    material = _build(where, Material,
                      _number(p, "youngs_modulus_Pa", where, STEEL.E),
                      _number(p, "shear_modulus_Pa", where, STEEL.G),
                      _number(p, "density_kg_m3", where, STEEL.density), name="beam")
    geometry = _build(
        where, FoldedBeamPlatform,
        n_beams=_whole(p, "n_beams", where, 4), **lengths,
        width=_number(p, "strip_width_m", where, FoldedBeamPlatform.width),
        thickness=_number(p, "strip_thickness_m", where, FoldedBeamPlatform.thickness),
        material=material,
        layout=_choice(p, "layout", where, tuple(LAYOUTS), "paper"),
        elements_per_segment=_whole(p, "elements_per_segment", where, 4),
        width_orientation=_choice(p, "width_orientation", where, ("flat", "fold_plane"), None),
        shear_deformation=_flag(p, "shear_deformation", where, False),
    )
    return _build(
        where, PlatformDesign, geometry,
        h_AF=_number(p, "h_AF_m", where, 0.02), h_AO=_number(p, "h_AO_m", where, 0.055),
        rayleigh=(_number(p, "rayleigh_alpha_per_s", where, 1e-4),
                  _number(p, "rayleigh_beta_s", where, 1e-4)),
        include_beam_mass=_flag(p, "include_beam_mass", where, True),
        modal_tolerance=_number(p, "modal_basis_tolerance", where, 1e-4),
    )


def _optional_positive(table: dict[str, Any], key: str, where: str) -> float | None:
    if key not in table:
        return None
    v = _number(table, key, where)
    if v <= 0:
        raise InputError(f"{where}.{key} must be > 0, got {v!r}")
    return v


def _analysis(a: dict[str, Any]) -> AnalysisSettings:
    top = a.get("campbell_max_rpm")
    if top is not None:
        top = _number(a, "campbell_max_rpm", "analysis")
        if top <= 0:
            raise InputError(f"analysis.campbell_max_rpm must be > 0, got {top!r}")
    n = a.get("n_speeds", 1201)
    if isinstance(n, bool) or not isinstance(n, int) or not 10 <= n <= MAX_SPEEDS:
        raise InputError(
            f"analysis.n_speeds must be a whole number in [10, {MAX_SPEEDS}], got {n!r}")
    orders = a.get("harmonic_orders", [1])
    if (not isinstance(orders, list) or not orders
            or any(isinstance(k, bool) or not isinstance(k, int) or k < 1 for k in orders)):
        raise InputError(
            f"analysis.harmonic_orders must be a list of whole numbers >= 1, got {orders!r}"
        )
    return AnalysisSettings(campbell_max_rpm=top, n_speeds=n, harmonic_orders=tuple(orders))


def _control(c: dict[str, Any], platform: PlatformDesign) -> Any:
    import numpy as np

    from wheeliso.control.study import ActiveControlSettings

    _check_keys(c, _CONTROL, "control.")
    where = "control"
    defaults = ActiveControlSettings()
    segments = c.get("laminated_segments", list(defaults.segments))
    if (not isinstance(segments, list) or not segments
            or any(isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= 5
                   for k in segments)):
        raise InputError(f"control.laminated_segments must be a list of segment numbers "
                         f"1-5 of each fold (the vertical beams are 2 and 4), got {segments!r}")
    beams = c.get("laminated_beams")
    n_beams = platform.platform.n_beams
    if beams is not None and (
            not isinstance(beams, list) or not beams
            or any(isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < n_beams
                   for k in beams)):
        raise InputError(f"control.laminated_beams must be a list of folded-beam indices "
                         f"0-{n_beams - 1}, got {beams!r}")
    speed = c.get("speed_rpm")
    if speed is not None:
        speed = rpm(_number(c, "speed_rpm", where))
    gmax = _number(c, "gain_study_max", where, float(defaults.gains[-1]))
    if gmax <= 0:
        raise InputError(f"control.gain_study_max must be > 0, got {gmax!r}")
    npts = _whole(c, "gain_study_points", where, len(defaults.gains))
    if npts < 2:
        raise InputError(f"control.gain_study_points must be >= 2, got {npts!r}")
    material = c.get("material", defaults.material)
    if not isinstance(material, str):
        raise InputError(f"control.material must be a preset name, got {material!r}")
    return _build(
        where, ActiveControlSettings,
        gain=_number(c, "gain", where, defaults.gain),
        Rf=_number(c, "amplifier_constant_ohm", where, defaults.Rf),
        material=material,
        sensor_thickness=_number(c, "sensor_thickness_m", where, defaults.sensor_thickness),
        actuator_thickness=_number(c, "actuator_thickness_m", where,
                                   defaults.actuator_thickness),
        segments=tuple(segments),
        beams=None if beams is None else tuple(beams),
        loops=_choice(c, "loops", where, ("independent", "common"), defaults.loops),
        rayleigh=platform.rayleigh,
        speed=speed,
        n_modes=_whole(c, "n_modes", where, defaults.n_modes),
        imbalance_duration=_number(c, "imbalance_duration_s", where,
                                   defaults.imbalance_duration),
        harmonic_duration=_number(c, "harmonic_duration_s", where, defaults.harmonic_duration),
        harmonic_amplitude=_number(c, "harmonic_amplitude_N", where,
                                   defaults.harmonic_amplitude),
        impulse_speed=rpm(_number(c, "impulse_speed_rpm", where,
                                  float(to_rpm(defaults.impulse_speed)))),
        impulse_amplitude=_number(c, "impulse_amplitude_N", where, defaults.impulse_amplitude),
        impulse_width=_number(c, "impulse_width_s", where, defaults.impulse_width),
        impulse_duration=_number(c, "impulse_duration_s", where, defaults.impulse_duration),
        gains=tuple(float(g) for g in np.linspace(0.0, gmax, npts)),
    )
