"""The spectra's part of ``summary.json`` and ``summary.md``: RMS per output at O, on the
isolator and hard-mounted, and their ratio in dB (formats only; computes nothing new)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from wheeliso.io.reports.record import Record
from wheeliso.models.outputs import output_channel
from wheeliso.units import to_rpm
from wheeliso.user_text import md_text

if TYPE_CHECKING:
    from wheeliso.analysis.spectra import Spectra, SpectrumComparison

__all__ = ["SpectraSummary"]

_NOTE = ("RMS over all frequencies of the one-sided PSD of each output at O. Speed-averaged: "
         "each harmonic's power |Y_h|^2/2 spread over the frequencies its speed visits, "
         "weighted by the speed distribution; broadband: sum_j |H_yj|^2 S_j of the load "
         "PSDs (mutually uncorrelated) at one speed. Hard-mounted: the wheel bolted to a "
         "rigid base at O (the loads at the CoM moved to O). Ratio: 20 log10(isolator / "
         "hard-mounted), negative where the isolator attenuates; none (-) where either RMS "
         "is zero.")


def _num(x: float) -> float | None:
    x = float(x)
    return float(f"{x:.10g}") if math.isfinite(x) else None


@dataclass(frozen=True)
class RmsRow(Record):
    """One output's RMS on the isolator and hard-mounted, and their ratio."""

    isolator: float | None
    hard_mounted: float | None
    isolator_over_hard_mounted_db: float | None


@dataclass(frozen=True)
class SpectrumSource(Record):
    """One disturbance's spectra: speed-averaged (``speed_rpm`` null) or broadband."""

    source: str
    disturbance: str
    description: str
    speed_rpm: float | None
    frequency_range_hz: tuple[float | None, ...]
    n_frequencies: int
    rms: dict[str, RmsRow]

    @classmethod
    def of(cls, e: SpectrumComparison) -> SpectrumSource:
        f = e.isolator.frequencies_hz
        ratio = e.ratio_db
        rms = {output_channel(name).key: RmsRow(
            _num(e.isolator.rms[j]), _num(e.hard_mounted.rms[e.hard_mounted.index(name)]),
            _num(ratio[j])) for j, name in enumerate(e.isolator.output_names)}
        return cls(e.source, e.name, e.description,
                   None if e.speed is None else _num(float(to_rpm(e.speed))),
                   (_num(f[0]), _num(f[-1])), int(f.size), rms)

    def markdown(self) -> list[str]:
        keys = list(self.rms)
        head = [k.replace("_N_m", " [N m]").replace("_N", " [N]") for k in keys]
        where = ("speed-averaged" if self.speed_rpm is None
                 else f"broadband, at {self.speed_rpm:g} rpm")
        lo, hi = self.frequency_range_hz
        rms = self.rms
        return [f"**{md_text(self.description)}** ({where}; {lo:.4g} to {hi:.4g} Hz)", "",
                "| RMS | " + " | ".join(head) + " |", "|---" * (len(keys) + 1) + "|",
                "| on the isolator | " + " | ".join(
                    _fmt(rms[k].isolator, ".4g") for k in keys) + " |",
                "| hard-mounted | " + " | ".join(
                    _fmt(rms[k].hard_mounted, ".4g") for k in keys) + " |",
                "| isolator / hard-mounted [dB] | " + " | ".join(
                    _fmt(rms[k].isolator_over_hard_mounted_db, "+.1f") for k in keys) + " |",
                ""]


@dataclass(frozen=True)
class SpeedDistribution(Record):
    """The wheel speed distribution the speed-averaged spectra are weighted by."""

    kind: str
    bin_edges_rpm: tuple[float | None, ...]
    bin_probabilities: tuple[float | None, ...]


@dataclass(frozen=True)
class SpectraSummary(Record):
    """``summary.json["spectra"]``: RMS per output at O of every source."""

    note: str
    speed_distribution: SpeedDistribution
    hard_mount_com_height_above_O_m: float | None
    sources: tuple[SpectrumSource, ...]

    @classmethod
    def of(cls, spectra: Spectra) -> SpectraSummary:
        d = spectra.distribution
        return cls(_NOTE, SpeedDistribution(
            d.kind, tuple(_num(float(to_rpm(v))) for v in d.edges),
            tuple(_num(p) for p in d.probabilities)), _num(spectra.com_height),
            tuple(map(SpectrumSource.of, spectra.entries)))

    def markdown(self) -> list[str]:
        """The ``## Spectra at O`` section of ``summary.md``."""
        d = self.speed_distribution
        edges = ", ".join(f"{v:g}" for v in d.bin_edges_rpm)
        if d.kind == "uniform":
            how = f"uniform over [{edges}] rpm"
        else:
            probs = ", ".join(f"{p:.3g}" for p in d.bin_probabilities)
            how = f"a histogram, bin edges [{edges}] rpm, probabilities [{probs}]"
        lines = ["## Spectra at O: on the isolator and hard-mounted", "",
                 f"Wheel speed distribution of the speed-averaged spectra: {how}. Hard mount: "
                 f"the wheel CoM {self.hard_mount_com_height_above_O_m:g} m above O. "
                 f"{self.note} The PSDs and cumulative RMS are in `spectra.csv`, "
                 "`spectra_force.png` and `spectra_moment.png`.", ""]
        return lines + [x for e in self.sources for x in e.markdown()]


def _fmt(x: float | None, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)
