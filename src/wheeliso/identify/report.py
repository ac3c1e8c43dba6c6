"""The identification's files as text: the harmonic table CSV (read back by
:func:`wheeliso.disturbance.read_harmonic_table`), the residual PSDs (read back by
:func:`wheeliso.disturbance.read_broadband_psd`) and the Markdown report. Formatting only:
everything is computed by :mod:`wheeliso.identify.command`."""

from __future__ import annotations

import math
from collections.abc import Sequence

from wheeliso.disturbance.broadband import BroadbandPSD, psd_column
from wheeliso.disturbance.table import HarmonicTable
from wheeliso.identify.command import Identification
from wheeliso.identify.fit import LINE_HALF_WIDTH_BINS, NOISE_MARGIN
from wheeliso.identify.report_modes import wheel_modes_markdown
from wheeliso.user_text import md_code

__all__ = ["TABLE_FILE", "identification_markdown", "residual_csv", "residual_file",
           "table_csv"]

#: The harmonic table's file in the output folder.
TABLE_FILE = "harmonics.csv"
#: The columns of each table quantity in wheeliso's CSV (SI: kg m, kg m^2).
_TABLE_COLUMNS = {"radial_force": "radial_force_kg_m", "axial_force": "axial_force_kg_m",
                  "radial_torque": "radial_torque_kg_m2"}
_UNIT = {"radial_force": "kg m", "axial_force": "kg m", "radial_torque": "kg m^2",
         "Fx": "kg m", "Fy": "kg m", "Fz": "kg m", "Mx": "kg m^2", "My": "kg m^2",
         "Mz": "kg m^2"}


def table_csv(table: HarmonicTable) -> str:
    """The table in wheeliso's CSV: ``harmonic`` and the SI amplitude column of each load
    it gives (phases 0 are left out: an absent phase reads as 0)."""
    cols = [_TABLE_COLUMNS[q] for q in table.loads]
    lines = [",".join(["harmonic", *cols])]
    for i, h in enumerate(table.orders):
        lines.append(",".join([repr(h), *(repr(getattr(table, q)[i]) for q in table.loads)]))
    return "\n".join(lines) + "\n"


def residual_file(speed_rpm: float) -> str:
    """The residual PSD's file at one speed: ``residual_<rpm>rpm.csv``."""
    return f"residual_{speed_rpm:.6g}rpm.csv".replace("+", "")


def residual_csv(psd: BroadbandPSD) -> str:
    """A broadband PSD in wheeliso's CSV (``frequency_hz`` and one column per component)."""
    lines = [",".join(["frequency_hz", *(psd_column(c) for c in psd.components)])]
    for k, f in enumerate(psd.frequencies_hz):
        lines.append(",".join([repr(f), *(repr(col[k]) for col in psd.psd)]))
    return "\n".join(lines) + "\n"


def _g(x: float, spec: str = ".4g") -> str:
    return "-" if not math.isfinite(x) else format(x, spec)


def _fits_table(ident: Identification) -> list[str]:
    level = ident.settings["confidence"] * 100.0
    rows = [f"| order | target | C | unit | standard error | {level:g} % interval | "
            "speeds used | residual RMS [N, N m] | reduced chi^2 |",
            "|---|---|---|---|---|---|---|---|---|"]
    for f in ident.fits():
        rows.append(f"| {f.order:.4f} | {f.target} | {_g(f.coefficient)} | "
                    f"{_UNIT[f.target]} | {_g(f.standard_error, '.2g')} | "
                    f"{_g(f.ci_low)} .. {_g(f.ci_high)} | {f.n_speeds} | "
                    f"{_g(f.residual_rms, '.3g')} | {_g(f.reduced_chi2, '.3g')} |")
    return rows


def _exclusions(ident: Identification) -> list[str]:
    if not ident.exclusions:
        return ["No speed was excluded from any fit."]
    rows = ["| order | target | speed [rpm] | amplification | reason |", "|---|---|---|---|---|"]
    for e in ident.exclusions:
        rows.append(f"| {e.order:.4f} | {e.target} | {e.speed_rpm:g} | "
                    f"{_g(e.amplification, '.3g')} | {e.reason} |")
    return rows


def identification_markdown(ident: Identification, figures: Sequence[str] = ()) -> str:
    """The identification report (Markdown): harmonics, fits, exclusions, figures."""
    s = ident.search
    wf = ident.waterfall
    st = ident.settings
    lines = [
        "# Identification of a wheel's disturbance", "",
        f"Test: {md_code(ident.source)}. {len(wf.speeds_rpm)} speeds, "
        f"{min(wf.speeds_rpm):g} .. {max(wf.speeds_rpm):g} rpm; channels "
        f"{', '.join(wf.channels)}; Welch segment {wf.segment_s:g} s (bins "
        f"{s.frequency_step_hz:.4g} Hz apart).", "",
        "## Harmonics", "",
        f"A harmonic is a peak {st['threshold']:g} times above its running-median floor at "
        f"one order on at least {100 * s.min_fraction:g} % of the speeds. Order "
        f"resolution: {s.order_resolution:.3g} (one bin at the slowest speed).", "",
        "| order | share of speeds |", "|---|---|",
        *(f"| {h:.4f} | {100 * x:.0f} % |" for h, x in zip(s.orders, s.fractions,
                                                             strict=True)),
        "", "## Coefficients", "",
        f"`C` of `A = C W^2` by weighted least squares over the speeds (weights `T / S_n`, "
        f"the noise floor near each line); intervals: t-intervals at "
        f"{100 * st['confidence']:g} % with the residual variance (n - 1 degrees of "
        f"freedom). Line power: the PSD over +-{LINE_HALF_WIDTH_BINS} bins less the floor. A "
        "reduced chi^2 far above 1 says the C W^2 model misses something (a mode's gradual "
        "amplification at the speeds kept, a line the harmonic search merged).",
        "", *_fits_table(ident), "", "## Exclusions", "",
        f"A speed is excluded when its amplitude exceeds {st['amplification']:g} times the "
        f"fitted line by more than {NOISE_MARGIN:g} noise amplitudes (a structural mode), "
        "when its line leaves the band or meets another harmonic's, or when the user "
        "names it.", "", *_exclusions(ident), "",
        "## Harmonic table", "", f"`{TABLE_FILE}` (wheeliso's harmonic-table CSV, SI "
        "units; phases 0: a PSD keeps none). Name it in a design file as "
        f"`[disturbance] harmonics_csv = \"{TABLE_FILE}\"`.", "",
        "## Broadband residual", "",
        "The PSD with each harmonic's line bins bridged by a straight line, one file per "
        f"speed (`{residual_file(wf.speeds_rpm[0])}` ...), each a broadband PSD a design "
        "file takes as `disturbance.broadband_psd_csv`.", ""]
    if ident.bearing_fit is not None:
        lines += wheel_modes_markdown(ident.bearing_fit)
        lines += ["The harmonic table with the modes modelled:", "", "```text",
                  table_csv(ident.bearing_fit.table).rstrip("\n"), "```", ""]
    if figures:
        lines += ["## Measured and modelled waterfalls", "",
                  *(f"![{f}]({f})" for f in figures), ""]
    return "\n".join(lines)
