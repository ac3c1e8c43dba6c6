"""Summary of the active-control study: plain-JSON dict and a Markdown section.

:func:`control_summary` turns an :class:`~wheeliso.control.study.run.ActiveControlResult`
into plain Python types (``dict``, ``list``, ``str``, ``float``, ``int``, ``bool``;
complex numbers as ``{"real": .., "imag": ..}``; units in the keys: ``_rpm``, ``_hz``,
``_N``, ``_N_m``, ``_V``, ``_s``); :func:`control_markdown` renders that dict (so it works
on a re-loaded ``summary.json`` too). Only the design's own numbers: a reproduced
paper's values (Table 4 of Zhou & Li 2012, ...) are in :mod:`wheeliso.papers`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from wheeliso.analysis.modal import mode_type_name
from wheeliso.control.piezo.layers import VERTICAL_SEGMENTS
from wheeliso.control.study.results import ActiveControlResult
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS, output_channel
from wheeliso.units import to_rpm

__all__ = ["control_summary", "control_markdown"]

#: The forces at O (the impulse responses report their peaks, Figs. 14-15).
_FORCES = tuple(c.name for c in TRANSMITTED_OUTPUTS if c.quantity == "force")


def _complex(z: complex) -> dict[str, float]:
    return {"real": float(z.real), "imag": float(z.imag)}


def _amplitudes(values: dict[str, float], va_names: list[str]) -> dict[str, float]:
    out = {c.key: float(values[c.name]) for c in TRANSMITTED_OUTPUTS}
    out["Va_max_V"] = float(max(values[v] for v in va_names))
    out["Vs_max_V"] = float(max(values["Vs" + v[2:]] for v in va_names))
    return out


def control_summary(result: ActiveControlResult) -> dict[str, Any]:
    """The study as plain JSON types (see the module docstring for the conventions)."""
    s = result.settings
    names = list(result.loop_names)
    va = [f"Va_{m}" for m in names]
    rep = result.controllability
    steady = {}
    for case, amp in result.steady.items():
        steady[f"{case}_imbalance"] = {
            "without_control": _amplitudes(amp.open_loop, va),
            "with_control": _amplitudes(amp.closed_loop, va),
            "Fx_out_ratio": float(amp.ratio("Fx_out")),
        }
    impulses = {}
    for key in ("impulse_x", "impulse_z"):
        r = result.responses[key]
        impulses[key] = {
            "description": r.description,
            "without_control": {f"peak_{output_channel(f).key}": float(
                np.abs(r.open_loop[f]).max()) for f in _FORCES},
            "with_control": {f"peak_{output_channel(f).key}": float(
                np.abs(r.closed_loop[f]).max()) for f in _FORCES},
        }
    gs = result.gain_study
    return {
        "evaluation_speed_rpm": float(to_rpm(result.speed)),
        "evaluation_speed_is_critical": s.speed is None,
        "gain": float(result.law.gain),  # the law that ran (settings.gain by default)
        "law": result.law.describe(),
        "Rf_ohm": float(s.Rf),
        "material": s.piezo_material.name,
        "loops": s.loops,
        "loop_names": names,
        "segments": list(s.segments),
        "critical_speed_without_piezo_rpm": float(to_rpm(result.critical_passive.speed)),
        "critical_speed_with_piezo_rpm": float(to_rpm(result.critical_piezo.speed)),
        "damping_table": [
            {
                "mode": row.label,
                "type": mode_type_name(row.mode_type),
                "eigenvalue_before_hz": _complex(row.eigenvalue_before_hz),
                "eigenvalue_after_hz": _complex(row.eigenvalue_after_hz),
                "damping_ratio_before": float(row.damping_before),
                "damping_ratio_after": float(row.damping_after),
            }
            for row in result.damping
        ],
        "controllability": {
            "rank": int(rep.rank),
            "size": int(rep.n_states),
            "uncontrollable": list(rep.uncontrollable_modes),
            "summary": rep.summary(),
        },
        "steady_amplitudes": steady,
        "axial_frequency_hz": float(result.axial_frequency_hz),
        "impulses": impulses,
        "gain_study": {
            "gains": [float(g) for g in gs.gains],
            "Fx_out_N": [float(v) for v in gs.Fx_out],
            "Va_max_V": [float(v) for v in gs.max_actuator_voltage],
        },
        "model": {
            "full_dofs": int(result.platform.system.n_dofs),
            "basis_dofs": int(result.modal_system.n_dofs),
            "n_modes": int(s.n_modes),
            "state_space_states": int(result.state_space.nstates),
        },
        "timings_s": {k: float(v) for k, v in result.timings.items()},
    }


def _eig(z: dict[str, float], digits: int = 4) -> str:
    sign = "+" if z["imag"] >= 0 else "-"
    return f"{z['real']:.{digits}f} {sign} {abs(z['imag']):.{digits}f}i"


def control_markdown(summary: dict[str, Any]) -> str:
    """A ``## Active control`` Markdown section from :func:`control_summary`'s dict."""
    w = summary["evaluation_speed_rpm"]
    where = ("the critical speed with the piezo layers" if summary["evaluation_speed_is_critical"]
             else "the chosen speed")
    segments = tuple(summary.get("segments", VERTICAL_SEGMENTS))
    beams = ("vertical beam segments" if segments == VERTICAL_SEGMENTS
             else "beam segments " + ", ".join(str(k) for k in segments))
    lines = [
        "## Active control",
        "",
        f"Piezo sensor/actuator layers on the {beams}, {len(summary['loop_names'])} "
        f"feedback loop(s) ({summary['loops']}), material {summary['material']}, "
        f"Rf = {summary['Rf_ohm']:.3g} Ohm, {summary['law']}; "
        f"evaluated at {w:.1f} rpm ({where}).",
        "",
        f"Critical speed (forward whirl, imbalance-excited) without / with the piezo layers: "
        f"{summary['critical_speed_without_piezo_rpm']:.1f} / "
        f"{summary['critical_speed_with_piezo_rpm']:.1f} rpm.",
        "",
        f"Eigenvalues `s/2pi + i wd/2pi` [Hz] and damping ratios before / after control "
        f"at {w:.1f} rpm.",
        "",
        "| mode | type | eigenvalue before | eigenvalue after | z before | z after |",
        "|---|---|---|---|---|---|",
    ]
    for row in summary["damping_table"]:
        lines.append(
            f"| {row['mode']} | {row['type']} | {_eig(row['eigenvalue_before_hz'])} | "
            f"{_eig(row['eigenvalue_after_hz'])} | {row['damping_ratio_before']:.5f} | "
            f"{row['damping_ratio_after']:.5f} |"
        )
    c = summary["controllability"]
    bad = ", ".join(c["uncontrollable"]) if c["uncontrollable"] else "none"
    lines += [
        "",
        f"Controllability of the first six modes (Eq. 32): rank {c['rank']} of {c['size']}; "
        f"uncontrollable: {bad}.",
        "",
        f"Steady amplitudes at {w:.1f} rpm without / with control:",
        "",
        "| disturbance | Fx_out [N] | Fy_out [N] | Mx_out [N m] | My_out [N m] "
        "| max actuator voltage [V] | Fx_out ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for case, amp in summary["steady_amplitudes"].items():
        a, b = amp["without_control"], amp["with_control"]
        lines.append(
            f"| {case.replace('_', ' ')} | {a['Fx_out_N']:.4g} / {b['Fx_out_N']:.4g} | "
            f"{a['Fy_out_N']:.4g} / {b['Fy_out_N']:.4g} | {a['Mx_out_N_m']:.4g} / "
            f"{b['Mx_out_N_m']:.4g} | {a['My_out_N_m']:.4g} / {b['My_out_N_m']:.4g} | "
            f"{b['Va_max_V']:.3g} | {amp['Fx_out_ratio']:.3f} |"
        )
    gs = summary["gain_study"]
    g, fx, v = gs["gains"], gs["Fx_out_N"], gs["Va_max_V"]
    picks = [i for i, gi in enumerate(g) if gi in (0.0, 100.0, 200.0, 500.0)] or [0, len(g) - 1]
    lines += [
        "",
        "Gain study (static imbalance): "
        + ", ".join(f"Gc = {g[i]:g}: Fx_out {fx[i]:.3g} N, Va {v[i]:.3g} V" for i in picks)
        + ".",
        "",
    ]
    return "\n".join(lines)
