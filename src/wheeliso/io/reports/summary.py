"""``summary.json`` and ``summary.md``: every reported number, units in keys or beside them.

:class:`Summary` is the report of one analysis as a frozen record of section records
(:mod:`wheeliso.io.reports.record`): :meth:`Summary.of` formats a
:class:`~wheeliso.pipeline.DesignAnalysis` (it computes nothing the pipeline has not),
:meth:`~wheeliso.io.reports.record.Record.to_json` is ``summary.json``,
:meth:`Summary.markdown` is ``summary.md`` (and, through it, the text of ``report.html``),
and :meth:`Summary.from_json` / :meth:`Summary.load` give a written summary back as the
object, or a one-line error.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wheeliso._version import __version__
from wheeliso.io.reports.control_laws_summary import LawsSummary
from wheeliso.io.reports.control_summary import ControlSummary
from wheeliso.io.reports.criteria_summary import CriterionRow, Verdict, fmt, verdict_lines
from wheeliso.io.reports.limits_summary import LimitsSummary, PlacementSummary
from wheeliso.io.reports.modes_summary import (
    CriticalSpeeds,
    Mode,
    ModesAtSpeed,
    modes,
    modes_markdown,
    num,
    rpm,
)
from wheeliso.io.reports.peaks_summary import (
    ROUNDOFF_NOTE,
    ROUNDOFF_RTOL,
    HarmonicPeakTable,
    PeakTable,
    peak_table,
    peaks_markdown,
)
from wheeliso.io.reports.platform_summary import PlatformSummary
from wheeliso.io.reports.pointing_summary import PointingSummary
from wheeliso.io.reports.record import JsonValue, Record, SummaryError, key
from wheeliso.io.reports.reference_summary import DIFFERENCE_ROUNDOFF_NOTE, ReferenceSummary
from wheeliso.io.reports.run_up_summary import RunUpSummary
from wheeliso.io.reports.spectra_summary import SpectraSummary
from wheeliso.io.reports.wheel_modes_summary import WheelModesSummary
from wheeliso.pipeline import DesignAnalysis
from wheeliso.reading import InputKind, label, read_input
from wheeliso.units import to_g_cm, to_g_cm2
from wheeliso.user_text import md_code, md_text

__all__ = ["DIFFERENCE_ROUNDOFF_NOTE", "ROUNDOFF_NOTE", "ROUNDOFF_RTOL", "SUMMARY_FILE",
           "SUMMARY_SCHEMA_VERSION", "Provenance", "Summary", "SummaryError", "peak_table",
           "summary_dict", "summary_markdown", "verdict_lines"]

#: Version of the layout of ``summary.json``. 2: critical speeds have fractional
#: ``order`` values and ``excited_by`` (the disturbances' names);
#: ``harmonic_peaks_in_speed_range`` added. 3: the axial mode types are named
#: ``axial_translation`` and ``axial_rotation`` (were ``axial``, ``torsional``).
SUMMARY_SCHEMA_VERSION = 3

#: ``summary.json`` read back (:meth:`Summary.load`).
SUMMARY_FILE = InputKind(
    "summary file", "JSON", 10_000_000, "MAX_SUMMARY_BYTES",
    "the shipped examples write 10-45 kB; 200x leaves room for a design with large "
    "inline tables in its resolved design")


@dataclass(frozen=True)
class WheelSummary(Record):
    """``wheel``: the wheel's mass properties, imbalances and working range."""

    kind: str
    mass_kg: float | None
    inertia_kg_m2: tuple[float | None, ...]
    spin_inertia_kg_m2: float | None
    inertia_ratio_Ifz_over_Ifx_plus_Ibx: float | None
    static_imbalance_g_cm: float | None
    dynamic_imbalance_g_cm2: float | None
    speed_range_rpm: tuple[float | None, ...]


@dataclass(frozen=True)
class Sweep(Record):
    """``sweep_rpm``: the speeds of the sweeps."""

    start: float | None
    stop: float | None
    n_speeds: int


@dataclass(frozen=True)
class Provenance(Record):
    """``provenance``: versions, command, design-file hash and the design as resolved
    (:func:`wheeliso.io.designfile.provenance.provenance`)."""

    wheeliso_version: str
    python_version: str
    python_implementation: str
    platform: str
    package_versions: dict[str, str | None]
    command: str
    argv: tuple[str, ...]
    design_file: str
    design_file_sha256: str
    design_resolved: dict[str, JsonValue]

    def markdown(self) -> list[str]:
        pkgs = ", ".join(f"{k} {v}" for k, v in self.package_versions.items())
        return [f"Provenance: wheeliso {self.wheeliso_version}, Python {self.python_version}, "
                f"{pkgs}. Command: {md_code(self.command)}. Design file: "
                f"{md_text(self.design_file)} (SHA-256 "
                f"`{self.design_file_sha256[:16]}...`); the design as resolved, every default "
                "filled in, is in `summary.json` under `provenance.design_resolved`.",
                ""]


@dataclass(frozen=True)
class Summary(Record):
    """Everything ``summary.json`` holds, its keys in their order; the sections a design
    does not have are ``None`` (and absent from the file)."""

    wheeliso_version: str = key()
    summary_schema_version: int = key()
    design: str = key()
    model: str = key()
    wheel: WheelSummary = key()
    abs_speed_range_rpm: tuple[float | None, ...] = key()
    sweep_rpm: Sweep = key()
    natural_frequencies_at_rest: tuple[Mode, ...] = key()
    campbell_branches: tuple[str, ...] = key()
    critical_speeds: CriticalSpeeds = key()
    criteria: tuple[CriterionRow, ...] = key()
    criteria_model: str = key()
    verdict: Verdict = key()
    all_criteria_pass: bool = key()
    peak_transmission_in_speed_range: PeakTable = key()
    peak_transmission_over_sweep: PeakTable = key()
    harmonic_peaks_in_speed_range: dict[str, HarmonicPeakTable] = key()
    provenance: Provenance | None = key(omit=True)
    modes_at_speed: ModesAtSpeed | None = key(omit=True)
    wheel_modes: WheelModesSummary | None = key(omit=True)
    run_up: RunUpSummary | None = key(omit=True)
    platform: PlatformSummary | None = key(omit=True)
    active_control: ControlSummary | None = key(omit=True)
    control_laws: LawsSummary | None = key(omit=True)
    actuator_limits: LimitsSummary | None = key(omit=True)
    placement: PlacementSummary | None = key(omit=True)
    reference: ReferenceSummary | None = key(omit=True)
    spectra: SpectraSummary | None = key(omit=True)
    realisation: tuple[str, ...] | None = key(omit=True)
    on_structure: PointingSummary | None = key(omit=True)

    @classmethod
    def of(cls, analysis: DesignAnalysis,
           provenance: Provenance | dict[str, Any] | None = None) -> Summary:
        """The summary of ``analysis``; ``provenance`` (a record, or the dict of
        :func:`wheeliso.io.designfile.provenance.provenance`) is stored as given."""
        d, w, sweep = analysis.design, analysis.design.wheel, analysis.campbell.speeds
        if isinstance(provenance, dict):
            provenance = Provenance.from_json(provenance, "provenance")
        return cls(
            wheeliso_version=__version__, summary_schema_version=SUMMARY_SCHEMA_VERSION,
            design=d.name, model=analysis.system.name,
            wheel=WheelSummary(
                w.kind, num(w.mass), tuple(num(v) for v in w.inertia), num(w.spin_inertia),
                num(w.inertia_ratio), num(to_g_cm(w.static_imbalance)),
                num(to_g_cm2(w.dynamic_imbalance)), tuple(rpm(v) for v in w.speed_range)),
            abs_speed_range_rpm=tuple(rpm(v) for v in analysis.speed_range),
            sweep_rpm=Sweep(rpm(sweep[0]), rpm(sweep[-1]), int(sweep.size)),
            natural_frequencies_at_rest=modes(analysis.at_rest),
            campbell_branches=tuple(analysis.campbell.labels),
            critical_speeds=CriticalSpeeds.of(analysis.critical, analysis.critical_no_gyro),
            criteria=tuple(map(CriterionRow.of, analysis.criteria)),
            criteria_model=analysis.verdict.models[0].model,
            verdict=Verdict.of(analysis.verdict), all_criteria_pass=analysis.verdict.passes,
            peak_transmission_in_speed_range=peak_table(analysis, in_range=True),
            peak_transmission_over_sweep=peak_table(analysis, in_range=False),
            harmonic_peaks_in_speed_range={
                name: HarmonicPeakTable.of(p) for name, p in analysis.harmonic_peaks.items()},
            provenance=provenance,
            modes_at_speed=None if analysis.at_speed is None else ModesAtSpeed.of(
                analysis.at_speed),
            **_sections(analysis))

    @classmethod
    def load(cls, path: str | Path) -> Summary:
        """The summary a ``summary.json`` at ``path`` holds; :class:`SummaryError` (or
        the reading's :class:`~wheeliso.errors.InputError`), one line, when it holds
        anything else."""
        f = read_input(path, SUMMARY_FILE)
        name = label(f.path, SUMMARY_FILE)
        try:
            data = json.loads(f.text, parse_constant=_no_constant)
        except json.JSONDecodeError as e:
            raise SummaryError(f"{name}: not JSON (line {e.lineno}, column {e.colno}: "
                               f"{e.msg})") from None
        except RecursionError:
            raise SummaryError(f"{name}: nested too deep to be a summary") from None
        return cls.from_json(data, name)

    def markdown(self) -> str:
        """``summary.md``."""
        w = self.wheel
        lines = [
            f"# wheeliso analysis: {md_text(self.design)}", "",
            f"Model: {md_text(self.model)}. Wheel: {w.kind}, {w.mass_kg:g} kg, "
            f"Ifz/(Ifx+Ibx) = {w.inertia_ratio_Ifz_over_Ifx_plus_Ibx:.4g}, "
            f"Us = {w.static_imbalance_g_cm:g} g cm, Ud = {w.dynamic_imbalance_g_cm2:g} "
            f"g cm^2. Working speed range {fmt(w.speed_range_rpm, 'g')} rpm "
            f"(|Omega| in {fmt(self.abs_speed_range_rpm, 'g')} rpm). "
            f"Sweeps: {self.sweep_rpm.n_speeds} speeds from {self.sweep_rpm.start:g} "
            f"to {self.sweep_rpm.stop:g} rpm.", "",
            *([] if self.realisation is None else [
                "Campbell diagrams, critical speeds, modes and run-up on the viscoelastic "
                "materials' realisation with internal coordinates: "
                + "; ".join(self.realisation) + ".", ""]),
            *(x for line in verdict_lines(self.verdict)
              for x in (f"**{line[0].upper()}{line[1:]}**", "")),
            *([] if self.provenance is None else self.provenance.markdown()),
            "## Natural frequencies at rest (damped)", "",
            *modes_markdown(self.natural_frequencies_at_rest),
            *([] if self.modes_at_speed is None else self.modes_at_speed.markdown()),
            *self.critical_speeds.markdown(),
            *self.verdict.markdown(),
            *peaks_markdown(self.peak_transmission_in_speed_range,
                            self.peak_transmission_over_sweep),
            *(x for name, p in self.harmonic_peaks_in_speed_range.items()
              for x in p.markdown(name)),
            *(x for section in (self.spectra, self.wheel_modes, self.run_up, self.platform,
                                self.active_control, self.control_laws, self.actuator_limits,
                                self.placement, self.reference, self.on_structure)
              if section is not None for x in section.markdown()),
        ]
        return "\n".join(lines) + "\n"


def _sections(a: DesignAnalysis) -> dict[str, Any]:
    """The sections of what the design has beside the passive analysis."""
    bearing = a.design.wheel.bearing
    return {
        "wheel_modes": None if a.wheel_modes is None or bearing is None else
        WheelModesSummary.of(a.wheel_modes, bearing, a.criteria),
        "run_up": None if a.run_up is None else RunUpSummary.of(a.run_up),
        "platform": None if a.platform is None else PlatformSummary.of(a),
        "active_control": None if a.control is None else ControlSummary.of(a.control),
        "control_laws": None if a.control_laws is None else LawsSummary.of(a.control_laws),
        "actuator_limits": None if a.actuator_limits is None else LimitsSummary.of(
            a.actuator_limits),
        "placement": None if a.placement is None else PlacementSummary.of(a.placement),
        "reference": None if a.reference is None else ReferenceSummary.of(a.reference),
        "spectra": None if a.spectra is None else SpectraSummary.of(a.spectra),
        "realisation": None if a.realisation is None else a.realisation.lines(),
        "on_structure": None if a.coupled is None else PointingSummary.of(a.coupled),
    }


def _no_constant(word: str) -> None:
    raise SummaryError(f"summary file: {word} is not a number JSON allows")


def summary_dict(analysis: DesignAnalysis,
                 provenance: dict[str, Any] | None = None) -> dict[str, JsonValue]:
    """``summary.json`` of ``analysis``: ``Summary.of(analysis, provenance).to_json()``."""
    return Summary.of(analysis, provenance).to_json()


def summary_markdown(summary: Summary | dict[str, Any]) -> str:
    """``summary.md`` of a :class:`Summary` (or of what ``summary.json`` holds)."""
    if not isinstance(summary, Summary):
        summary = Summary.from_json(summary)
    return summary.markdown()
