"""The spectra's part of ``summary.json`` and ``summary.md``: RMS per output at O, on the
isolator and hard-mounted, and their ratio in dB (formats only; computes nothing new)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from wheeliso.models.outputs import output_channel
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.spectra import Spectra, SpectrumComparison

__all__ = ["spectra_markdown", "spectra_summary"]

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


def _entry(e: SpectrumComparison) -> dict[str, Any]:
    f = e.isolator.frequencies_hz
    ratio = e.ratio_db
    rms: dict[str, Any] = {}
    for j, name in enumerate(e.isolator.output_names):
        key = output_channel(name).key
        rms[key] = {"isolator": _num(e.isolator.rms[j]),
                    "hard_mounted": _num(e.hard_mounted.rms[e.hard_mounted.index(name)]),
                    "isolator_over_hard_mounted_db": _num(ratio[j])}
    return {"source": e.source, "disturbance": e.name, "description": e.description,
            "speed_rpm": None if e.speed is None else _num(float(to_rpm(e.speed))),
            "frequency_range_hz": [_num(f[0]), _num(f[-1])], "n_frequencies": int(f.size),
            "rms": rms}


def spectra_summary(spectra: Spectra) -> dict[str, Any]:
    """``summary.json["spectra"]``."""
    d = spectra.distribution
    return {
        "note": _NOTE,
        "speed_distribution": {
            "kind": d.kind,
            "bin_edges_rpm": [_num(float(to_rpm(v))) for v in d.edges],
            "bin_probabilities": [_num(p) for p in d.probabilities],
        },
        "hard_mount_com_height_above_O_m": _num(spectra.com_height),
        "sources": [_entry(e) for e in spectra.entries],
    }


def _fmt(x: float | None, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def spectra_markdown(s: dict[str, Any]) -> list[str]:
    """The summary.md section built from :func:`spectra_summary`'s output."""
    d = s["speed_distribution"]
    edges = ", ".join(f"{v:g}" for v in d["bin_edges_rpm"])
    if d["kind"] == "uniform":
        how = f"uniform over [{edges}] rpm"
    else:
        probs = ", ".join(f"{p:.3g}" for p in d["bin_probabilities"])
        how = f"a histogram, bin edges [{edges}] rpm, probabilities [{probs}]"
    lines = ["## Spectra at O: on the isolator and hard-mounted", "",
             f"Wheel speed distribution of the speed-averaged spectra: {how}. Hard mount: "
             f"the wheel CoM {s['hard_mount_com_height_above_O_m']:g} m above O. "
             f"{s['note']} The PSDs and cumulative RMS are in `spectra.csv` and "
             "`spectra.png`.", ""]
    for e in s["sources"]:
        keys = list(e["rms"])
        head = [k.replace("_N_m", " [N m]").replace("_N", " [N]") for k in keys]
        where = ("speed-averaged" if e["speed_rpm"] is None
                 else f"broadband, at {e['speed_rpm']:g} rpm")
        lo, hi = e["frequency_range_hz"]
        lines += [f"**{e['description']}** ({where}; {lo:.4g} to {hi:.4g} Hz)", "",
                  "| RMS | " + " | ".join(head) + " |", "|---" * (len(keys) + 1) + "|",
                  "| on the isolator | " + " | ".join(
                      _fmt(e["rms"][k]["isolator"], ".4g") for k in keys) + " |",
                  "| hard-mounted | " + " | ".join(
                      _fmt(e["rms"][k]["hard_mounted"], ".4g") for k in keys) + " |",
                  "| isolator / hard-mounted [dB] | " + " | ".join(
                      _fmt(e["rms"][k]["isolator_over_hard_mounted_db"], "+.1f")
                      for k in keys) + " |", ""]
    return lines
