"""The wheel on the spacecraft in ``summary.json`` and ``summary.md``: the coupled modes,
the payload's motion, the line of sight and the pointing budget's verdicts.

Formats a :class:`~wheeliso.pipeline.coupled.CoupledAnalysis` computed by the pipeline
(nothing is computed here but maxima and unit conversions of its numbers).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.io.reports.modes_summary import num, rpm
from wheeliso.io.reports.record import Record, key
from wheeliso.user_text import md_text

if TYPE_CHECKING:
    from wheeliso.pipeline.coupled import CoupledAnalysis

__all__ = ["DISTRIBUTED_SOURCES", "ONE_WHEEL_SOURCES", "SOURCES", "CriticalRow", "LosRow",
           "PayloadPeak", "PointingSummary", "RequirementRow"]

#: The part of the sources sentence every design shares: the random part and the verdict.
_JUDGED = ("a broadband PSD, when given, is the random part at its speed, taken at every "
           "speed; a requirement is judged at its worst working speed (n_sigma sigma + the "
           "lines' worst case, docs/pointing.md)")
#: How the sources are combined (the report states it).
SOURCES = ("each wheel at its speed ratio r times the sweep's speed W, its harmonic h "
           "exciting at |h r| W; each wheel's deterministic harmonics "
           "(the combined imbalance, a harmonic table) superposed as phasors at each "
           "working speed, several wheels' added in phase (the worst case) and their "
           "broadband loads uncorrelated; " + _JUDGED)
#: :data:`SOURCES` for one wheel (it spins at the sweep's speed).
ONE_WHEEL_SOURCES = ("the wheel's deterministic harmonics (the combined imbalance, a "
                     "harmonic table) superposed as phasors at each working speed; "
                     + _JUDGED)
#: The speed-distributed source model (the report states it beside :data:`SOURCES`).
DISTRIBUTED_SOURCES = (
    "with [spectrum], a second source model: each wheel's harmonics averaged over the "
    "speed distribution (wheel i's scaled by its speed ratio r_i), the wheels uncorrelated "
    "(their PSDs add), plus the broadband PSD: a random LOS with no lines, judged as "
    "n_sigma sigma (the ensemble over the life's speeds); both models' verdicts count")
#: Lowest coupled modes at rest listed (above the rigid-body modes).
N_MODES_SHOWN = 12
#: Below this a coupled mode is a rigid-body mode of a free structure [Hz].
RIGID_HZ = 1e-3
#: Most coupled critical speeds summary.md lists (summary.json has every one).
N_CRITICAL_SHOWN = 40


@dataclass(frozen=True)
class PayloadPeak(Record):
    """One payload node: the largest amplitude of its translations and of its rotations
    over the working range (the combined imbalance; several wheels' summed in phase),
    and the speed."""

    node: str
    translation_um: float | None
    translation_speed_rpm: float | None
    rotation_urad: float | None
    rotation_speed_rpm: float | None


@dataclass(frozen=True)
class LosRow(Record):
    """One line of sight: the lines' worst peak over the working speeds and its speed,
    the lines' RMS averaged over the speeds, the random part's RMS (if any)."""

    los: str
    worst_peak_urad: float | None
    worst_speed_rpm: float | None
    speed_averaged_rms_urad: float | None
    broadband_rms_urad: float | None
    speed_distributed_rms_urad: float | None = key(omit=True)


@dataclass(frozen=True)
class RequirementRow(Record):
    """One requirement on one line of sight, µrad."""

    requirement: str
    los: str
    confidence: float | None
    interpretation: str
    sigma_urad: float | None
    deterministic_urad: float | None
    value_urad: float | None
    limit_urad: float | None
    margin_urad: float | None
    margin_percent: float | None
    worst_speed_rpm: float | None
    verdict: str


@dataclass(frozen=True)
class CriticalRow(Record):
    """One critical speed of the coupled system: the sweep's speed, the frequency, the
    wheels and orders whose line crosses there (``w2 h1``: wheel 2's harmonic 1 of its
    own speed), the branch's type, whether the sweep's speed is in the working range,
    whether it was refined (else a grid interpolation)."""

    speed_rpm: float | None
    frequency_hz: float | None
    lines: tuple[str, ...]
    mode_type: str
    in_working_range: bool
    refined: bool


@dataclass(frozen=True)
class PointingSummary(Record):
    """``summary.json["on_structure"]``."""

    structure: str
    interface_nodes: tuple[str, ...]
    n_dofs: int
    n_structure_modes: int
    elastic_modes_at_rest_hz: tuple[float | None, ...]
    payload_peaks: tuple[PayloadPeak, ...]
    sources: str
    los: tuple[LosRow, ...] | None = key(omit=True)
    requirements: tuple[RequirementRow, ...] | None = key(omit=True)
    broadband_speed_rpm: float | None = key(omit=True)
    passes_all: bool | None = key(omit=True)
    speed_ratios: tuple[float, ...] | None = key(omit=True)
    critical_speeds: tuple[CriticalRow, ...] | None = key(omit=True)
    distributed_sources: str | None = key(omit=True)
    speed_distribution: tuple[tuple[float, float, float], ...] | None = key(omit=True)
    distributed_requirements: tuple[RequirementRow, ...] | None = key(omit=True)
    eigen_view: str | None = key(omit=True)

    @classmethod
    def of(cls, c: CoupledAnalysis) -> PointingSummary:
        f = c.at_rest.frequencies_hz
        p = c.pointing
        return cls(
            c.mounting.source, tuple(w.at for w in c.mounting.wheels), c.system.n_dofs,
            c.mounting.structure.n_modes,
            tuple(num(x, 6) for x in f[f > RIGID_HZ][:N_MODES_SHOWN]), _payload(c),
            SOURCES if len(c.mounting.wheels) > 1 else ONE_WHEEL_SOURCES,
            None if p is None else _los(c),
            None if p is None else tuple(_requirement(v) for v in p.verdicts.verdicts),
            None if p is None or p.broadband_speed is None else rpm(p.broadband_speed),
            None if p is None else p.verdicts.passes_all and (
                p.distributed_verdicts is None or p.distributed_verdicts.passes_all),
            tuple(float(r) for r in c.speed_ratios), _critical(c),
            *_distributed(c),
            eigen_view=c.eigen_check.describe() if c.eigen_check and c.eigen_check.truncated
            else None)

    def markdown(self) -> list[str]:
        modes = ", ".join(f"{x:.4g}" for x in self.elastic_modes_at_rest_hz if x is not None)
        out = ["## On the spacecraft: line of sight", "",
               f"The isolated wheel on {md_text(self.structure)} at node"
               f"{'s' if len(self.interface_nodes) > 1 else ''} "
               f"{', '.join(f'`{n}`' for n in self.interface_nodes)}: "
               f"{self.n_dofs} dofs ({self.n_structure_modes} structure modes). Lowest "
               f"modes at rest above the rigid-body modes: {modes} Hz.", "",
               *([self.eigen_view, ""] if self.eigen_view else []),
               "| payload node | peak translation [µm] | at [rpm] | peak rotation [µrad] "
               "| at [rpm] |", "|---|---|---|---|---|",
               *(f"| {q.node} | {_f(q.translation_um)} | {_f(q.translation_speed_rpm)} | "
                 f"{_f(q.rotation_urad)} | {_f(q.rotation_speed_rpm)} |"
                 for q in self.payload_peaks), "", *self._critical_markdown()]
        if self.los is None or self.requirements is None:
            return out
        out += [f"Sources: {self.sources}.", "",
                "| LOS | worst peak [µrad] | at [rpm] | speed-averaged RMS [µrad] | "
                "broadband RMS [µrad] |", "|---|---|---|---|---|",
                *(f"| {md_text(r.los)} | {_f(r.worst_peak_urad)} | {_f(r.worst_speed_rpm)} | "
                  f"{_f(r.speed_averaged_rms_urad)} | {_f(r.broadband_rms_urad)} |"
                  for r in self.los), "",
                "| requirement | LOS | value [µrad] | limit [µrad] | margin [µrad] | "
                "worst at [rpm] | verdict |", "|---|---|---|---|---|---|---|",
                *(f"| {r.requirement} ({r.confidence:g}) | {md_text(r.los)} | "
                  f"{_f(r.value_urad)} | {_f(r.limit_urad)} | {_f(r.margin_urad)} | "
                  f"{_f(r.worst_speed_rpm)} | "
                  f"**{r.verdict}** |" for r in self.requirements), "",
                f"Pointing budget: **{'pass' if self.passes_all else 'fail'}** (its "
                "verdicts count in the design's verdict and `--strict`).", "",
                *self._distributed_markdown()]
        return out

    def _distributed_markdown(self) -> list[str]:
        rows = self.distributed_requirements
        if rows is None or self.los is None:
            return []
        bins = ", ".join(f"{a:.0f}-{b:.0f} rpm ({w:.3g})"
                         for a, b, w in self.speed_distribution or ())
        return [f"Speed-distributed sources ({bins}): {self.distributed_sources}.", "",
                "| LOS | speed-distributed harmonics RMS [µrad] |", "|---|---|",
                *(f"| {md_text(r.los)} | {_f(r.speed_distributed_rms_urad)} |"
                  for r in self.los), "",
                "| requirement | LOS | sigma [µrad] | value [µrad] | limit [µrad] | "
                "margin [µrad] | verdict |", "|---|---|---|---|---|---|---|",
                *(f"| {r.requirement} ({r.confidence:g}) | {md_text(r.los)} | "
                  f"{_f(r.sigma_urad)} | {_f(r.value_urad)} | {_f(r.limit_urad)} | "
                  f"{_f(r.margin_urad)} | "
                  f"**{r.verdict}** |" for r in rows), ""]


    def _critical_markdown(self) -> list[str]:
        ratios = self.speed_ratios or ()
        out = []
        if len(ratios) > 1:
            out += ["Each wheel's speed over the sweep's: " + ", ".join(
                f"w{i + 1} {r:g}" for i, r in enumerate(ratios)) + ".", ""]
        rows = self.critical_speeds or ()
        if not rows:
            return [*out, "Critical speeds on the structure: none over the sweep.", ""]
        # those in the working range first, then the others, each by speed
        shown = sorted(rows, key=lambda r: not r.in_working_range)[:N_CRITICAL_SHOWN]
        more = len(rows) - len(shown)
        several = len(ratios) > 1
        line = ("a line `w2 h1` is wheel 2's harmonic 1 at its own speed" if several
                else "a line `h1` is the wheel's harmonic 1")
        return [*out, f"Critical speeds on the structure, in the working range first (the "
                f"sweep's speed; {line}; the type is the first wheel's motion in the "
                "mode, `local` where it hardly moves). They are listed, not judged: the "
                "verdict's critical-speed criterion is the rigid mount's, and which of "
                "these a disturbance excites is not marked:", "",
                "| speed [rpm] | frequency [Hz] | line | type | in working range |",
                "|---|---|---|---|---|",
                *(f"| {_f(r.speed_rpm)}{'' if r.refined else ' (grid)'} | "
                  f"{_f(r.frequency_hz)} | {', '.join(r.lines)} | {r.mode_type} | "
                  f"{'yes' if r.in_working_range else 'no'} |" for r in shown),
                *(["", f"... and {more} more in summary.json."] if more else []), ""]


def _f(x: float | None) -> str:
    return "-" if x is None else f"{x:.4g}"


def _payload(c: CoupledAnalysis) -> tuple[PayloadPeak, ...]:
    first = next(iter(c.responses.values()))
    lo, hi = c.speed_range
    keep = (np.abs(first.speeds) >= lo) & (np.abs(first.speeds) <= hi)
    names = {r.split(":")[-1] for r in c.responses}
    if not keep.any() or "combined" not in names:
        return ()
    w = first.speeds[keep]
    out = []
    for node in c.mounting.structure.output_nodes:
        t = np.max([c.payload_amplitude(f"{node}_{d}")[keep] for d in ("ux", "uy", "uz")],
                   axis=0)
        q = np.max([c.payload_amplitude(f"{node}_{d}")[keep] for d in ("rx", "ry", "rz")],
                   axis=0)
        kt, kq = int(np.argmax(t)), int(np.argmax(q))
        out.append(PayloadPeak(node, num(t[kt] * 1e6, 6), rpm(abs(w[kt])),
                               num(q[kq] * 1e6, 6), rpm(abs(w[kq]))))
    return tuple(out)


def _critical(c: CoupledAnalysis) -> tuple[CriticalRow, ...]:
    lo, hi = c.speed_range
    n = len(c.mounting.wheels)
    return tuple(CriticalRow(
        rpm(abs(x.speed)), num(x.frequency_hz, 6),
        tuple(f"{'' if n == 1 else f'w{w} '}h{h:g}" for w, h in zip(x.wheels, x.orders,
                                                                      strict=True)),
        x.mode_type, bool(lo <= abs(x.speed) <= hi), x.refined) for x in c.critical)


def _los(c: CoupledAnalysis) -> tuple[LosRow, ...]:
    p = c.pointing
    assert p is not None
    peak, speed = p.worst()
    avg = p.speed_averaged_rms()
    bb = p.broadband_rms()
    sd = p.distributed_rms() if p.distributed_verdicts is not None else None
    if p.distributed_verdicts is not None and sd is None:
        sd = np.zeros(len(p.los_names))  # no wheel spins: no harmonic
    return tuple(LosRow(n, num(peak[j] * 1e6, 6), rpm(speed[j]), num(avg[j] * 1e6, 6),
                        None if bb is None else num(bb[j] * 1e6, 6),
                        None if sd is None else num(sd[j] * 1e6, 6))
                 for j, n in enumerate(p.los_names))


def _distributed(c: CoupledAnalysis) -> tuple[str | None,
                                              tuple[tuple[float, float, float], ...] | None,
                                              tuple[RequirementRow, ...] | None]:
    """The speed-distributed model's statement, bins [rpm] with probabilities, verdicts."""
    p = c.pointing
    if p is None or p.distributed_verdicts is None or p.distribution is None:
        return None, None, None
    e, w = p.distribution.edges, p.distribution.probabilities
    bins = tuple((float(rpm(a) or 0.0), float(rpm(b) or 0.0), float(x))
                 for a, b, x in zip(e, e[1:], w, strict=False))
    return (DISTRIBUTED_SOURCES, bins,
            tuple(_requirement(v) for v in p.distributed_verdicts.verdicts))


def _requirement(v: object) -> RequirementRow:
    from wheeliso.analysis.pointing_budget import PointingVerdict

    assert isinstance(v, PointingVerdict)
    return RequirementRow(
        v.label, v.los, num(v.confidence), v.interpretation, num(v.sigma * 1e6, 6),
        num(v.deterministic * 1e6, 6), num(v.value * 1e6, 6), num(v.limit * 1e6, 6),
        num(v.margin * 1e6, 6), num(v.margin_fraction * 100, 4),
        None if v.speed is None else rpm(v.speed), "pass" if v.passes else "fail")
