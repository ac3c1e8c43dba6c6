"""Spectra at O: PSD and cumulative RMS, the wheel on its isolator against hard-mounted."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.plot.style import legend_with_note
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.spectra import OutputSpectrum, Spectra, SpectrumComparison

__all__ = ["plot_spectra", "plot_spectrum_comparison"]

_COLOURS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}
#: x wide and pale under a thin y: the radial pair of an axisymmetric wheel coincides
_WIDTHS = {"x": (2.6, 0.45), "y": (1.0, 1.0), "z": (1.3, 1.0)}
_MOUNTS = (("isolator", "-", "on the isolator"), ("hard_mounted", "--", "hard-mounted"))
_UNITS = {"force": ("N", "N^2/Hz"), "moment": ("N m", "(N m)^2/Hz")}


def _title(entry: SpectrumComparison) -> str:
    if entry.speed is None:
        return f"{entry.description}, speed-averaged"
    return f"{entry.description} at {float(to_rpm(entry.speed)):.0f} rpm"


def _curves(sp: OutputSpectrum, quantity: str) -> list[tuple[str, str, Any, Any]]:
    """(name, axis, psd, cumulative rms) of the outputs at O of ``quantity`` (a coupled
    system's payload outputs are not drawn here)."""
    out = []
    for name in sp.output_names:
        if name not in OUTPUT_NAMES:
            continue
        ch = output_channel(name)
        if ch.quantity == quantity:
            j = sp.index(name)
            out.append((name, ch.axis, sp.psd[:, j], sp.cumulative_rms[:, j]))
    return out


def plot_spectrum_comparison(
    entry: SpectrumComparison, axes: Any = None, *, quantity: str = "force",
    legend: bool = True, title: bool = True,
) -> Any:
    """PSD (first axes) and cumulative RMS (second) of the ``quantity`` outputs at O.

    Colours are the axes x, y, z (x drawn wide and pale, so a y on top of it shows);
    solid lines the wheel on its isolator, dashed the wheel hard-mounted. An output zero
    on a mount (e.g. ``Fz_out`` of an imbalance on both, the force of a dynamic
    imbalance hard-mounted: a couple) is left out and named in the legend's title (in
    the panel without a legend); both axes
    are logarithmic. ``axes``: a pair, or ``None`` for a new
    figure. Returns the pair.
    """
    if axes is None:
        from wheeliso.plot.style import fixed_figure

        axes = fixed_figure((11.0, 4.0)).subplots(1, 2)
    ax_psd, ax_cum = axes
    unit, psd_unit = _UNITS[quantity]
    curves = {m: _curves(getattr(entry, m), quantity) for m, _, _ in _MOUNTS}
    top = max([float(np.max(c[2])) for cs in curves.values() for c in cs] + [0.0])
    f = entry.isolator.frequencies_hz
    drawn = set()
    zero: dict[str, list[str]] = {}  # channel symbol -> the mounts it is zero on
    for mount, style, label in _MOUNTS:
        for name, axis, psd, cum in curves[mount]:
            if top <= 0.0 or float(np.max(psd)) <= 1e-20 * top:
                zero.setdefault(output_channel(name).symbol, []).append(label)
                continue
            lw, alpha = _WIDTHS[axis]
            kw: dict[str, Any] = {"color": _COLOURS[axis], "ls": style, "lw": lw,
                                  "alpha": alpha}
            ax_psd.plot(f, np.where(psd > 0, psd, np.nan),
                        label=f"{output_channel(name).symbol}, {label}", **kw)
            ax_cum.plot(f, np.where(cum > 0, cum, np.nan), **kw)
            drawn.add(name)
    for ax, ylabel in ((ax_psd, f"PSD [{psd_unit}]"), (ax_cum, f"cumulative RMS [{unit}]")):
        ax.set_xscale("log")
        if drawn:
            ax.set_yscale("log")
        else:
            ax.text(0.5, 0.5, f"no {quantity} at O: zero on both mounts", ha="center",
                    va="center", transform=ax.transAxes, color="0.4")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        if f.size and f[-1] < 20.0 * f[0]:  # under ~a decade: plain tick numbers
            from matplotlib.ticker import ScalarFormatter

            ax.xaxis.set_major_formatter(ScalarFormatter())
            ax.xaxis.set_minor_formatter(ScalarFormatter())
    if title:
        ax_psd.set_title(f"{quantity} at O: {_title(entry)}", fontsize="medium")
        ax_cum.set_title(f"cumulative RMS of the {quantity}", fontsize="medium")
    note = ("zero, not drawn: " + _zero_text(zero)) if drawn and zero else None
    # a channel left out is named in the legend's title
    legend_with_note(ax_psd, note, legend=legend, fontsize="x-small",
                     title_fontsize="x-small", note_fontsize=7)
    return axes


def _zero_text(zero: dict[str, list[str]]) -> str:
    """``Fz on both mounts; Fx, Fy hard-mounted``: the channels of one panel left out,
    grouped by the mounts they are zero on."""
    by_mounts: dict[str, list[str]] = {}
    everywhere = len(_MOUNTS)
    for symbol, mounts in zero.items():
        key = "on both mounts" if len(mounts) == everywhere else ", ".join(mounts)
        by_mounts.setdefault(key, []).append(symbol)
    return "; ".join(f"{', '.join(symbols)} {key}" for key, symbols in by_mounts.items())


def plot_spectra(spectra: Spectra, fig: Any = None, *,
                 quantities: tuple[str, ...] = ("force", "moment")) -> Any:
    """One row per entry of ``spectra``: for each of ``quantities`` (``"force"``,
    ``"moment"``), its PSD and its cumulative RMS (:func:`plot_spectrum_comparison`): four
    panels a row by default. Returns the figure."""
    cols = 2 * len(quantities)
    if fig is None:
        from wheeliso.plot.style import fixed_figure

        fig = fixed_figure((1.0 + 4.0 * cols, 1.0 + 3.4 * len(spectra.entries)), top=1.0,
                           wspace=0.3, hspace=0.55)
    grid = np.atleast_2d(fig.subplots(len(spectra.entries), cols))
    for row, entry in zip(grid, spectra.entries, strict=True):
        for k, quantity in enumerate(quantities):
            plot_spectrum_comparison(entry, row[2 * k:2 * k + 2], quantity=quantity)
    return fig
