"""The run-up's part of ``summary.json`` and ``summary.md``: peaks against the steady state.

Formats a :class:`~wheeliso.analysis.run_up.RunUpResult` computed by the pipeline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from wheeliso.io.reports.record import Record
from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.units import to_rpm
from wheeliso.user_text import md_text

if TYPE_CHECKING:
    from wheeliso.analysis.run_up import RunUpResult

__all__ = ["RunUpPeak", "RunUpProfile", "RunUpSummary"]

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


@dataclass(frozen=True)
class RunUpPeak(Record):
    """One channel: its run-up peak beside its steady peak and the nearest critical speed."""

    run_peak: float | None
    run_peak_speed_rpm: float | None
    run_peak_time_s: float | None
    steady_peak: float | None
    steady_peak_speed_rpm: float | None
    run_over_steady: float | None
    nearest_critical_speed_rpm: float | None
    run_peak_minus_critical_rpm: float | None

    @classmethod
    def of(cls, result: RunUpResult, channel: str) -> RunUpPeak:
        run, steady = result.peak(channel), result.steady_peak(channel)
        crit = result.nearest_critical(channel)
        crit_rpm = None if crit is None else float(to_rpm(abs(crit.speed)))
        run_rpm = float(to_rpm(run.speed))
        return cls(_num(run.value), _num(run_rpm), _num(run.time), _num(steady.value),
                   _num(float(to_rpm(steady.speed))),
                   _num(run.value / steady.value) if steady.value > 0 else None,
                   _num(crit_rpm), None if crit_rpm is None else _num(abs(run_rpm) - crit_rpm))


@dataclass(frozen=True)
class RunUpProfile(Record):
    """The speed profile of the run."""

    points: int
    start_s: float | None
    duration_s: float | None
    from_rpm: float | None
    to_rpm: float | None
    max_abs_speed_rpm: float | None


@dataclass(frozen=True)
class RunUpSummary(Record):
    """``summary.json["run_up"]``: the run's settings and, per channel, its peak beside
    the steady peak and the critical speed nearest that."""

    disturbances: tuple[str, ...]
    description: str
    profile: RunUpProfile
    initial_state: str
    samples: int
    time_step_s: float | None
    samples_per_period: int
    envelope_window_revolutions: float | None
    critical_speeds_rpm: tuple[float | None, ...]
    peaks: dict[str, RunUpPeak]

    @classmethod
    def of(cls, result: RunUpResult) -> RunUpSummary:
        p = result.profile
        return cls(
            tuple(result.disturbances), result.description, RunUpProfile(
                len(p.times), _num(p.start), _num(p.duration),
                _num(float(to_rpm(p.speeds[0]))), _num(float(to_rpm(p.speeds[-1]))),
                _num(float(to_rpm(p.max_abs_speed)))),
            result.initial, int(result.times.size), _num(result.time_step),
            result.samples_per_period, _num(result.window_revolutions),
            tuple(_num(float(to_rpm(abs(c.speed)))) for c in result.critical),
            {_key(c): RunUpPeak.of(result, c) for c in result.channels})

    def markdown(self) -> list[str]:
        """The ``## Run-up transient`` section of ``summary.md``."""
        p = self.profile
        crit = ", ".join(f"{c:.1f}" for c in self.critical_speeds_rpm) or "none in range"
        lines = [
            "## Run-up transient", "",
            f"{md_text(self.description)}: {p.from_rpm:g} -> {p.to_rpm:g} rpm in "
            f"{p.duration_s:g} s ({p.points} profile points), from "
            f"{'the steady state' if self.initial_state == 'steady' else 'rest'}; "
            f"{self.samples} samples of {self.time_step_s:.4g} s ({self.samples_per_period} "
            f"per period of the highest excitation frequency; the instantaneous record is "
            f"`run_up.csv`). Critical speeds excited in range [rpm]: {crit}. Envelope: the "
            f"peak of each window of {self.envelope_window_revolutions:g} revolution(s); "
            "steady: the steady-state amplitude at constant speed.", "",
            "| channel | run peak | at [rpm] | steady peak | at [rpm] | run / steady | "
            "nearest critical [rpm] | run peak - critical [rpm] |",
            "|---|---|---|---|---|---|---|---|",
        ]
        return [*lines, *self._rows(), ""]

    def _rows(self) -> list[str]:
        size = {k: max(r.run_peak or 0.0, r.steady_peak or 0.0) for k, r in self.peaks.items()}
        rows = []
        for key, r in self.peaks.items():
            unit = "N_m" if key.endswith("_N_m") else "N"
            top = max(v for k, v in size.items() if k.endswith("_N_m") == (unit == "N_m"))
            if not size[key] > NEGLIGIBLE * top:  # round-off, e.g. Fz_out under imbalance
                continue
            name = key.replace("_N_m", " [N m]").replace("_N", " [N]")
            rows.append(
                f"| {name} | {_f(r.run_peak, '.4g')} | {_f(r.run_peak_speed_rpm, '.0f')} | "
                f"{_f(r.steady_peak, '.4g')} | {_f(r.steady_peak_speed_rpm, '.0f')} | "
                f"{_f(r.run_over_steady, '.3f')} | "
                f"{_f(r.nearest_critical_speed_rpm, '.1f')} | "
                f"{_f(r.run_peak_minus_critical_rpm, '+.1f')} |")
        return rows


def _f(x: float | None, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)
