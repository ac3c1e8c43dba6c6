"""The summary's peaks at O: per imbalance case over the working range and the sweep, and
per harmonic table (formats the pipeline's responses and harmonic peaks)."""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso.analysis.harmonic_peaks import HarmonicPeaks
from wheeliso.io.reports.criteria_summary import fmt
from wheeliso.io.reports.modes_summary import num, rpm
from wheeliso.io.reports.record import Record
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.pipeline import DesignAnalysis
from wheeliso.user_text import md_code

__all__ = ["ROUNDOFF_NOTE", "ROUNDOFF_RTOL", "HarmonicPeak", "HarmonicPeakTable", "Peak",
           "PeakTable", "is_roundoff", "peak_table", "peaks_markdown"]

PEAK_OUTPUTS = tuple((c.name, c.key_unit) for c in TRANSMITTED_OUTPUTS)

#: A value below this fraction of its scale (the largest value of the same quantity beside
#: it) is round-off of a quantity that is zero by symmetry: shown as 0 with a note.
ROUNDOFF_RTOL = 1e-9
ROUNDOFF_NOTE = ("0\\*: below 1e-9 of the largest force (moment) of its row: round-off of a "
                 "channel that is zero by symmetry (summary.json keeps the computed value).")
_KINDS = ("_N", "_N_m")
#: An output's JSON key: its name and unit (``Fx_out_N``, ``M_radial_out_N_m``).
_KEYS = {**{c.name: f"{c.name}_{c.key_unit}" for c in TRANSMITTED_OUTPUTS},
         "F_radial_out": "F_radial_out_N", "M_radial_out": "M_radial_out_N_m"}


def kind(name: str) -> str:
    """``_N_m`` for a moment's key, ``_N`` for a force's."""
    return "_N_m" if name.endswith("_N_m") else "_N"


def is_roundoff(value: float, scale: float) -> bool:
    """``value`` is round-off beside ``scale`` (both in the same unit)."""
    return abs(value) <= ROUNDOFF_RTOL * abs(scale)


def heading(key: str) -> str:
    """An output's key as a column heading: ``Fx_out [N]``."""
    return key.replace("_N_m", " [N m]").replace("_N", " [N]")


@dataclass(frozen=True)
class Peak(Record):
    """The largest amplitude of an output and the speed it occurs at."""

    amplitude: float | None
    at_speed_rpm: float | None


#: Per imbalance case, per output key (``Fx_out_N``, ..., ``M_radial_out_N_m``): its peak;
#: no output when no speed of the sweep lies in the range.
PeakTable = dict[str, dict[str, Peak]]


def peak_table(analysis: DesignAnalysis, *, in_range: bool) -> PeakTable:
    """The pipeline's peak output amplitudes per imbalance case
    (:attr:`~wheeliso.pipeline.DesignAnalysis.peaks_in_range`, ``peaks_over_sweep``),
    keys with their units."""
    peaks = analysis.peaks_in_range if in_range else analysis.peaks_over_sweep
    return {case: {_KEYS[name]: Peak(num(p.amplitude), rpm(p.speed)) for name, p in row.items()}
            for case, row in peaks.items()}


def _table_markdown(title: str, table: PeakTable) -> list[str]:
    names = [f"{n}_{u}" for n, u in PEAK_OUTPUTS]
    lines = [f"**{title}** (amplitude @ speed)", "",
             "| imbalance | " + " | ".join(heading(n) for n in names) + " |",
             "|---" * (len(names) + 1) + "|"]
    rounded = False
    for case, row in table.items():
        amps = {n: row[n].amplitude if n in row else 0.0 for n in names}
        scale = {u: max(a or 0.0 for n, a in amps.items() if n.endswith(u)) for u in _KINDS}
        cells = []
        for n in names:
            a = amps[n]
            if a and is_roundoff(a, scale[kind(n)]):
                cells.append("0\\*")
                rounded = True
            else:
                cells.append(f"{fmt(a)} @ {fmt(row[n].at_speed_rpm, '.0f')} rpm" if a else "0")
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    return lines + ([""] if not rounded else ["", ROUNDOFF_NOTE, ""])


def peaks_markdown(in_range: PeakTable, over_sweep: PeakTable) -> list[str]:
    """The ``## Peak transmitted force and moment at O`` section: the two tables."""
    return ["", "## Peak transmitted force and moment at O", "",
            *_table_markdown("inside the working speed range", in_range),
            *_table_markdown("over the whole sweep", over_sweep)]


@dataclass(frozen=True)
class HarmonicPeak(Record):
    """The peak of one output at O under a harmonic table: the largest single harmonic
    and the multi-sine bound."""

    amplitude: float | None
    at_speed_rpm: float | None
    frequency_hz: float | None
    harmonic: float | None
    bound_amplitude: float | None
    bound_at_speed_rpm: float | None
    bound_largest_harmonic: float | None


_HARMONIC_PEAK_ROWS = (
    ("amplitude", "largest single harmonic, max \\|Y_h\\|", ".4g"),
    ("at_speed_rpm", "at speed [rpm]", ".1f"),
    ("frequency_hz", "at frequency [Hz]", ".4g"),
    ("harmonic", "caused by harmonic \\|h\\|", "g"),
    ("bound_amplitude", "multi-sine bound, max sum_h \\|Y_h\\|", ".4g"),
    ("bound_at_speed_rpm", "bound at speed [rpm]", ".1f"),
    ("bound_largest_harmonic", "largest term there, \\|h\\|", "g"),
)


def _rpm_or_none(speed: float | None) -> float | None:
    return None if speed is None else rpm(speed)


def _output_key(name: str) -> str:
    return next(f"{n}_{u}" for n, u in PEAK_OUTPUTS if n == name)


@dataclass(frozen=True)
class HarmonicPeakTable(Record):
    """``harmonic_peaks_in_speed_range[name]``: the peak of each output under one
    harmonic table over the working range, as computed by the pipeline."""

    speed_range_rpm: tuple[float | None, ...]
    outputs: dict[str, HarmonicPeak]

    @classmethod
    def of(cls, p: HarmonicPeaks) -> HarmonicPeakTable:
        return cls(tuple(rpm(v) for v in p.speed_range), {
            _output_key(pk.output): HarmonicPeak(
                num(pk.amplitude), _rpm_or_none(pk.speed), num(pk.frequency_hz),
                num(pk.order), num(pk.bound), _rpm_or_none(pk.bound_speed),
                num(pk.bound_order)) for pk in p.peaks})

    def markdown(self, name: str) -> list[str]:
        lo, hi = self.speed_range_rpm
        lines = [f"## Peak per output at O: harmonic table {md_code(name)}", "",
                 f"Over the working speed range, abs(speed) {lo:g} to {hi:g} rpm: the largest "
                 "single sinusoid of each output, where and which harmonic causes it, and the "
                 "peak of the bound on the output's instantaneous value (the sum of the "
                 "harmonics' amplitudes at one speed).", ""]
        cols = self.outputs
        if not cols:
            return lines + ["No speed of the sweep lies in the working range.", ""]
        names = list(cols)
        lines += ["| | " + " | ".join(heading(k) for k in names) + " |",
                  "|---" * (len(names) + 1) + "|"]
        scale = {u: max((cols[n].bound_amplitude or 0.0) for n in names if kind(n) == u)
                 for u in _KINDS if any(kind(n) == u for n in names)}
        zero = {n for n in names if (b := cols[n].bound_amplitude)
                and is_roundoff(b, scale[kind(n)])}
        for key, title, spec in _HARMONIC_PEAK_ROWS:
            lines.append(f"| {title} | " + " | ".join(
                ("0\\*" if key in ("amplitude", "bound_amplitude") else "-") if n in zero
                else fmt(getattr(cols[n], key), spec) for n in names) + " |")
        return lines + ([""] if not zero else ["", ROUNDOFF_NOTE, ""])
