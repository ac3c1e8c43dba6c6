"""Summary of a control-law comparison: plain-JSON dict and a Markdown section.

:func:`laws_summary` turns a :class:`~wheeliso.control.study.compare.LawComparison` into plain
types (units in the keys; an infinite margin -- no crossover -- is ``null``);
:func:`laws_markdown` renders that dict (so it works on a re-loaded ``summary.json``).
"""

from __future__ import annotations

import math
from typing import Any

from wheeliso.control.study.compare import LawComparison, LawResult
from wheeliso.units import to_rpm

__all__ = ["laws_summary", "laws_markdown"]


def _num(x: float) -> float | None:
    """``None`` for an infinite or undefined number (JSON has neither)."""
    return float(x) if math.isfinite(x) else None


def _law(r: LawResult) -> dict[str, Any]:
    return {
        "law": r.name,
        "description": r.description,
        "peak_Fx_out_N": r.peak_Fx_out_N,
        "Fx_out_at_critical_N": r.Fx_out_at_critical_N,
        "max_Va_V": r.max_Va_V,
        "min_damping_ratio": r.min_damping_ratio,
        "worst_speed_rpm": float(to_rpm(r.worst_speed)),
        "stable_over_speed_range": r.stable_over_speed_range,
        "gain_margin_dB": _num(r.gain_margin_dB),
        "phase_margin_deg": _num(r.phase_margin_deg),
        "loop_margins": [{"loop": m.loop, "gain_margin_dB": _num(m.gain_margin_dB),
                          "phase_margin_deg": _num(m.phase_margin_deg)} for m in r.margins],
        "disk_margin": {
            key: {"speed_rpm": float(to_rpm(d.speed)), "alpha": _num(d.alpha),
                  "gain_margin_dB": _num(d.gain_margin_dB),
                  "phase_margin_deg": _num(d.phase_margin_deg)}
            for key, d in (("design_speed", r.disk_design), ("worst_speed", r.disk_worst))},
        "sensor_noise_rms_N": r.noise_rms_N,
    }


def laws_summary(cmp: LawComparison) -> dict[str, Any]:
    """The comparison as plain JSON types."""
    return {
        "design_speed_rpm": float(to_rpm(cmp.design_speed)),
        "critical_speed_rpm": float(to_rpm(cmp.critical_speed)),
        "speed_range_rpm": [float(to_rpm(cmp.speeds[0])), float(to_rpm(cmp.speeds[-1]))],
        "n_speeds": int(cmp.speeds.size),
        "imbalance": cmp.imbalance,
        "uncontrolled_peak_Fx_out_N": max(float(cmp.uncontrolled_Fx_out_N.max()),
                                          cmp.uncontrolled_at_critical_N),
        "uncontrolled_Fx_out_at_critical_N": cmp.uncontrolled_at_critical_N,
        "passive_peak_Fx_out_N": (None if cmp.passive_Fx_out_N is None
                                  else float(cmp.passive_Fx_out_N.max())),
        "laws": [_law(r) for r in cmp.laws],
        "skipped": [{"law": n, "reason": why} for n, why in cmp.skipped],
    }


def _fmt(x: float | None, spec: str) -> str:
    return "inf" if x is None else format(x, spec)


def laws_markdown(s: dict[str, Any]) -> str:
    """A ``## Control laws compared`` Markdown section from :func:`laws_summary`."""
    lo, hi = s["speed_range_rpm"]
    lines = [
        "## Control laws compared",
        "",
        f"Every law designed at {s['design_speed_rpm']:.1f} rpm on the study's Ritz basis "
        f"and checked at {s['n_speeds']} speeds from {lo:.0f} to {hi:.0f} rpm; steady "
        f"response to the {s['imbalance']} imbalance (critical speed "
        f"{s['critical_speed_rpm']:.1f} rpm). Fx_out uncontrolled (layers, open loop): "
        f"{s['uncontrolled_Fx_out_at_critical_N']:.4g} N at the critical speed, peak "
        f"{s['uncontrolled_peak_Fx_out_N']:.4g} N"
        + ("" if s["passive_peak_Fx_out_N"] is None
           else f"; passive platform (no layers): peak {s['passive_peak_Fx_out_N']:.4g} N "
                "over the sweep speeds") + ".",
        "",
        "| law | peak Fx_out [N] | Fx_out at critical [N] | max Va [V] | min damping | "
        "worst speed [rpm] | stable | GM [dB] | PM [deg] | disk margin (design / worst) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in s["laws"]:
        dm = r["disk_margin"]
        lines.append(
            f"| {r['law']} | {r['peak_Fx_out_N']:.4g} | {r['Fx_out_at_critical_N']:.4g} | "
            f"{r['max_Va_V']:.3g} | {r['min_damping_ratio']:.3g} | "
            f"{r['worst_speed_rpm']:.0f} | {'yes' if r['stable_over_speed_range'] else 'NO'} | "
            f"{_fmt(r['gain_margin_dB'], '.3g')} | {_fmt(r['phase_margin_deg'], '.3g')} | "
            f"{_fmt(dm['design_speed']['alpha'], '.3g')} / "
            f"{_fmt(dm['worst_speed']['alpha'], '.3g')} |")
    lines += ["", "Margins: per loop, the loop broken at its actuator with the others "
              "closed, at the design speed (the smallest over the loops; inf: no "
              "crossover). Disk margin: the symmetric multi-loop disk margin alpha "
              "(Seiler, Packard & Gahinet 2020; a guaranteed lower bound) at the design "
              "speed and at the speed of the lowest damping ratio.", ""]
    for r in s["laws"]:
        lines.append(f"- **{r['law']}**: {r['description']}")
        if r["sensor_noise_rms_N"]:
            rms = ", ".join(f"{k} {v:.3g} N" for k, v in r["sensor_noise_rms_N"].items())
            lines.append(f"  RMS force at O from the assumed sensor noise alone: {rms}.")
    for sk in s["skipped"]:
        lines.append(f"- **{sk['law']}**: {sk['reason']}")
    return "\n".join(lines) + "\n"
