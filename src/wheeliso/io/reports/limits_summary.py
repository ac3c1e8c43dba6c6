"""Summary fragments of the actuator limits and the layer placement (format only).

``summary.json`` gets ``actuator_limits`` and ``placement`` from :func:`limits_summary`
and :func:`placement_summary`; ``summary.md`` their sections from
:func:`limits_markdown` and :func:`placement_markdown`. Nothing here computes: the
numbers come from :mod:`wheeliso.control.limits.run`.
"""

from __future__ import annotations

import math
from typing import Any

from wheeliso.control.limits.clipped import ClippedSimulation
from wheeliso.control.limits.placement import PlacementRanking
from wheeliso.control.limits.run import ActuatorLimits
from wheeliso.units import to_rpm

__all__ = ["limits_summary", "placement_summary", "limits_markdown", "placement_markdown"]


def _clipped(c: ClippedSimulation) -> dict[str, Any]:
    return {
        "speeds_rpm": [float(to_rpm(c.speeds[0])), float(to_rpm(c.speeds[-1]))],
        "duration_s": float(c.times[-1] - c.times[0]),
        "integrator": f"scipy.integrate.solve_ivp {c.method}, rtol {c.rtol:g}, "
                      f"atol {float(c.atol.min()):.3g} to {float(c.atol.max()):.3g} by "
                      "state",
        "disturbances": c.description,
        "peak_Fx_out_linear_N": c.peak("Fx_out", clipped=False),
        "peak_Fx_out_clipped_N": c.peak("Fx_out"),
        "saturated_fraction": c.saturated_fraction,
        "anti_windup": c.anti_windup,
        "law_has_windup_map": c.windup_map,
        "actuator_work_linear_J": float(c.work_linear.sum()),
        "actuator_work_clipped_J": float(c.work_clipped.sum()),
    }


def limits_summary(limits: ActuatorLimits) -> dict[str, Any]:
    """``summary.json["actuator_limits"]``."""
    d = limits.demand
    out: dict[str, Any] = {
        "voltage_limit_V": d.limit, "limit_source": limits.limit_source, "law": d.law,
        "disturbances": list(d.disturbances),
        "speed_range_rpm": [float(to_rpm(d.speeds[0])), float(to_rpm(d.speeds[-1]))],
        "peak_voltage_V": d.peak, "peak_speed_rpm": float(to_rpm(d.peak_speed)),
        "peak_loop": d.peak_loop,
        "margin": d.margin if math.isfinite(d.margin) else None,
        "within_limit": d.within_limit,
        "clipped_run_up": None if limits.clipped is None else _clipped(limits.clipped),
    }
    return out


def placement_summary(ranking: PlacementRanking) -> dict[str, Any]:
    """``summary.json["placement"]``."""
    rows = []
    for i, r in enumerate(ranking.rows):
        rows.append({
            "rank": i + 1, "placement": r.name, "pairs": [list(p) for p in r.pairs],
            "score": r.score, "modes_that_matter": list(r.modes),
            "missed": list(r.missed), "uncontrollable": list(r.uncontrollable),
            "unobservable": list(r.unobservable), "min_damping_ratio": r.min_damping,
            "damped_modes": list(r.damped_modes),
        })
        if r.patches:  # spans of a patch candidate (whole segments: no key, as before)
            rows[-1]["patches"] = [[p.beam, p.segment, p.start, p.end] for p in r.patches]
    return {"criterion": ranking.criterion, "law": ranking.law,
            "evaluation_speed_rpm": float(to_rpm(ranking.evaluation_speed)),
            "pbh_speeds_rpm": [float(to_rpm(w)) for w in ranking.speeds],
            "n_modes": ranking.n_modes, "rows": rows}


def limits_markdown(s: dict[str, Any]) -> list[str]:
    """The ``## Actuator limits`` section of ``summary.md``."""
    margin = "no voltage needed" if s["margin"] is None else f"margin {s['margin']:.3g}"
    verdict = "within the limit" if s["within_limit"] else "**above the limit**"
    lines = ["## Actuator limits", "",
             f"Limit {s['voltage_limit_V']:.4g} V ({s['limit_source']}). Steady demand of "
             f"{s['law']} for {', '.join(s['disturbances'])} over "
             f"{s['speed_range_rpm'][0]:.0f} to {s['speed_range_rpm'][1]:.0f} rpm and at the "
             f"evaluation speed: peak {s['peak_voltage_V']:.4g} V at "
             f"{s['peak_speed_rpm']:.1f} rpm (loop {s['peak_loop']}), {margin}: {verdict}.",
             ""]
    c = s["clipped_run_up"]
    if c is not None:
        lines += [f"Clipped run-up {c['speeds_rpm'][0]:.0f} to {c['speeds_rpm'][1]:.0f} rpm in "
                  f"{c['duration_s']:g} s ({c['disturbances']}; {c['integrator']}): peak "
                  f"Fx_out {c['peak_Fx_out_clipped_N']:.4g} N clipped against "
                  f"{c['peak_Fx_out_linear_N']:.4g} N with unlimited actuators; saturated "
                  f"{100 * c['saturated_fraction']:.0f} % of the time; the actuators' work "
                  f"{c['actuator_work_clipped_J']:.3g} J (linear "
                  f"{c['actuator_work_linear_J']:.3g} J; negative: they dissipate)."
                  + _windup_words(c), ""]
    return lines


def _windup_words(c: dict[str, Any]) -> str:
    if not c.get("law_has_windup_map"):
        return ""  # no state of the law responds to its voltage: nothing to wind up
    return (" Anti-windup: the law's observer sees the applied voltage."
            if c["anti_windup"] else
            " No anti-windup: the law's observer sees the commanded voltage.")


def placement_markdown(s: dict[str, Any]) -> list[str]:
    """The ``## Layer placement`` section of ``summary.md`` (a ``spans`` column when a
    candidate is made of patches)."""
    spans = any("patches" in r for r in s["rows"])
    lines = ["## Layer placement", "",
             "Candidates ranked by the weakest modal Hankel singular value of the "
             f"{s['criterion']}"
             f"; PBH at {', '.join(f'{w:.0f}' for w in s['pbh_speeds_rpm'])} rpm; damping "
             f"with {s['law']} at {s['evaluation_speed_rpm']:.1f} rpm.", "",
             "| rank | placement | pairs | score | min damping | missed modes |",
             "|---:|---|---:|---:|---:|---|"]
    if spans:
        lines[-2:] = ["| rank | placement | pairs | spans | score | min damping | missed modes |",
                      "|---:|---|---:|---|---:|---:|---|"]
    for r in s["rows"]:
        z = "" if r["min_damping_ratio"] is None else f"{r['min_damping_ratio']:.4f}"
        missed = ", ".join(r["missed"]) or "none"
        span = f" {_spans(r)} |" if spans else ""
        lines.append(f"| {r['rank']} | {r['placement']} | {len(r['pairs'])} |{span} "
                     f"{r['score']:.3e} | {z} | {missed} |")
    if spans:
        lines += ["", "Spans: fractions of each segment from its plate-side end "
                  "(docs/control.md); each patch is one electrode."]
    return [*lines, ""]


def _spans(row: dict[str, Any]) -> str:
    """The distinct spans of a row's patches, ``whole`` for whole segments."""
    ps = row.get("patches")
    if not ps:
        return "whole"
    out = dict.fromkeys("whole" if (a, b) == (0.0, 1.0) else f"{a:g}-{b:g}"
                        for _, _, a, b in ps)
    return ", ".join(out)
