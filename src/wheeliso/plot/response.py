"""Transmitted force and moment versus spin speed."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from wheeliso.models.outputs import OUTPUT_NAMES, output_channel, outputs_words
from wheeliso.plot.style import legend_with_note, new_axes
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.response import DisturbanceResponse, HarmonicResponse

#: Input drawn beside the outputs, and the outputs' (colour, line style) by axis.
_INPUT = {"force": ("Fx", "input Fx (at wheel CoM)"), "moment": ("Tx", "input Tx (at wheel CoM)")}
#: Every input component of each quantity at the wheel (the title asks whether any is
#: loaded; the input curve drawn is the x component's).
_INPUTS_OF = {"force": ("Fx", "Fy", "Fz"), "moment": ("Tx", "Ty", "Tz")}
_AXIS_STYLE = {
    "force": {"x": ("tab:red", "-"), "y": ("tab:orange", ":"), "z": ("tab:green", "-.")},
    "moment": {"x": ("tab:blue", "-"), "y": ("tab:cyan", ":"), "z": ("tab:purple", "-.")},
}


def _series(quantity: str) -> tuple[list[tuple[str, str, str, str]], str]:
    """(name, label, colour, style) of the input and the outputs at O of ``quantity``
    (from :data:`wheeliso.models.outputs.TRANSMITTED_OUTPUTS`), and the y label."""
    name, label = _INPUT[quantity]
    series = [(name, label, "black", "--")]
    unit = ""
    for out in OUTPUT_NAMES:
        c = output_channel(out)
        if c.quantity != quantity:
            continue
        colour, style = _AXIS_STYLE[quantity][c.axis]
        series.append((c.name, c.words, colour, style))
        unit = c.unit
    return series, f"{quantity}: peak amplitude [{unit}]"


def plot_transmission(
    response: HarmonicResponse | DisturbanceResponse,
    ax: Any = None,
    *,
    quantity: Literal["force", "moment"] = "force",
    log: bool = False,
    speed_range: tuple[float, float] | None = None,
    title: str | None = None,
    zero_rtol: float = 0.0,
) -> Any:
    """Input and transmitted amplitudes at O versus spin speed [rpm].

    ``quantity`` selects forces [N] or moments [N m]; ``title`` defaults to one that says
    whether the load has an input of that quantity at the wheel; ``log`` draws a logarithmic
    amplitude axis (zero amplitudes are left out); ``speed_range`` [rad/s] is shaded.
    An output whose largest amplitude is at most ``zero_rtol`` times the largest output of
    the panel is zero by symmetry (round-off): it is named in the legend's title, not
    drawn.
    """
    ax, x, series, ylabel, zero = _panel(response, ax, quantity, zero_rtol)
    for name, label, colour, style in series:
        y = response.amplitude(name)
        if not np.any(y > 0) or name in zero:
            continue
        if log:
            y = np.where(y > 0, y, np.nan)
        ax.plot(x, y, color=colour, linestyle=style, linewidth=1.5, label=label)
    if title is None:  # say where the input is, or that there is none of this quantity
        loaded = any(np.any(response.amplitude(n) > 0) for n in _INPUTS_OF[quantity])
        title = (f"{quantity}: input at the wheel, output at O" if loaded
                 else f"{quantity} at O (no {quantity} input at the wheel)")
    note = None
    if zero:  # named in the legend's title, which the legend places off the curves
        note = f"{outputs_words(zero)}: zero by symmetry (not drawn)"
    _finish_speed_axes(ax, speed_range=speed_range, log=log, ylabel=ylabel, title=title,
                       xlim=(float(x[0]), float(x[-1])), legend_title=note)
    return ax


def _panel(response: HarmonicResponse | DisturbanceResponse, ax: Any, quantity: str,
           zero_rtol: float
           ) -> tuple[Any, np.ndarray, list[tuple[str, str, str, str]], str, Any]:
    """A panel's axes, speeds [rpm], series of ``quantity``, y label and the outputs zero
    by symmetry (the start of the amplitude and the transmissibility panels)."""
    if quantity not in _INPUT:
        raise ValueError(f"quantity must be 'force' or 'moment', got {quantity!r}")
    series, ylabel = _series(quantity)
    zero = zero_by_symmetry(response, [s[0] for s in series[1:]], zero_rtol)
    return new_axes(ax), np.asarray(to_rpm(response.speeds)), series, ylabel, zero


def plot_transmissibility(
    response: DisturbanceResponse,
    rigid: DisturbanceResponse,
    ax: Any = None,
    *,
    quantity: Literal["force", "moment"] = "force",
    log: bool = False,
    speed_range: tuple[float, float] | None = None,
    zero_rtol: float = 0.0,
) -> Any:
    """The isolator's transmissibility against spin speed [rpm]: the peak amplitude of each
    output at O of ``quantity`` over that of the same load on a rigid mount (``rigid``,
    :func:`wheeliso.analysis.response.rigid_mount_response`); 1 (no isolation) is drawn
    dashed. Outputs zero by symmetry (:func:`zero_by_symmetry`), or that the rigid mount
    transmits none of (a pure moment input has no rigid-mount force to divide by), are not
    drawn; the legend's title names them and why.
    """
    from wheeliso.analysis.response import transmissibility

    ax, x, series, _, zero = _panel(response, ax, quantity, zero_rtol)
    ax.axhline(1.0, color="black", linestyle="--", linewidth=1.0,
               label="1: rigid mount (no isolation)")
    undivided = []  # outputs with no rigid-mount amplitude at any speed
    for name, label, colour, style in series[1:]:
        ratio = transmissibility(response, rigid, name)
        if name not in zero and not np.any(rigid.amplitude(name) > 0):
            undivided.append(name)
        if name in zero or not np.any(ratio > 0):
            continue
        ax.plot(x, np.where(ratio > 0, ratio, np.nan), color=colour, linestyle=style,
                linewidth=1.5, label=label)
    notes = [f"{outputs_words(zero)}: zero by symmetry (not drawn)"] if zero else []
    if undivided:
        notes.append(f"{outputs_words(undivided)}: no rigid-mount {quantity} to divide by"
                     " (not drawn)")
    _finish_speed_axes(ax, speed_range=speed_range, log=log,
                       ylabel=f"transmissibility of the {quantity} [-]",
                       title=f"transmissibility: {quantity} at O over a rigid mount's",
                       xlim=(float(x[0]), float(x[-1])),
                       legend_title="\n".join(notes) or None)
    if log:  # the isolation above resonance is the point: the floor reaches its lowest
        drawn = [np.asarray(ln.get_ydata(), dtype=float) for ln in ax.get_lines()[1:]]
        lows = [float(np.nanmin(y)) for y in drawn if np.any(np.isfinite(y))]
        if lows:
            ax.set_ylim(bottom=min(ax.get_ylim()[0], 0.5 * min(lows)))
    return ax


def _finish_speed_axes(ax: Any, *, speed_range: tuple[float, float] | None, log: bool,
                       ylabel: str, title: str | None,
                       xlim: tuple[float, float] | None = None,
                       legend_title: str | None = None) -> None:
    """What every amplitude-against-speed panel gets after its curves: the working range
    shaded, the log axis with its floor, labels, title, grid and legend."""
    if speed_range is not None:
        lo, hi = (float(to_rpm(v)) for v in speed_range)
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.12, label="working speed range")
    if log:
        ax.set_yscale("log")
        _log_floor(ax)
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3, which="both")
    legend_with_note(ax, legend_title)  # a panel with nothing to name has no legend


#: A logarithmic amplitude axis spans this many decades below the largest curve drawn.
LOG_DECADES = 4


def _log_floor(ax: Any) -> None:
    """Start the log axis :data:`LOG_DECADES` below the top of the curves drawn (a curve
    starting at rest from zero would otherwise stretch it over ten decades)."""
    tops = [float(np.nanmax(ln.get_ydata())) for ln in ax.get_lines()
            if np.any(np.isfinite(np.asarray(ln.get_ydata(), dtype=float)))]
    if tops:
        ax.set_ylim(bottom=max(tops) * 10.0 ** -LOG_DECADES, top=max(tops) * 2.0)


def zero_by_symmetry(response: HarmonicResponse | DisturbanceResponse, names: list[str],
                     rtol: float) -> list[str]:
    """Of the outputs ``names``, those whose largest amplitude over the speeds is at most
    ``rtol`` times the largest of them all (round-off of a channel zero by symmetry);
    none when ``rtol`` is 0 or every output is exactly zero."""
    peaks = {n: float(np.max(response.amplitude(n))) for n in names}
    top = max(peaks.values(), default=0.0)
    if rtol <= 0.0 or top <= 0.0:
        return []
    return [n for n, p in peaks.items() if p <= rtol * top]


def plot_transmission_comparison(
    responses: Mapping[str, HarmonicResponse | DisturbanceResponse],
    ax: Any = None,
    *,
    output: str = "Fx_out",
    log: bool = False,
    speed_range: tuple[float, float] | None = None,
    title: str | None = None,
) -> Any:
    """One output's amplitude versus speed [rpm] for several models (e.g. FE vs reduced).

    ``responses`` maps a legend label to a response; the first is drawn solid, the others
    dashed/dotted. The unit of an output at O comes from
    :data:`wheeliso.models.outputs.TRANSMITTED_OUTPUTS`; other outputs get no unit.
    """
    ax = new_axes(ax)
    styles = ("-", "--", ":", "-.")
    colours = ("tab:red", "black", "tab:blue", "tab:green")
    for i, (label, resp) in enumerate(responses.items()):
        y = resp.amplitude(output)
        if log:
            y = np.where(y > 0, y, np.nan)
        ax.plot(np.asarray(to_rpm(resp.speeds)), y, linestyle=styles[i % 4],
                color=colours[i % 4], linewidth=1.5, label=label)
    ylabel = (f"peak amplitude of {output_channel(output).label}" if output in OUTPUT_NAMES
              else f"{output} peak amplitude")
    _finish_speed_axes(ax, speed_range=speed_range, log=log, ylabel=ylabel, title=title)
    return ax


def plot_transmission_difference(
    responses: Mapping[str, tuple[HarmonicResponse | DisturbanceResponse,
                                  HarmonicResponse | DisturbanceResponse]],
    ax: Any = None,
    *,
    output: str = "Fx_out",
    speed_range: tuple[float, float] | None = None,
    title: str | None = None,
) -> Any:
    """The amplitude ratio ``20 log10(|Y_other| / |Y_ref|)`` [dB] of one output against
    speed [rpm], on a linear axis: signed (below 0 dB the other model under-predicts) and
    local (a -8 % error away from the peak reads as -0.72 dB, not as a fraction of the
    peak); 0 dB is drawn. Speeds where either amplitude is zero, or both are below
    :data:`LOG_DECADES` under the peak (round-off-sized, e.g. near rest), are left
    out.

    Each entry of ``responses`` maps a legend label to a pair ``(reference, other)`` of
    responses (e.g. FE model and reduced model of one load case); ``other`` is
    interpolated linearly onto the reference's speeds where their grids differ.
    """
    ax = new_axes(ax)
    colours = ("tab:purple", "tab:green", "tab:blue", "black")  # red: the FE model above it
    ax.axhline(0.0, color="black", linewidth=0.8)
    for i, (label, pair) in enumerate(responses.items()):
        ref, other = pair
        a = ref.amplitude(output)
        b = np.interp(ref.speeds, other.speeds, other.amplitude(output))
        # where both are below the log panels' floor (LOG_DECADES under the peak) the
        # ratio is one of round-off-sized numbers (e.g. near rest): left out
        floor = 10.0 ** -LOG_DECADES * max(float(np.max(a)), float(np.max(b)))
        ok = (a > 0) & (b > 0) & (np.maximum(a, b) >= floor)
        db = np.full(a.shape, np.nan)
        db[ok] = 20.0 * np.log10(b[ok] / a[ok])
        ax.plot(np.asarray(to_rpm(ref.speeds)), db, color=colours[i % 4], linewidth=1.2,
                label=label)
    name = output_channel(output).words if output in OUTPUT_NAMES else output
    _finish_speed_axes(ax, speed_range=speed_range, log=False,
                       ylabel=f"amplitude ratio of {name} [dB]", title=title)
    return ax
