"""``compare.json`` and ``compare.md``: designs side by side, units in keys or beside them.

:class:`CompareSummary` is the report of a :class:`~wheeliso.pipeline.compare.Comparison`
as a frozen record (:mod:`wheeliso.io.reports.record`): :meth:`CompareSummary.of` formats
it (numbers to 10 significant digits, as ``summary.json``; nothing computed),
:meth:`~wheeliso.io.reports.record.Record.to_json` is ``compare.json``,
:meth:`CompareSummary.from_json` gives it back, :meth:`CompareSummary.markdown` is
``compare.md`` (and the text of ``compare.html``).
"""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso._version import __version__
from wheeliso.analysis.modal import mode_type_name
from wheeliso.io.reports.modes_summary import num, rpm
from wheeliso.io.reports.record import Record, key
from wheeliso.pipeline.compare import Comparison, DesignColumn
from wheeliso.user_text import md_text

__all__ = ["COMPARE_SCHEMA_VERSION", "DEFINITIONS", "CompareSummary", "DesignSummary"]

#: Version of the layout of ``compare.json``.
COMPARE_SCHEMA_VERSION = 1

#: What each quantity of the comparison is (``compare.json`` ``definitions``, compare.md).
DEFINITIONS: dict[str, str] = {
    "isolator_mass_kg": "mass of the isolator's beams or struts from its mesh; null for a "
    "design given by its support at S alone (a massless support)",
    "natural_frequencies_at_rest": "the first six damped natural frequencies at rest of "
    "the model analysed, with their mode types",
    "critical_speeds": "crossings of a Campbell branch (with the gyroscopic term) with an "
    "order line omega = k |Omega|; excited_by names the design's disturbances that drive "
    "it; in_working_range: |Omega| within the design's own working range",
    "peak_force_N": "largest in-plane force resultant at O, F_radial_out (peak bound over "
    "the harmonics), over the design's working range, for the compared disturbance",
    "peak_moment_N_m": "largest in-plane moment resultant at O, M_radial_out, likewise",
    "force_vs_hard_mount_dB": "20 log10(F_O / F_hard) at each response speed: F_O the "
    "in-plane force resultant at O on the isolator, F_hard that of the same load with the "
    "wheel bolted at O to a rigid base (the disturbance force itself); negative where the "
    "isolator attenuates; worst = largest, best = smallest over the working range; for a "
    "disturbance of several harmonics, F_O and F_hard are each the peak bound, the sum "
    "over the harmonics of their amplitudes",
    "speed_averaged_rms": "RMS of the in-plane force and moment at O, sqrt(MS_x + MS_y), "
    "for the wheel speed distributed as the design's [spectrum] says (default: uniform "
    "over its working range), on the isolator and hard-mounted, and 20 log10 of their "
    "ratio",
    "criteria": "every design criterion on every model the design's verdict evaluated, "
    "with value, limit, margin (positive when met) and verdict; counted: the verdict "
    "counts the model (criteria.apply_to)",
}


@dataclass(frozen=True)
class Frequency(Record):
    """One natural frequency at rest [Hz] and its mode type."""

    mode: int
    frequency_hz: float | None
    mode_type: str


@dataclass(frozen=True)
class Crossing(Record):
    """One critical speed [rpm] of a design."""

    speed_rpm: float | None
    frequency_hz: float | None
    mode_type: str
    order: float
    excited_by: tuple[str, ...]
    in_working_range: bool


@dataclass(frozen=True)
class Peak(Record):
    """A peak amplitude and the speed it occurs at [rpm]."""

    amplitude: float | None
    at_speed_rpm: float | None


@dataclass(frozen=True)
class HardMount(Record):
    """``force_vs_hard_mount_dB`` over the working range."""

    worst: float | None
    best: float | None


@dataclass(frozen=True)
class Rms(Record):
    """``speed_averaged_rms``."""

    force_N: float | None
    force_hard_mount_N: float | None
    force_dB: float | None
    moment_N_m: float | None
    moment_hard_mount_N_m: float | None
    moment_dB: float | None


@dataclass(frozen=True)
class Margin(Record):
    """One criterion on one model."""

    model: str
    counted: bool
    key: str
    description: str
    threshold: tuple[float | None, ...]
    value: float | None
    margin: float | None
    unit: str
    verdict: str


@dataclass(frozen=True)
class DesignSummary(Record):
    """One design's column of ``compare.json``."""

    name: str
    design: str
    source: str
    model: str
    isolator_mass_kg: float | None
    speed_range_rpm: tuple[float | None, ...]
    natural_frequencies_at_rest: tuple[Frequency, ...]
    critical_speeds: tuple[Crossing, ...]
    peak_force_N: Peak
    peak_moment_N_m: Peak
    force_vs_hard_mount_dB: HardMount
    speed_averaged_rms: Rms
    criteria: tuple[Margin, ...]
    all_criteria_pass: bool

    @classmethod
    def of(cls, c: DesignColumn) -> DesignSummary:
        return cls(
            name=c.name, design=c.design_name, source=c.source, model=c.model,
            isolator_mass_kg=num(c.isolator_mass),
            speed_range_rpm=tuple(rpm(w) for w in c.speed_range),
            natural_frequencies_at_rest=tuple(
                Frequency(i + 1, num(f), t) for i, (f, t) in enumerate(
                    zip(c.frequencies_hz, c.mode_types, strict=True))),
            critical_speeds=tuple(Crossing(rpm(x.speed), num(x.frequency_hz), x.mode_type,
                                           x.order, x.excited_by, x.in_range)
                                  for x in c.critical),
            peak_force_N=Peak(num(c.peak_force), rpm(c.peak_force_speed)),
            peak_moment_N_m=Peak(num(c.peak_moment), rpm(c.peak_moment_speed)),
            force_vs_hard_mount_dB=HardMount(num(c.worst_db), num(c.best_db)),
            speed_averaged_rms=Rms(num(c.rms_force), num(c.rms_force_hard),
                                   num(c.rms_force_db), num(c.rms_moment),
                                   num(c.rms_moment_hard), num(c.rms_moment_db)),
            criteria=tuple(Margin(m.model, m.counted, m.key, m.description,
                                  tuple(num(t) for t in m.threshold), num(m.value),
                                  num(m.margin), m.unit, m.verdict) for m in c.criteria),
            all_criteria_pass=c.passes)


@dataclass(frozen=True)
class CompareSummary(Record):
    """Everything ``compare.json`` holds."""

    wheeliso_version: str = key()
    compare_schema_version: int = key()
    disturbance: str = key()
    union_speed_range_rpm: tuple[float | None, ...] = key()
    definitions: dict[str, str] = key()
    designs: tuple[DesignSummary, ...] = key()
    all_designs_pass: bool = key()

    @classmethod
    def of(cls, comparison: Comparison) -> CompareSummary:
        return cls(__version__, COMPARE_SCHEMA_VERSION, comparison.disturbance,
                   tuple(rpm(w) for w in comparison.union_range), dict(DEFINITIONS),
                   tuple(map(DesignSummary.of, comparison.columns)), comparison.passes)

    def markdown(self) -> str:
        """``compare.md``."""
        names = [d.name for d in self.designs]
        verdict = ("Every design passes every criterion its verdict counts."
                   if self.all_designs_pass else
                   "At least one design fails a criterion (section Criteria margins).")
        lines = [f"# wheeliso comparison: {len(names)} design{'s' * (len(names) != 1)}", "",
                 f"Compared response: the {self.disturbance!r} disturbance of each design. "
                 "Each design is analysed as `wheeliso analyze` analyses it, over its own "
                 "working speed range; the figures overlay the designs over their sweeps, "
                 "each working range marked (together "
                 f"{_range(self.union_speed_range_rpm)} rpm). {verdict}", "",
                 "## Designs", "", "| design | file | model | working range [rpm] |",
                 "|---|---|---|---|"]
        lines += [f"| {_cell(d.name)}"
                  + ("" if d.name == d.design else f" (named '{_cell(d.design)}' in its file)")
                  + f" | {_cell(d.source)} | {_cell(d.model)} | {_range(d.speed_range_rpm)} |"
                  for d in self.designs]
        lines += ["", "## Side by side", "",
                  "| quantity | " + " | ".join(map(_cell, names)) + " |",
                  "|---|" + "---|" * len(names)]
        lines += [f"| {label} | " + " | ".join(cells) + " |" for label, cells in _rows(self)]
        lines += ["", "## Criteria margins", ""]
        for d in self.designs:
            lines += _criteria_markdown(d)
        lines += ["## Definitions", ""]
        lines += [f"- `{k}`: {v}." for k, v in self.definitions.items()]
        return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    """Text in a Markdown table cell, shown as written (:func:`md_text`, ``|`` escaped)."""
    return md_text(text)


def _f(x: float | None, spec: str = ".4g") -> str:
    return "-" if x is None else format(x, spec)


def _range(r: tuple[float | None, ...]) -> str:
    return f"{_f(r[0], 'g')} to {_f(r[1], 'g')}"


def _speeds(d: DesignSummary, inside: bool) -> str:
    xs = [x for x in d.critical_speeds if x.excited_by and x.in_working_range == inside]
    return ", ".join(f"{_f(x.speed_rpm, '.1f')} ({mode_type_name(x.mode_type)}"
                     + (f", k={x.order:g}" if x.order != 1 else "") + ")"
                     for x in xs) or "none"


def _rows(s: CompareSummary) -> list[tuple[str, list[str]]]:
    ds = s.designs
    rows: list[tuple[str, list[str]]] = [
        ("isolator mass [kg]", [_f(d.isolator_mass_kg) if d.isolator_mass_kg is not None
                                else "not modelled" for d in ds]),
        ("working speed range [rpm]", [_range(d.speed_range_rpm) for d in ds])]
    for i in range(max(len(d.natural_frequencies_at_rest) for d in ds)):
        rows.append((f"f{i + 1} at rest [Hz]", [
            f"{_f(d.natural_frequencies_at_rest[i].frequency_hz, '.3f')} "
            f"({mode_type_name(d.natural_frequencies_at_rest[i].mode_type)})"
            if i < len(d.natural_frequencies_at_rest) else "-" for d in ds]))
    rows += [
        ("excited critical speeds in the working range [rpm]", [_speeds(d, True) for d in ds]),
        ("excited critical speeds outside it [rpm]", [_speeds(d, False) for d in ds]),
        ("crossings no disturbance excites", [
            str(sum(not x.excited_by for x in d.critical_speeds)) for d in ds]),
        ("peak force at O in the range [N] (at rpm)", [
            f"{_f(d.peak_force_N.amplitude)} ({_f(d.peak_force_N.at_speed_rpm, 'g')})"
            for d in ds]),
        ("peak moment at O in the range [N m] (at rpm)", [
            f"{_f(d.peak_moment_N_m.amplitude)} ({_f(d.peak_moment_N_m.at_speed_rpm, 'g')})"
            for d in ds]),
        ("force at O against the hard mount, worst / best in the range [dB]", [
            f"{_f(d.force_vs_hard_mount_dB.worst, '.1f')} / "
            f"{_f(d.force_vs_hard_mount_dB.best, '.1f')}" for d in ds]),
        ("speed-averaged RMS force at O [N] (hard mount; dB)", [
            f"{_f(d.speed_averaged_rms.force_N)} ({_f(d.speed_averaged_rms.force_hard_mount_N)}"
            f"; {_f(d.speed_averaged_rms.force_dB, '.1f')})" for d in ds]),
        ("speed-averaged RMS moment at O [N m] (hard mount; dB)", [
            f"{_f(d.speed_averaged_rms.moment_N_m)} "
            f"({_f(d.speed_averaged_rms.moment_hard_mount_N_m)}; "
            f"{_f(d.speed_averaged_rms.moment_dB, '.1f')})" for d in ds]),
        ("criteria", [_verdict(d) for d in ds])]
    return rows


def _verdict(d: DesignSummary) -> str:
    failed = [f"{m.key} ({_cell(m.model)})" for m in d.criteria
              if m.counted and m.verdict == "fail"]
    return "pass" if d.all_criteria_pass else "fail: " + "; ".join(failed)


def _criteria_markdown(d: DesignSummary) -> list[str]:
    lines = [f"{_cell(d.name)}: " + ("passes." if d.all_criteria_pass else "fails."), "",
             "| model | criterion | value | limit | margin | unit | verdict |",
             "|---|---|---|---|---|---|---|"]
    for m in d.criteria:
        limit = "-".join(_f(t, "g") for t in m.threshold)
        model = _cell(m.model) + ("" if m.counted else " (not counted)")
        lines.append(f"| {model} | {_cell(m.description)} | {_f(m.value)} | {limit} | "
                     f"{_f(m.margin)} | {m.unit} | {m.verdict} |")
    return [*lines, ""]
