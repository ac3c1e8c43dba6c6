"""The summary's modes and critical speeds: at rest, at a speed, with and without the
gyroscopic term (formats the pipeline's results; computes nothing)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.modal import ModalResult, mode_type_name
from wheeliso.io.reports.record import Record
from wheeliso.units import to_rpm

__all__ = ["CriticalSpeedRow", "CriticalSpeeds", "Mode", "ModesAtSpeed", "modes",
           "modes_markdown"]


def num(x: float | None, digits: int = 10) -> float | None:
    """``x`` to ``digits`` significant digits, ``None`` when absent or not finite (JSON
    has no infinity): how every number of ``summary.json`` is written."""
    if x is None or not math.isfinite(float(x)):
        return None
    return float(f"{float(x):.{digits}g}")


def rpm(speed: float) -> float | None:
    """A speed [rad/s] as :func:`num` of its rpm."""
    return num(float(to_rpm(speed)))


@dataclass(frozen=True)
class Mode(Record):
    """One mode of a modal table: number (from 1), damped frequency, type, damping."""

    mode: int
    frequency_hz: float | None
    mode_type: str
    damping_ratio: float | None


def modes(res: ModalResult) -> tuple[Mode, ...]:
    """The modes of ``res`` as rows."""
    return tuple(Mode(i + 1, num(f), t, num(z)) for i, (f, t, z) in enumerate(
        zip(res.frequencies_hz, res.types, res.damping_ratios, strict=True)))


def modes_markdown(rows: tuple[Mode, ...]) -> list[str]:
    """The Markdown table of a modal table."""
    lines = ["| mode | frequency [Hz] | type | damping ratio |", "|---|---|---|---|"]
    for m in rows:
        lines.append(f"| {m.mode} | {m.frequency_hz:.3f} | {mode_type_name(m.mode_type)} | "
                     f"{m.damping_ratio:.5f} |")
    return lines


@dataclass(frozen=True)
class ModesAtSpeed(Record):
    """``modes_at_speed``: the passive model's modes at ``[analysis] speed_rpm``."""

    speed_rpm: float | None
    modes: tuple[Mode, ...]

    @classmethod
    def of(cls, res: ModalResult) -> ModesAtSpeed:
        return cls(rpm(res.speed), modes(res))

    def markdown(self) -> list[str]:
        return ["", f"## Modes at {self.speed_rpm:g} rpm (passive model)", "",
                *modes_markdown(self.modes)]


@dataclass(frozen=True)
class CriticalSpeedRow(Record):
    """One crossing of a branch with a line omega = k Omega."""

    speed_rpm: float | None
    frequency_hz: float | None
    mode_type: str
    order: float | None
    excited_by_imbalance: bool
    excited_by: tuple[str, ...]
    refined_by_root_finding: bool

    @classmethod
    def of(cls, c: CriticalSpeed) -> CriticalSpeedRow:
        return cls(rpm(c.speed), num(c.frequency_hz), c.mode_type, num(c.order),
                   c.excited_by_imbalance, tuple(c.excitations), c.refined)


_TITLES = (("with_gyroscopic", "With gyroscopic coupling"),
           ("without_gyroscopic", "Without gyroscopic coupling (G = 0)"))


@dataclass(frozen=True)
class CriticalSpeeds(Record):
    """``critical_speeds``: every crossing, with and without the gyroscopic term."""

    with_gyroscopic: tuple[CriticalSpeedRow, ...]
    without_gyroscopic: tuple[CriticalSpeedRow, ...]

    @classmethod
    def of(cls, critical: list[CriticalSpeed],
           no_gyro: list[CriticalSpeed]) -> CriticalSpeeds:
        return cls(tuple(map(CriticalSpeedRow.of, critical)),
                   tuple(map(CriticalSpeedRow.of, no_gyro)))

    def markdown(self) -> list[str]:
        lines = ["", "## Critical speeds (crossings with omega = k Omega)", "",
                 "k: the order of the line, whole or fractional (a harmonic h lies on "
                 "k = abs(h)); excited by: the disturbances with a load at that order that "
                 "drives the branch, or no.", ""]
        for name, title in _TITLES:
            lines += [f"**{title}**", "", "| speed [rpm] | frequency [Hz] | branch | k | "
                      "excited by |", "|---|---|---|---|---|"]
            for c in getattr(self, name):
                lines.append(f"| {c.speed_rpm:.1f} | {c.frequency_hz:.3f} | "
                             f"{mode_type_name(c.mode_type)} | {c.order:g} | "
                             f"{', '.join(c.excited_by) or 'no'} |")
            lines.append("")
        return lines
