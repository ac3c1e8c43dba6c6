"""Parsers of the ``[platform]``, ``[control]`` and ``[analysis]`` tables of a design file."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.bounds import IMPULSE_STEP_S, MAX_FE_ELEMENTS, MAX_LAYER_TO_STRIP
from wheeliso.io.designfile.limits import parse_limits
from wheeliso.io.designfile.schema import Table, check_table, read
from wheeliso.io.designfile.schema_platform import FOLDED_BEAM, GENERAL, GENERAL_KEYS, LENGTHS
from wheeliso.io.designfile.schema_run import ANALYSIS
from wheeliso.io.designfile.values import build, check_keys, check_speed_rpm, read_ints
from wheeliso.spec import PlatformDesign
from wheeliso.units import rpm
from wheeliso.wheel import Wheel

__all__ = ["parse_platform", "parse_beam_platform", "read_damping", "read_tolerance",
           "parse_analysis",
           "parse_control"]

#: The keys the template and the general platform accept (``isolator`` is read by
#: :func:`~wheeliso.io.designfile.isolators.parse_isolator` before them).
_PLATFORM = GENERAL.names - {"isolator"}


def parse_platform(p: dict[str, Any], folder: Path | None = None,
                   wheel: Wheel | None = None) -> PlatformDesign:
    """``[platform]`` through its isolator's row (io/designfile/isolators.py)."""
    from wheeliso.io.designfile.isolators import parse_isolator

    return parse_isolator(p, folder, wheel)


def parse_beam_platform(p: dict[str, Any]) -> PlatformDesign:
    """``[platform]`` of the folded-beam template or, with a general key, a general
    platform (the ``"folded_beam"`` and ``"general"`` rows of the isolators), by the rows
    of :data:`~wheeliso.io.designfile.schema_platform.FOLDED_BEAM` (and ``GENERAL``)."""
    check_keys(p, _PLATFORM, "platform.")
    geometry, h_ao_default = _general_geometry(p, _template(p))
    t = FOLDED_BEAM
    h_af = read(p, t, "h_AF_m")
    h_ao = read(p, t, "h_AO_m", default=h_ao_default)
    depth = -geometry.lowest_z()
    if h_ao < depth:
        raise InputError(
            f"platform.h_AO_m = {h_ao:g} m puts the mounting plane O above the lowest point "
            f"of the folds ({depth:g} m below A, set by the vertical lengths lv1_m, lv2_m "
            "or the fold's segments): the folds would pass through the spacecraft; h_AO_m "
            "must be >= that depth")
    alpha, beta, tol = read_damping(p, t)
    return build(
        "platform", PlatformDesign, geometry, h_AF=h_af, h_AO=h_ao, rayleigh=(alpha, beta),
        include_beam_mass=read(p, t, "include_beam_mass"), modal_tolerance=tol,
    )


def read_damping(p: dict[str, Any], t: Table) -> tuple[float, float, float]:
    """``rayleigh_alpha_per_s``, ``rayleigh_beta_s`` (not every mode overdamped) and
    ``modal_basis_tolerance`` (< 0.1) by the rows of ``t`` (the template's)."""
    alpha = read(p, t, "rayleigh_alpha_per_s")
    beta = read(p, t, "rayleigh_beta_s")
    if alpha * beta >= 1.0:
        raise InputError(
            f"every mode is overdamped: Rayleigh damping gives each mode zeta = aa/(2 omega) "
            f"+ bb omega/2 >= sqrt(aa bb) = {math.sqrt(alpha * beta):.3g} >= 1; lower "
            "platform.rayleigh_alpha_per_s / platform.rayleigh_beta_s")
    return alpha, beta, read_tolerance(p, t)


def read_tolerance(p: dict[str, Any], t: Table) -> float:
    """``modal_basis_tolerance`` by the row of ``t``, < 0.1: every isolator's."""
    tol = read(p, t, "modal_basis_tolerance")
    if tol >= 0.1:
        raise InputError(f"platform.modal_basis_tolerance must be < 0.1, got {tol:g}")
    return float(tol)


def _template(p: dict[str, Any]) -> Any:
    """The folded-beam template of ``p``'s template keys (rows of ``FOLDED_BEAM``)."""
    from wheeliso.fe.folded_beam import FoldedBeamPlatform
    from wheeliso.fe.material import Material

    t = FOLDED_BEAM
    lengths = {n: read(p, t, f"{n}_m") for n in LENGTHS}
    width = read(p, t, "strip_width_m")
    thickness = read(p, t, "strip_thickness_m")
    if thickness > width:
        raise InputError(
            f"platform.strip_thickness_m = {thickness:g} m must be <= platform.strip_width_m "
            f"= {width:g} m for a strip; turn the strip with layout = \"strip_turned\" instead")
    e_mod = read(p, t, "youngs_modulus_Pa")
    g_mod = read(p, t, "shear_modulus_Pa")
    nu = e_mod / (2.0 * g_mod) - 1.0
    if not -1.0 < nu <= 0.5:
        raise InputError(
            f"platform.youngs_modulus_Pa = {e_mod:g} and platform.shear_modulus_Pa = "
            f"{g_mod:g} give Poisson's ratio E/(2G) - 1 = {nu:.3g}; an isotropic material "
            f"needs -1 < nu <= 0.5, i.e. platform.shear_modulus_Pa >= E/3 = {e_mod / 3:g}")
    density = read(p, t, "density_kg_m3")
    n_beams = read(p, t, "n_beams")
    eps = read(p, t, "elements_per_segment")
    if 5 * n_beams * eps > MAX_FE_ELEMENTS:
        raise InputError(
            f"platform.n_beams = {n_beams} x 5 segments x platform.elements_per_segment = "
            f"{eps} gives {5 * n_beams * eps} beam elements; at most {MAX_FE_ELEMENTS} (the "
            "cost of the sparse FE model grows with its dofs)")
    layout = read(p, t, "layout")
    return build(
        "platform.n_beams / platform.<length>_m / platform.layout", FoldedBeamPlatform,
        n_beams=n_beams, **lengths, width=width, thickness=thickness,
        material=Material(e_mod, g_mod, density, name="beam"),
        layout=layout, elements_per_segment=eps,
        width_orientation=read(p, t, "width_orientation"),
        shear_deformation=read(p, t, "shear_deformation"),
    )


def _general_geometry(p: dict[str, Any], template: Any) -> tuple[Any, float]:
    """The platform material (``platform.material``) and, with any of the general keys
    (``fold``, ``beam_angles_deg``, ``beam``, ``hub_radius_mm``), the general platform and
    its default h_AO (io/designfile/fold.py); else the template and its default h_AO."""
    from wheeliso.io.designfile.fold import default_h_AO, parse_general_platform, with_material

    template = with_material(p, template)
    if not GENERAL_KEYS & set(p):
        return template, FOLDED_BEAM["h_AO_m"].default
    general = parse_general_platform(p, template)
    return general, default_h_AO(p, general)


def parse_analysis(a: dict[str, Any], wheel: Wheel) -> AnalysisSettings:
    """``[analysis]`` by the rows of :data:`~wheeliso.io.designfile.schema_run.ANALYSIS`."""
    return AnalysisSettings(campbell_max_rpm=read(a, ANALYSIS, "campbell_max_rpm"),
                            n_speeds=read(a, ANALYSIS, "n_speeds"),
                            harmonic_orders=read(a, ANALYSIS, "harmonic_orders"))


def parse_control(c: dict[str, Any], platform: PlatformDesign, wheel: Wheel) -> Any:
    import numpy as np

    from wheeliso.control.piezo.materials import PRESETS
    from wheeliso.control.study.settings import ActiveControlSettings
    from wheeliso.io.designfile.schema_control import CONTROL

    check_table(c, CONTROL)
    where = "control"
    template, strips, segments, beams = _laminated(
        c, platform, CONTROL["laminated_segments"].default)
    speed = _control_speed(c, CONTROL, wheel)
    impulse_rpm = check_speed_rpm(read(c, CONTROL, "impulse_speed_rpm"),
                                  "control.impulse_speed_rpm", wheel.kind)
    gmax = read(c, CONTROL, "gain_study_max")
    npts = read(c, CONTROL, "gain_study_points")
    material = c.get("material", CONTROL["material"].default)
    if not isinstance(material, str) or material.lower() not in PRESETS:
        raise InputError(f"control.material: unknown piezo material {quoted(material)}; "
                         f"available: {', '.join(PRESETS)}")
    tb = strips.thickness
    layer_hi = MAX_LAYER_TO_STRIP * tb  # thin layers on this platform's strips
    width, impulse_duration = _impulse(c, CONTROL)
    n_modes = read(c, CONTROL, "n_modes")
    from wheeliso.io.designfile.control_laws import parse_compare, parse_law

    velocity = (read(c, CONTROL, "gain"), str(read(c, CONTROL, "loops")))
    law_design = parse_law(c, velocity)
    compare = parse_compare(c, velocity)
    if law_design is not None and "gain_study_max" not in c:  # multipliers of the design
        gmax = 1.0
    if c.get("law") in ("lqg", "h2") and "gain_study_points" not in c:
        npts = 2  # open loop and as designed: a scaled LQG is no LQG and may be unstable
    return build(
        where, ActiveControlSettings,
        gain=read(c, CONTROL, "gain"),
        Rf=read(c, CONTROL, "amplifier_constant_ohm"),
        material=material,
        sensor_thickness=read(c, CONTROL, "sensor_thickness_m", hi=layer_hi),
        actuator_thickness=read(c, CONTROL, "actuator_thickness_m", hi=layer_hi),
        segments=segments,
        beams=beams,
        loops=read(c, CONTROL, "loops"),
        rayleigh=platform.rayleigh,
        speed=speed,
        n_modes=n_modes,
        imbalance_duration=read(c, CONTROL, "imbalance_duration_s"),
        harmonic_duration=read(c, CONTROL, "harmonic_duration_s"),
        harmonic_amplitude=read(c, CONTROL, "harmonic_amplitude_N"),
        impulse_speed=rpm(impulse_rpm),
        impulse_amplitude=read(c, CONTROL, "impulse_amplitude_N"),
        impulse_width=width,
        impulse_duration=impulse_duration,
        gains=tuple(float(g) for g in np.linspace(0.0, gmax, npts)),
        **parse_limits(c, wheel, template, (segments, beams)),
        law_design=law_design,
        compare=compare,
    )


def _laminated(c: dict[str, Any], platform: PlatformDesign, default: Sequence[int]
               ) -> tuple[Any, Any, tuple[int, ...], tuple[int, ...] | None]:
    """The isolator, its strips (refused without: ``Isolator.unsupported("control")``),
    ``control.laminated_segments`` (its row's reader, else the template's 1..5) and
    ``control.laminated_beams``."""
    from wheeliso.io.designfile.isolators import format_of

    where = "control"
    template, strips = platform.platform, platform.platform.strips()
    why = template.unsupported("control")
    if why is not None or strips is None:  # piezo layers need its strips
        raise InputError(why or f"[control] needs beam strips to laminate; the "
                         f"{template.describe()} ({template.kind!r}) has none")
    own = format_of(template).control_segments
    segments = (own(c, template) if own is not None else None) or read_ints(
        c, "laminated_segments", where, list(default), 1, 5,
        "segment numbers (2 and 4 are the vertical beams)")
    n_beams = strips.n_beams
    beams = None
    if "laminated_beams" in c:
        beams = read_ints(c, "laminated_beams", where, [], 0, n_beams - 1, "folded-beam indices")
    return template, strips, segments, beams


def _control_speed(c: dict[str, Any], schema: Any, wheel: Wheel) -> float | None:
    """``control.speed_rpm`` [rad/s]: a non-zero spin speed, or none (the controlled
    critical speed)."""
    if "speed_rpm" not in c:
        return None
    s_rpm = check_speed_rpm(read(c, schema, "speed_rpm"), "control.speed_rpm", wheel.kind)
    if s_rpm == 0:
        raise InputError("control.speed_rpm must be a non-zero spin speed, got 0 rpm "
                         "(omit it for the controlled critical speed)")
    return rpm(s_rpm)


def _impulse(c: dict[str, Any], schema: Any) -> tuple[float, float]:
    """``control.impulse_width_s`` and ``impulse_duration_s`` [s]: the width a whole number
    of impulse steps (exact zoh), shorter than the record."""
    duration = read(c, schema, "impulse_duration_s")
    width = read(c, schema, "impulse_width_s", hi=duration)
    steps = width / IMPULSE_STEP_S
    if abs(steps - round(steps)) > 1e-6 * steps or round(steps) < 1 or width >= duration:
        raise InputError(
            f"control.impulse_width_s = {width:g} s must be a whole number of "
            f"{IMPULSE_STEP_S:g} s steps (exact zoh) and shorter than "
            f"control.impulse_duration_s = {duration:g} s")
    return width, duration
