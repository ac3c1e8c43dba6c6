"""Summary of a control-law comparison: a record and its Markdown section.

:meth:`LawsSummary.of` turns a :class:`~wheeliso.control.compare.LawComparison` into a
record of plain types (units in the keys; an infinite margin -- no crossover -- is
``null``); :meth:`LawsSummary.markdown` renders it (so it works on a re-loaded
``summary.json``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from wheeliso.io.reports.record import Record
from wheeliso.units import to_rpm
from wheeliso.user_text import md_text

if TYPE_CHECKING:  # the control path's types; imported only when it runs
    from wheeliso.control.study.compare import LawComparison, LawResult

__all__ = ["LawsSummary"]


def _num(x: float) -> float | None:
    """``None`` for an infinite or undefined number (JSON has neither)."""
    return float(x) if math.isfinite(x) else None


@dataclass(frozen=True)
class LoopMarginRow(Record):
    """One loop broken at its actuator, the others closed: its margins."""

    loop: str
    gain_margin_dB: float | None
    phase_margin_deg: float | None


@dataclass(frozen=True)
class DiskMarginRow(Record):
    """The symmetric multi-loop disk margin at one speed."""

    speed_rpm: float
    alpha: float | None
    gain_margin_dB: float | None
    phase_margin_deg: float | None


@dataclass(frozen=True)
class DiskMargins(Record):
    """The disk margin at the design speed and at the worst speed."""

    design_speed: DiskMarginRow
    worst_speed: DiskMarginRow


@dataclass(frozen=True)
class LawRow(Record):
    """One law of the comparison."""

    law: str
    description: str
    peak_Fx_out_N: float
    Fx_out_at_critical_N: float
    max_Va_V: float
    min_damping_ratio: float
    worst_speed_rpm: float
    stable_over_speed_range: bool
    gain_margin_dB: float | None
    phase_margin_deg: float | None
    loop_margins: tuple[LoopMarginRow, ...]
    disk_margin: DiskMargins
    sensor_noise_rms_N: dict[str, float] | None

    @classmethod
    def of(cls, r: LawResult) -> LawRow:
        disk = DiskMargins(*(DiskMarginRow(float(to_rpm(d.speed)), _num(d.alpha),
                                           _num(d.gain_margin_dB), _num(d.phase_margin_deg))
                             for d in (r.disk_design, r.disk_worst)))
        return cls(r.name, r.description, r.peak_Fx_out_N, r.Fx_out_at_critical_N, r.max_Va_V,
                   r.min_damping_ratio, float(to_rpm(r.worst_speed)),
                   r.stable_over_speed_range, _num(r.gain_margin_dB), _num(r.phase_margin_deg),
                   tuple(LoopMarginRow(m.loop, _num(m.gain_margin_dB), _num(m.phase_margin_deg))
                         for m in r.margins), disk, r.noise_rms_N)


@dataclass(frozen=True)
class SkippedLaw(Record):
    """A law the comparison could not run, and why."""

    law: str
    reason: str


def _fmt(x: float | None, spec: str) -> str:
    return "inf" if x is None else format(x, spec)


_MARGIN_WORDS = (
    "Margins: per loop, the loop broken at its actuator with the others "
    "closed, at the design speed (the smallest over the loops; inf: no "
    "crossover). Disk margin: the symmetric multi-loop disk margin alpha "
    "(Seiler, Packard & Gahinet 2020; a guaranteed lower bound) at the design "
    "speed and at the speed of the lowest damping ratio.")


@dataclass(frozen=True)
class LawsSummary(Record):
    """``summary.json["control_laws"]``: the laws side by side."""

    design_speed_rpm: float
    critical_speed_rpm: float
    speed_range_rpm: tuple[float, ...]
    n_speeds: int
    imbalance: str
    uncontrolled_peak_Fx_out_N: float
    uncontrolled_Fx_out_at_critical_N: float
    passive_peak_Fx_out_N: float | None
    laws: tuple[LawRow, ...]
    skipped: tuple[SkippedLaw, ...]

    @classmethod
    def of(cls, cmp: LawComparison) -> LawsSummary:
        return cls(
            float(to_rpm(cmp.design_speed)), float(to_rpm(cmp.critical_speed)),
            (float(to_rpm(cmp.speeds[0])), float(to_rpm(cmp.speeds[-1]))),
            int(cmp.speeds.size), cmp.imbalance,
            max(float(cmp.uncontrolled_Fx_out_N.max()), cmp.uncontrolled_at_critical_N),
            cmp.uncontrolled_at_critical_N,
            None if cmp.passive_Fx_out_N is None else float(cmp.passive_Fx_out_N.max()),
            tuple(map(LawRow.of, cmp.laws)),
            tuple(SkippedLaw(n, why) for n, why in cmp.skipped))

    def markdown(self) -> list[str]:
        """The ``## Control laws compared`` section of ``summary.md``."""
        lo, hi = self.speed_range_rpm
        lines = [
            "## Control laws compared", "",
            f"Every law designed at {self.design_speed_rpm:.1f} rpm on the study's Ritz basis "
            f"and checked at {self.n_speeds} speeds from {lo:.0f} to {hi:.0f} rpm; steady "
            f"response to the {self.imbalance} imbalance (critical speed "
            f"{self.critical_speed_rpm:.1f} rpm). Fx_out uncontrolled (layers, open loop): "
            f"{self.uncontrolled_Fx_out_at_critical_N:.4g} N at the critical speed, peak "
            f"{self.uncontrolled_peak_Fx_out_N:.4g} N"
            + ("" if self.passive_peak_Fx_out_N is None
               else f"; passive platform (no layers): peak {self.passive_peak_Fx_out_N:.4g} N "
                    "over the sweep speeds") + ".", "",
            "| law | peak Fx_out [N] | Fx_out at critical [N] | max Va [V] | min damping | "
            "worst speed [rpm] | stable | GM [dB] | PM [deg] | disk margin (design / worst) |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in self.laws:
            dm = r.disk_margin
            lines.append(
                f"| {md_text(r.law)} | {r.peak_Fx_out_N:.4g} | {r.Fx_out_at_critical_N:.4g} | "
                f"{r.max_Va_V:.3g} | {r.min_damping_ratio:.3g} | "
                f"{r.worst_speed_rpm:.0f} | {'yes' if r.stable_over_speed_range else 'NO'} | "
                f"{_fmt(r.gain_margin_dB, '.3g')} | {_fmt(r.phase_margin_deg, '.3g')} | "
                f"{_fmt(dm.design_speed.alpha, '.3g')} / {_fmt(dm.worst_speed.alpha, '.3g')} |")
        lines += ["", _MARGIN_WORDS, ""]
        for r in self.laws:
            lines.append(f"- **{md_text(r.law)}**: {r.description}")
            if r.sensor_noise_rms_N:
                rms = ", ".join(f"{k} {v:.3g} N" for k, v in r.sensor_noise_rms_N.items())
                lines.append(f"  RMS force at O from the assumed sensor noise alone: {rms}.")
        lines += [f"- **{md_text(sk.law)}**: {sk.reason}" for sk in self.skipped]
        return lines + [""]
