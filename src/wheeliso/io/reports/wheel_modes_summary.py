"""The summary's section on a two-body wheel's own modes (formats only; docs/wheel.md).

:meth:`WheelModesSummary.of` turns the pipeline's
:class:`~wheeliso.analysis.wheel_modes.WheelModes` and the criteria verdicts into a
record; :meth:`WheelModesSummary.markdown` prints it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.modal import mode_type_name
from wheeliso.analysis.wheel_modes import ModeList, WheelModes
from wheeliso.design.criteria import Criterion
from wheeliso.io.reports.record import Record
from wheeliso.units import to_rpm
from wheeliso.wheel import Bearing

__all__ = ["WheelModesSummary"]

_CRITERIA = ("seventh_above_max_speed", "no_critical_speed_in_range")


def _num(x: float | None) -> float | None:
    if x is None or not math.isfinite(float(x)):
        return None
    return float(f"{float(x):.10g}")


@dataclass(frozen=True)
class WheelMode(Record):
    """One mode: damped frequency, type, damping ratio."""

    frequency_hz: float | None
    mode_type: str
    damping_ratio: float | None


def _modes(m: ModeList) -> tuple[WheelMode, ...]:
    return tuple(WheelMode(_num(f), t, _num(z))
                 for f, t, z in zip(m.frequencies_hz, m.types, m.damping_ratios, strict=True))


@dataclass(frozen=True)
class WheelCritical(Record):
    """A crossing of a branch with omega = k Omega."""

    speed_rpm: float | None
    frequency_hz: float | None
    mode_type: str
    order: float
    excited_by_imbalance: bool
    excitations: tuple[str, ...]

    @classmethod
    def of(cls, c: CriticalSpeed) -> WheelCritical:
        return cls(_num(abs(float(to_rpm(c.speed)))), _num(c.frequency_hz), c.mode_type,
                   c.order, c.excited_by_imbalance, tuple(c.excitations))


@dataclass(frozen=True)
class BearingRow(Record):
    """The bearing between flywheel and wheel base."""

    radial_stiffness_N_per_m: float | None
    axial_stiffness_N_per_m: float | None
    rocking_stiffness_N_m_per_rad: float | None
    radial_damping_N_s_per_m: float | None
    axial_damping_N_s_per_m: float | None
    rocking_damping_N_m_s_per_rad: float | None


@dataclass(frozen=True)
class RigidMount(Record):
    """The wheel's own undamped frequencies on a rigid mount at rest."""

    radial: float | None
    axial: float | None
    rocking: float | None


@dataclass(frozen=True)
class WheelCriterion(Record):
    """The verdict of a criterion that looks at the wheel's own modes."""

    verdict: str
    value: float | None
    margin: float | None
    note: str


def _row(title: str, modes: tuple[WheelMode, ...]) -> str:
    cells = ", ".join(f"{m.frequency_hz:.2f} ({mode_type_name(m.mode_type)})" for m in modes)
    return f"| {title} | {cells or '-'} |"


def _crossings(crit: tuple[WheelCritical, ...]) -> str:
    return ", ".join(f"{c.speed_rpm:.1f} rpm ({mode_type_name(c.mode_type)}, "
                     f"k = {c.order:g})" for c in crit) or "none"


@dataclass(frozen=True)
class WheelModesSummary(Record):
    """``summary.json``'s ``wheel_modes``: the bearing, the wheel's own modes on a rigid
    mount and on the isolator at rest and at the top speed, the critical speeds they
    bring and the verdicts of the criteria that look at them."""

    bearing: BearingRow
    rigid_mount_undamped_hz: RigidMount
    top_speed_rpm: float | None
    rigid_mount_at_rest: tuple[WheelMode, ...]
    rigid_mount_at_top_speed: tuple[WheelMode, ...]
    coupled_at_rest: tuple[WheelMode, ...]
    coupled_at_top_speed: tuple[WheelMode, ...]
    wheel_mode_critical_speeds: tuple[WheelCritical, ...]
    critical_speeds_in_range: tuple[WheelCritical, ...]
    criteria: dict[str, WheelCriterion]

    @classmethod
    def of(cls, wm: WheelModes, bearing: Bearing,
           criteria: list[Criterion]) -> WheelModesSummary:
        b = bearing
        return cls(
            BearingRow(_num(b.radial_stiffness), _num(b.axial_stiffness),
                       _num(b.rocking_stiffness), _num(b.radial_damping),
                       _num(b.axial_damping), _num(b.rocking_damping)),
            RigidMount(*(_num(f) for f in wm.rigid_mount_hz)), _num(float(to_rpm(wm.top_speed))),
            _modes(wm.rigid_mount_at_rest), _modes(wm.rigid_mount_at_top),
            _modes(wm.coupled_at_rest), _modes(wm.coupled_at_top),
            tuple(map(WheelCritical.of, wm.wheel_critical)),
            tuple(map(WheelCritical.of, wm.critical_in_range)),
            {c.key: WheelCriterion(c.verdict, _num(c.value), _num(c.margin), c.note)
             for c in criteria if c.key in _CRITERIA})

    def markdown(self) -> list[str]:
        """The ``## Own modes of the wheel`` section of ``summary.md``."""
        b, rm, top = self.bearing, self.rigid_mount_undamped_hz, self.top_speed_rpm
        lines = [
            "## Own modes of the wheel (two-body wheel)", "",
            f"The flywheel sits on its bearing in the wheel base (docs/wheel.md): k_r = "
            f"{b.radial_stiffness_N_per_m:.6g} N/m, k_a = {b.axial_stiffness_N_per_m:.6g} "
            f"N/m, k_theta = {b.rocking_stiffness_N_m_per_rad:.6g} N m/rad; on a rigid mount "
            f"at rest (undamped) radial {rm.radial:.4g} Hz, axial {rm.axial:.4g} Hz, "
            f"rocking {rm.rocking:.4g} Hz.", "",
            "| case | frequencies [Hz] (damped) |", "|---|---|",
            _row("rigid mount, at rest", self.rigid_mount_at_rest),
            _row(f"rigid mount, {top:g} rpm (gyroscopic split)", self.rigid_mount_at_top_speed),
            _row("on the isolator, at rest", self.coupled_at_rest),
            _row(f"on the isolator, {top:g} rpm", self.coupled_at_top_speed), "",
            f"Crossings of the wheel's own branches with omega = k Omega: "
            f"{_crossings(self.wheel_mode_critical_speeds)}. Excited critical speeds inside "
            f"the working range: {_crossings(self.critical_speeds_in_range)}.", ""]
        for key, c in self.criteria.items():
            note = f" ({c.note})" if c.note else ""
            value = "-" if c.value is None else f"{c.value:.4g}"
            lines.append(f"- `{key}`: **{c.verdict}**, value {value}{note}")
        return lines + [""]
