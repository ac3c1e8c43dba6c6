"""The summary's section on a two-body wheel's own modes (formats only; docs/wheel.md).

:func:`wheel_modes_summary` turns the pipeline's
:class:`~wheeliso.analysis.wheel_modes.WheelModes` and the criteria verdicts into plain
JSON types; :func:`wheel_modes_markdown` prints them.
"""

from __future__ import annotations

import math
from typing import Any

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.modal import mode_type_name
from wheeliso.analysis.wheel_modes import ModeList, WheelModes
from wheeliso.design.criteria import Criterion
from wheeliso.units import to_rpm
from wheeliso.wheel import Bearing

__all__ = ["wheel_modes_summary", "wheel_modes_markdown"]

_CRITERIA = ("seventh_above_max_speed", "no_critical_speed_in_range")


def _num(x: float | None) -> float | None:
    if x is None or not math.isfinite(float(x)):
        return None
    return float(f"{float(x):.10g}")


def _modes(m: ModeList) -> list[dict[str, Any]]:
    return [{"frequency_hz": _num(f), "mode_type": t, "damping_ratio": _num(z)}
            for f, t, z in zip(m.frequencies_hz, m.types, m.damping_ratios, strict=True)]


def _critical(c: CriticalSpeed) -> dict[str, Any]:
    return {"speed_rpm": _num(abs(float(to_rpm(c.speed)))), "frequency_hz": _num(c.frequency_hz),
            "mode_type": c.mode_type, "order": c.order,
            "excited_by_imbalance": c.excited_by_imbalance,
            "excitations": list(c.excitations)}


def wheel_modes_summary(wm: WheelModes, bearing: Bearing,
                        criteria: list[Criterion]) -> dict[str, Any]:
    """``summary.json``'s ``wheel_modes``: the bearing, the wheel's own modes on a rigid
    mount and on the isolator at rest and at the top speed, the critical speeds they
    bring and the verdicts of the criteria that look at them."""
    return {
        "bearing": {
            "radial_stiffness_N_per_m": _num(bearing.radial_stiffness),
            "axial_stiffness_N_per_m": _num(bearing.axial_stiffness),
            "rocking_stiffness_N_m_per_rad": _num(bearing.rocking_stiffness),
            "radial_damping_N_s_per_m": _num(bearing.radial_damping),
            "axial_damping_N_s_per_m": _num(bearing.axial_damping),
            "rocking_damping_N_m_s_per_rad": _num(bearing.rocking_damping),
        },
        "rigid_mount_undamped_hz": dict(zip(("radial", "axial", "rocking"),
                                            (_num(f) for f in wm.rigid_mount_hz),
                                            strict=True)),
        "top_speed_rpm": _num(float(to_rpm(wm.top_speed))),
        "rigid_mount_at_rest": _modes(wm.rigid_mount_at_rest),
        "rigid_mount_at_top_speed": _modes(wm.rigid_mount_at_top),
        "coupled_at_rest": _modes(wm.coupled_at_rest),
        "coupled_at_top_speed": _modes(wm.coupled_at_top),
        "wheel_mode_critical_speeds": [_critical(c) for c in wm.wheel_critical],
        "critical_speeds_in_range": [_critical(c) for c in wm.critical_in_range],
        "criteria": {c.key: {"verdict": c.verdict, "value": _num(c.value),
                             "margin": _num(c.margin), "note": c.note}
                     for c in criteria if c.key in _CRITERIA},
    }


def _row(title: str, modes: list[dict[str, Any]]) -> str:
    cells = ", ".join(f"{m['frequency_hz']:.2f} ({mode_type_name(m['mode_type'])})"
                      for m in modes)
    return f"| {title} | {cells or '-'} |"


def wheel_modes_markdown(s: dict[str, Any]) -> list[str]:
    """The ``## The wheel's own modes`` section of ``summary.md``."""
    b, rm, top = s["bearing"], s["rigid_mount_undamped_hz"], s["top_speed_rpm"]
    lines = [
        "## Own modes of the wheel (two-body wheel)", "",
        f"The flywheel sits on its bearing in the wheel base (docs/wheel.md): k_r = "
        f"{b['radial_stiffness_N_per_m']:.6g} N/m, k_a = {b['axial_stiffness_N_per_m']:.6g} "
        f"N/m, k_theta = {b['rocking_stiffness_N_m_per_rad']:.6g} N m/rad; on a rigid mount "
        f"at rest (undamped) radial {rm['radial']:.4g} Hz, axial {rm['axial']:.4g} Hz, "
        f"rocking {rm['rocking']:.4g} Hz.", "",
        "| case | frequencies [Hz] (damped) |", "|---|---|",
        _row("rigid mount, at rest", s["rigid_mount_at_rest"]),
        _row(f"rigid mount, {top:g} rpm (gyroscopic split)", s["rigid_mount_at_top_speed"]),
        _row("on the isolator, at rest", s["coupled_at_rest"]),
        _row(f"on the isolator, {top:g} rpm", s["coupled_at_top_speed"]), "",
    ]
    crit = s["critical_speeds_in_range"]
    inside = ", ".join(f"{c['speed_rpm']:.1f} rpm ({mode_type_name(c['mode_type'])}, "
                       f"k = {c['order']:g})" for c in crit) or "none"
    wheel = ", ".join(f"{c['speed_rpm']:.1f} rpm ({mode_type_name(c['mode_type'])}, "
                      f"k = {c['order']:g})" for c in s["wheel_mode_critical_speeds"]) or "none"
    lines += [f"Crossings of the wheel's own branches with omega = k Omega: {wheel}. "
              f"Excited critical speeds inside the working range: {inside}.", ""]
    for key, c in s["criteria"].items():
        note = f" ({c['note']})" if c["note"] else ""
        value = "-" if c["value"] is None else f"{c['value']:.4g}"
        lines.append(f"- `{key}`: **{c['verdict']}**, value {value}{note}")
    return lines + [""]
