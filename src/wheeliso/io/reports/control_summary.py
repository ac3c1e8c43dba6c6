"""Summary of the active-control study: a record and its Markdown section.

:meth:`ControlSummary.of` turns an :class:`~wheeliso.control.results.ActiveControlResult`
into a record of plain types (complex numbers as ``{"real": .., "imag": ..}``; units in the
keys: ``_rpm``, ``_hz``, ``_N``, ``_N_m``, ``_V``, ``_s``); :meth:`ControlSummary.markdown`
renders it (so it works on a re-loaded ``summary.json`` too). Only the design's own
numbers: a reproduced paper's values (Table 4 of Zhou & Li 2012, ...) are in
:mod:`wheeliso.papers`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.analysis.modal import mode_type_name
from wheeliso.io.reports.record import Record
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS, output_channel
from wheeliso.units import to_rpm
from wheeliso.user_text import md_text

if TYPE_CHECKING:  # the control path's types; imported only when it runs
    from wheeliso.control.study.results import ActiveControlResult

__all__ = ["ControlSummary"]

#: The forces at O (the impulse responses report their peaks, Figs. 14-15).
_FORCES = tuple(c.name for c in TRANSMITTED_OUTPUTS if c.quantity == "force")


@dataclass(frozen=True)
class Complex(Record):
    """A complex number."""

    real: float
    imag: float

    @classmethod
    def of(cls, z: complex) -> Complex:
        return cls(float(z.real), float(z.imag))

    def text(self, digits: int = 4) -> str:
        sign = "+" if self.imag >= 0 else "-"
        return f"{self.real:.{digits}f} {sign} {abs(self.imag):.{digits}f}i"


def _amplitudes(values: dict[str, float], va_names: list[str]) -> dict[str, float]:
    out = {c.key: float(values[c.name]) for c in TRANSMITTED_OUTPUTS}
    out["Va_max_V"] = float(max(values[v] for v in va_names))
    out["Vs_max_V"] = float(max(values["Vs" + v[2:]] for v in va_names))
    return out


@dataclass(frozen=True)
class DampingRow(Record):
    """One mode's eigenvalue [Hz] and damping ratio before and after control."""

    mode: str
    type: str
    eigenvalue_before_hz: Complex
    eigenvalue_after_hz: Complex
    damping_ratio_before: float
    damping_ratio_after: float


@dataclass(frozen=True)
class Controllability(Record):
    """The rank test of the first six modes (Eq. 32)."""

    rank: int
    size: int
    uncontrollable: tuple[str, ...]
    summary: str


@dataclass(frozen=True)
class SteadyAmplitudes(Record):
    """Steady amplitudes at O and the largest voltages (keys with units), without and
    with control, under one imbalance."""

    without_control: dict[str, float]
    with_control: dict[str, float]
    Fx_out_ratio: float


@dataclass(frozen=True)
class ImpulsePeaks(Record):
    """The peak forces at O of one impulse response, without and with control."""

    description: str
    without_control: dict[str, float]
    with_control: dict[str, float]


@dataclass(frozen=True)
class GainStudy(Record):
    """Fx_out and the largest actuator voltage against the gain."""

    gains: tuple[float, ...]
    Fx_out_N: tuple[float, ...]
    Va_max_V: tuple[float, ...]


@dataclass(frozen=True)
class ControlModel(Record):
    """The sizes of the models the study ran on."""

    full_dofs: int
    basis_dofs: int
    n_modes: int
    state_space_states: int


def _peaks(r: dict[str, np.ndarray]) -> dict[str, float]:
    return {f"peak_{output_channel(f).key}": float(np.abs(r[f]).max()) for f in _FORCES}


@dataclass(frozen=True)
class ControlSummary(Record):
    """``summary.json["active_control"]``: the study's settings and results."""

    evaluation_speed_rpm: float
    evaluation_speed_is_critical: bool
    gain: float  # the law that ran (settings.gain by default)
    law: str
    Rf_ohm: float
    material: str
    loops: str
    loop_names: tuple[str, ...]
    segments: tuple[int, ...]
    critical_speed_without_piezo_rpm: float
    critical_speed_with_piezo_rpm: float
    damping_table: tuple[DampingRow, ...]
    controllability: Controllability
    steady_amplitudes: dict[str, SteadyAmplitudes]
    axial_frequency_hz: float
    impulses: dict[str, ImpulsePeaks]
    gain_study: GainStudy
    model: ControlModel
    timings_s: dict[str, float]

    @classmethod
    def of(cls, result: ActiveControlResult) -> ControlSummary:
        s, rep, gs = result.settings, result.controllability, result.gain_study
        va = [f"Va_{m}" for m in result.loop_names]
        return cls(
            float(to_rpm(result.speed)), s.speed is None, float(result.law.gain),
            result.law.describe(), float(s.Rf), s.piezo_material.name, s.loops,
            tuple(result.loop_names), tuple(s.segments),
            float(to_rpm(result.critical_passive.speed)),
            float(to_rpm(result.critical_piezo.speed)),
            tuple(DampingRow(row.label, mode_type_name(row.mode_type),
                             Complex.of(row.eigenvalue_before_hz),
                             Complex.of(row.eigenvalue_after_hz), float(row.damping_before),
                             float(row.damping_after)) for row in result.damping),
            Controllability(int(rep.rank), int(rep.n_states), tuple(rep.uncontrollable_modes),
                            rep.summary()),
            {f"{case}_imbalance": SteadyAmplitudes(
                _amplitudes(amp.open_loop, va), _amplitudes(amp.closed_loop, va),
                float(amp.ratio("Fx_out"))) for case, amp in result.steady.items()},
            float(result.axial_frequency_hz),
            {key: ImpulsePeaks(r.description, _peaks(r.open_loop), _peaks(r.closed_loop))
             for key in ("impulse_x", "impulse_z") for r in (result.responses[key],)},
            GainStudy(tuple(float(g) for g in gs.gains), tuple(float(v) for v in gs.Fx_out),
                      tuple(float(v) for v in gs.max_actuator_voltage)),
            ControlModel(int(result.platform.system.n_dofs), int(result.modal_system.n_dofs),
                         int(s.n_modes), int(result.closed_loop.A.shape[0])),
            {k: float(v) for k, v in result.timings.items()})

    def markdown(self) -> list[str]:
        """The ``## Active control`` section of ``summary.md``."""
        from wheeliso.control.piezo.layers import VERTICAL_SEGMENTS

        w = self.evaluation_speed_rpm
        where = ("the critical speed with the piezo layers" if self.evaluation_speed_is_critical
                 else "the chosen speed")
        beams = ("vertical beam segments" if self.segments == VERTICAL_SEGMENTS
                 else "beam segments " + ", ".join(str(k) for k in self.segments))
        lines = [
            "## Active control", "",
            f"Piezo sensor/actuator layers on the {beams}, {len(self.loop_names)} "
            f"feedback loop(s) ({self.loops}), material {md_text(self.material)}, "
            f"Rf = {self.Rf_ohm:.3g} Ohm, {self.law}; evaluated at {w:.1f} rpm ({where}).", "",
            f"Critical speed (forward whirl, imbalance-excited) without / with the piezo "
            f"layers: {self.critical_speed_without_piezo_rpm:.1f} / "
            f"{self.critical_speed_with_piezo_rpm:.1f} rpm.", "",
            f"Eigenvalues `s/2pi + i wd/2pi` [Hz] and damping ratios before / after control "
            f"at {w:.1f} rpm.", "",
            "| mode | type | eigenvalue before | eigenvalue after | z before | z after |",
            "|---|---|---|---|---|---|",
            *(f"| {r.mode} | {r.type} | {r.eigenvalue_before_hz.text()} | "
              f"{r.eigenvalue_after_hz.text()} | {r.damping_ratio_before:.5f} | "
              f"{r.damping_ratio_after:.5f} |" for r in self.damping_table)]
        c = self.controllability
        bad = ", ".join(c.uncontrollable) if c.uncontrollable else "none"
        lines += ["", f"Controllability of the first six modes (Eq. 32): rank {c.rank} of "
                  f"{c.size}; uncontrollable: {bad}.", ""]
        return lines + self._steady() + self._gains()

    def _steady(self) -> list[str]:
        lines = [f"Steady amplitudes at {self.evaluation_speed_rpm:.1f} rpm without / with "
                 "control:", "",
                 "| disturbance | Fx_out [N] | Fy_out [N] | Mx_out [N m] | My_out [N m] "
                 "| max actuator voltage [V] | Fx_out ratio |",
                 "|---|---|---|---|---|---|---|"]
        for case, amp in self.steady_amplitudes.items():
            a, b = amp.without_control, amp.with_control
            lines.append(
                f"| {case.replace('_', ' ')} | {a['Fx_out_N']:.4g} / {b['Fx_out_N']:.4g} | "
                f"{a['Fy_out_N']:.4g} / {b['Fy_out_N']:.4g} | {a['Mx_out_N_m']:.4g} / "
                f"{b['Mx_out_N_m']:.4g} | {a['My_out_N_m']:.4g} / {b['My_out_N_m']:.4g} | "
                f"{b['Va_max_V']:.3g} | {amp.Fx_out_ratio:.3f} |")
        return lines

    def _gains(self) -> list[str]:
        g, fx, v = self.gain_study.gains, self.gain_study.Fx_out_N, self.gain_study.Va_max_V
        picks = ([i for i, gi in enumerate(g) if gi in (0.0, 100.0, 200.0, 500.0)]
                 or [0, len(g) - 1])
        return ["", "Gain study (static imbalance): " + ", ".join(
            f"Gc = {g[i]:g}: Fx_out {fx[i]:.3g} N, Va {v[i]:.3g} V" for i in picks) + ".", ""]
