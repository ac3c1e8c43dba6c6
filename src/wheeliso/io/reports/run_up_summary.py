"""The run-up's part of ``summary.json`` and ``summary.md``: peaks against the steady state.

Formats a :class:`~wheeliso.analysis.run_up.RunUpResult` computed by the pipeline.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.run_up import RunUpResult

__all__ = ["run_up_markdown", "run_up_summary"]

_RADIAL_UNITS = {"F_radial_out": "N", "M_radial_out": "N_m"}
#: Rows below this fraction of the largest peak of their unit are left out of summary.md
#: (summary.json keeps them).
NEGLIGIBLE = 1e-6


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(f"{float(x):.10g}")


def _key(channel: str) -> str:
    """The channel with its unit as a JSON-key suffix: ``Fx_out_N``, ``M_radial_out_N_m``."""
    if channel in OUTPUT_NAMES:
        return output_channel(channel).key
    unit = _RADIAL_UNITS.get(channel)
    return channel if unit is None else f"{channel}_{unit}"


def _peaks(result: RunUpResult, channel: str) -> dict[str, Any]:
    run, steady = result.peak(channel), result.steady_peak(channel)
    crit = result.nearest_critical(channel)
    crit_rpm = None if crit is None else float(to_rpm(abs(crit.speed)))
    run_rpm = float(to_rpm(run.speed))
    return {
        "run_peak": _num(run.value), "run_peak_speed_rpm": _num(run_rpm),
        "run_peak_time_s": _num(run.time),
        "steady_peak": _num(steady.value),
        "steady_peak_speed_rpm": _num(float(to_rpm(steady.speed))),
        "run_over_steady": _num(run.value / steady.value) if steady.value > 0 else None,
        "nearest_critical_speed_rpm": _num(crit_rpm),
        "run_peak_minus_critical_rpm": None if crit_rpm is None else _num(
            abs(run_rpm) - crit_rpm),
    }


def run_up_summary(result: RunUpResult) -> dict[str, Any]:
    """The run's settings and, per channel, its peak beside the steady peak and the
    critical speed nearest that (``summary.json`` key ``run_up``)."""
    p = result.profile
    return {
        "disturbances": list(result.disturbances),
        "description": result.description,
        "profile": {
            "points": len(p.times), "start_s": _num(p.start), "duration_s": _num(p.duration),
            "from_rpm": _num(float(to_rpm(p.speeds[0]))),
            "to_rpm": _num(float(to_rpm(p.speeds[-1]))),
            "max_abs_speed_rpm": _num(float(to_rpm(p.max_abs_speed))),
        },
        "initial_state": result.initial,
        "samples": int(result.times.size),
        "time_step_s": _num(result.time_step),
        "samples_per_period": result.samples_per_period,
        "envelope_window_revolutions": _num(result.window_revolutions),
        "critical_speeds_rpm": [_num(float(to_rpm(abs(c.speed)))) for c in result.critical],
        "peaks": {_key(c): _peaks(result, c) for c in result.channels},
    }


def _f(x: Any, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def run_up_markdown(s: dict[str, Any]) -> list[str]:
    """The ``## Run-up transient`` section of ``summary.md`` from :func:`run_up_summary`."""
    p = s["profile"]
    crit = ", ".join(f"{c:.1f}" for c in s["critical_speeds_rpm"]) or "none in range"
    lines = [
        "## Run-up transient", "",
        f"{s['description']}: {p['from_rpm']:g} -> {p['to_rpm']:g} rpm in "
        f"{p['duration_s']:g} s ({p['points']} profile points), from "
        f"{'the steady state' if s['initial_state'] == 'steady' else 'rest'}; "
        f"{s['samples']} samples of {s['time_step_s']:.4g} s ({s['samples_per_period']} per "
        f"period of the highest excitation frequency; the instantaneous record is "
        f"`run_up.csv`). Critical speeds excited in range [rpm]: {crit}. Envelope: the peak "
        f"of each window of {s['envelope_window_revolutions']:g} revolution(s); steady: the "
        "steady-state amplitude at constant speed.", "",
        "| channel | run peak | at [rpm] | steady peak | at [rpm] | run / steady | "
        "nearest critical [rpm] | run peak - critical [rpm] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    size = {k: max(r["run_peak"] or 0.0, r["steady_peak"] or 0.0)
            for k, r in s["peaks"].items()}
    for key, r in s["peaks"].items():
        unit = "N_m" if key.endswith("_N_m") else "N"
        top = max(v for k, v in size.items() if k.endswith("_N_m") == (unit == "N_m"))
        if not size[key] > NEGLIGIBLE * top:  # round-off, e.g. Fz_out under imbalance
            continue
        name = key.replace("_N_m", " [N m]").replace("_N", " [N]")
        lines.append(
            f"| {name} | {_f(r['run_peak'], '.4g')} | {_f(r['run_peak_speed_rpm'], '.0f')} | "
            f"{_f(r['steady_peak'], '.4g')} | {_f(r['steady_peak_speed_rpm'], '.0f')} | "
            f"{_f(r['run_over_steady'], '.3f')} | "
            f"{_f(r['nearest_critical_speed_rpm'], '.1f')} | "
            f"{_f(r['run_peak_minus_critical_rpm'], '+.1f')} |")
    return [*lines, ""]
