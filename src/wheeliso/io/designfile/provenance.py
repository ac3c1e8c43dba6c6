"""What a result needs to be reproduced months later: versions, command, inputs.

:func:`resolved_design` writes a design back in the design-file schema, every default
filled in (units in the keys, as the file has them), so ``summary.json`` holds a design
that :func:`wheeliso.io.designfile.config.parse_design` reads back to the same design.
:func:`provenance` gathers the versions of wheeliso and the numerical stack, the command
line and the SHA-256 of the design file.
"""

from __future__ import annotations

import hashlib
import platform
import shlex
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso._version import __version__
from wheeliso.disturbance import HarmonicTable
from wheeliso.io.designfile.bearing import bearing_record
from wheeliso.io.designfile.spectrum import spectrum_record
from wheeliso.reading import DESIGN_FILE, read_input
from wheeliso.spec import Design
from wheeliso.units import to_deg, to_g_cm, to_g_cm2, to_rpm

if TYPE_CHECKING:
    from wheeliso.design.settings import AnalysisSettings

__all__ = ["provenance", "resolved_design", "PACKAGES"]

#: Distributions whose versions decide the numbers (the numerical stack).
PACKAGES = ("numpy", "scipy", "control", "matplotlib")


def _f(x: float) -> float:
    return float(x)


def _u(x: float) -> float:
    """A value converted back from SI to the key's unit: 15 significant digits drop the
    last-bit round-off of the two conversions (3000.0000000000005 rpm -> 3000.0)."""
    return float(f"{float(x):.15g}")


def resolved_design(design: Design, settings: AnalysisSettings) -> dict[str, Any]:
    """``design`` and ``settings`` as a design-file mapping with every default filled in.

    Values a design file leaves to a rule (``criteria.first_six_max_hz`` when absent,
    ``analysis.campbell_max_rpm``) are omitted when the rule applies, as in the file.
    """
    w = design.wheel
    out: dict[str, Any] = {"schema_version": 1, "name": design.name}
    if design.reference is not None:
        out["reference"] = design.reference
    out["wheel"] = {
        "kind": w.kind,
        "flywheel_mass_kg": _f(w.flywheel.mass),
        "flywheel_inertia_kg_m2": [_f(v) for v in w.flywheel.inertia],
        "base_mass_kg": _f(w.base.mass),
        "base_inertia_kg_m2": [_f(v) for v in w.base.inertia],
        "static_imbalance_g_cm": _u(to_g_cm(w.static_imbalance)),
        "static_imbalance_phase_deg": _u(to_deg(w.static_phase)),
        "dynamic_imbalance_g_cm2": _u(to_g_cm2(w.dynamic_imbalance)),
        "dynamic_imbalance_phase_deg": _u(to_deg(w.dynamic_phase)),
        "speed_range_rpm": [_u(to_rpm(v)) for v in w.speed_range],
    }
    if w.bearing is not None:
        out["wheel"]["bearing"] = bearing_record(w.bearing)
    if design.platform is None:
        out["support"] = _support_record(design)
    else:
        out["platform"] = _platform_record(design)
    if design.control is not None:
        out["control"] = _control_record(design)
    tables = [d for d in design.disturbances if isinstance(d, HarmonicTable)]
    if tables:  # a design file holds one table ([disturbance]); CSV rows come back inline
        out["disturbance"] = {"harmonics": _harmonic_rows(tables[0])}
    if design.spectrum is not None:
        out["spectrum"], broadband = spectrum_record(design.spectrum, w)
        if broadband:
            out.setdefault("disturbance", {}).update(broadband)
    if design.run_up is not None:
        out["run_up"] = _run_up_record(design)
    cr = design.criteria
    crit: dict[str, Any] = {"axial_rotation_min_hz": _f(cr.axial_rotation_min_hz)}
    if cr.first_six_max_hz is not None:
        crit["first_six_max_hz"] = _f(cr.first_six_max_hz)
    if cr.seventh_min_hz is not None:
        crit["seventh_min_hz"] = _f(cr.seventh_min_hz)
    if cr.apply_to:
        crit["apply_to"] = list(cr.apply_to)
    out["criteria"] = crit
    ana: dict[str, Any] = {"n_speeds": settings.n_speeds,
                           "harmonic_orders": list(settings.harmonic_orders)}
    if settings.campbell_max_rpm is not None:
        ana["campbell_max_rpm"] = _f(settings.campbell_max_rpm)
    out["analysis"] = ana
    return out


def _harmonic_rows(table: HarmonicTable) -> list[dict[str, Any]]:
    """The table's rows in the design file's inline form, coefficients in kg m, kg m^2."""
    unit = {"radial_force": "kg_m", "axial_force": "kg_m", "radial_torque": "kg_m2"}
    rows = []
    for i, h in enumerate(table.orders):
        row: dict[str, Any] = {"harmonic": _f(h)}
        for q in table.loads:
            row[f"{q}_{unit[q]}"] = _f(getattr(table, q)[i])
            row[f"{q}_phase_deg"] = _u(to_deg(getattr(table, f"{q}_phase")[i]))
        rows.append(row)
    return rows


def _run_up_record(design: Design) -> dict[str, Any]:
    """``[run_up]``: a ramp as its three keys, any other profile inline (CSV rows too)."""
    ru = design.run_up
    assert ru is not None
    p = ru.profile
    rec: dict[str, Any]
    if p.is_ramp:
        rec = {"from_rpm": _u(to_rpm(p.speeds[0])), "to_rpm": _u(to_rpm(p.speeds[1])),
               "duration_s": _f(p.times[1])}
    else:
        rec = {"profile_time_s": [_f(t) for t in p.times],
               "profile_speed_rpm": [_u(to_rpm(w)) for w in p.speeds]}
    return {**rec, "samples_per_period": ru.samples_per_period, "initial_state": ru.initial}


def _support_record(design: Design) -> dict[str, Any]:
    """``[support]``: Ks and Cs at S, and the heights."""
    s = design.support
    assert s is not None  # Design: a support or a platform
    return {
        "stiffness_N_per_m": [_f(v) for v in s.stiffness[:3]],
        "rotational_stiffness_N_m_per_rad": [_f(v) for v in s.stiffness[3:]],
        "h_AS_m": _f(s.h_AS), "h_AF_m": _f(s.h_AF), "h_AO_m": _f(s.h_AO),
        "damping_N_s_per_m": [_f(v) for v in s.damping[:3]],
        "rotational_damping_N_m_s_per_rad": [_f(v) for v in s.damping[3:]],
    }


def _platform_record(design: Design) -> dict[str, Any]:
    """``[platform]``, by its isolator's row (io/designfile/isolators.py)."""
    from wheeliso.io.designfile.isolators import isolator_record

    pd = design.platform
    assert pd is not None
    return isolator_record(pd)


def _control_record(design: Design) -> dict[str, Any]:
    """``[control]``: the active-control settings."""
    c = design.control
    assert c is not None
    ctl: dict[str, Any] = {
        "gain": _f(c.gain), "amplifier_constant_ohm": _f(c.Rf), "material": c.material,
        "sensor_thickness_m": _f(c.sensor_thickness),
        "actuator_thickness_m": _f(c.actuator_thickness),
        "laminated_segments": list(c.segments), "loops": c.loops,
        "n_modes": c.n_modes,
        "gain_study_max": _f(c.gains[-1]), "gain_study_points": len(c.gains),
        "imbalance_duration_s": _f(c.imbalance_duration),
        "harmonic_duration_s": _f(c.harmonic_duration),
        "harmonic_amplitude_N": _f(c.harmonic_amplitude),
        "impulse_speed_rpm": _u(to_rpm(c.impulse_speed)),
        "impulse_amplitude_N": _f(c.impulse_amplitude),
        "impulse_width_s": _f(c.impulse_width),
        "impulse_duration_s": _f(c.impulse_duration),
    }
    if c.beams is not None:
        ctl["laminated_beams"] = list(c.beams)
    if c.speed is not None:
        ctl["speed_rpm"] = _u(to_rpm(c.speed))
    ctl.update(_limits_record(c))
    from wheeliso.io.designfile.control_laws import laws_record

    ctl.update(laws_record(c.law_design, c.compare))  # law, [control.<law>], compare
    return ctl


def _limits_record(c: Any) -> dict[str, Any]:
    """The actuator-limit, clipped-run and placement keys (io.limits_section), resolved."""
    out: dict[str, Any] = {"clipped_simulation": c.clipped_simulation,
                           "clipped_duration_s": _f(c.clipped_duration),
                           "placement": c.placement, "anti_windup": c.anti_windup}
    if c.voltage_limit is not None:  # the material's default is derived, not stored
        out["voltage_limit_V"] = _f(c.voltage_limit)
    if c.clipped_speeds is not None:
        out["clipped_speeds_rpm"] = [_u(to_rpm(v)) for v in c.clipped_speeds]
    from wheeliso.io.designfile.placement import placement_record

    out.update(placement_record(c))  # only the placement keys that are set
    return out


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def provenance(command: Sequence[str], design_file: Path | None, design: Design,
               settings: AnalysisSettings) -> dict[str, Any]:
    """Versions, command line, design-file hash and the design as resolved.

    ``design_file`` is ``None`` for the built-in default design; its hash is then that of
    the shipped template the default is read from.
    """
    if design_file is None:
        from wheeliso.io.designfile.config import template_text

        source = "built-in default (wheeliso init-config writes it)"
        digest = hashlib.sha256(template_text().encode("utf-8")).hexdigest()
    else:
        source = str(design_file)
        digest = read_input(design_file, DESIGN_FILE).sha256
    return {
        "wheeliso_version": __version__,
        "python_version": platform.python_version(),
        "python_implementation": platform.python_implementation(),
        "platform": platform.platform(),
        "package_versions": {name: _version(name) for name in PACKAGES},
        "command": shlex.join(["wheeliso", *command]),
        "argv": list(command),
        "design_file": source,
        "design_file_sha256": digest,
        "design_resolved": resolved_design(design, settings),
    }
