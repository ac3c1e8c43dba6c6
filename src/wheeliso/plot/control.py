"""Figures of the active-control study (Zhou & Li 2012, Figs. 11-16).

The result types of :mod:`wheeliso.control.study.results` delegate their ``.plot()`` here:
:func:`plot_response` (a :class:`~wheeliso.control.study.results.ControlledResponse`: time
panels, impulses with their spectra), :func:`plot_gain_curves` (a ``GainStudy``),
:func:`plot_steady_amplitudes` and :func:`plot_damping_table` (on an ``ax``). The
``plot_time_responses``, ``plot_impulse`` and ``plot_gain_study`` functions take the
whole :class:`~wheeliso.control.study.results.ActiveControlResult`. Each takes an optional
``fig`` (a :class:`matplotlib.figure.Figure`; a new one is made when ``None``) or ``ax``,
draws on it and returns it. No pyplot, no global state. The gain figures live in
:mod:`~wheeliso.plot.control_gain`, what the figures share in
:mod:`~wheeliso.plot.control_common`; both are importable from here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.plot.control_common import (
    _AT_O,
    _CASE_SIGNALS,
    _CLOSED,
    _OPEN,
    ENVELOPE_CYCLES,
    ENVELOPE_DECADES,
    IMPULSE_SPECTRUM_MAX_HZ,
    MAX_VOLTAGE_LINES,
    SIGNAL_AXES,
    _cycles,
    _distinct_columns,
    _envelope,
    _figure,
    _gain_text,
    _label,
    _loops_label,
    _suptitle,
    _zero_note,
    loop_label,
    zero_by_symmetry,
)
from wheeliso.plot.control_gain import (
    plot_damping_table,
    plot_gain_curves,
    plot_gain_study,
    plot_steady_amplitudes,
)

if TYPE_CHECKING:
    from wheeliso.control.study.results import (
        ActiveControlResult,
        ControlledResponse,
    )

__all__ = ["plot_time_responses", "plot_impulse", "plot_gain_study", "plot_response",
           "plot_gain_curves", "plot_steady_amplitudes", "plot_damping_table", "SIGNAL_AXES"]


def plot_time_responses(
    result: ActiveControlResult,
    *,
    case: str = "static",
    signals: tuple[str, ...] | None = None,
    fig: Any = None,
    note: str | None = None,
) -> Any:
    """Time responses without and with control (Figs. 11-13), one panel per signal.

    ``case``: ``"static"`` (Fig. 11), ``"dynamic"`` (Fig. 12) or ``"axial_harmonic"``
    (Fig. 13); ``signals`` overrides the panels (default: x, alpha, Fx_out, Mx_out for
    the imbalances; z, Fz_out for the axial force); ``note`` is a second title line
    (e.g. that the actuators' limit is not applied). Returns the figure.
    """
    if case not in _CASE_SIGNALS:
        raise ValueError(f"case must be one of {', '.join(_CASE_SIGNALS)}, got {case!r}")
    resp = result.responses[case]
    title = f"{resp.description}; {_gain_text(result)}"
    return _time_panels(resp, _CASE_SIGNALS[case] if signals is None else signals,
                        title if note is None else f"{title}\n{note}", fig)


def plot_response(
    response: ControlledResponse,
    *,
    signals: tuple[str, ...] | None = None,
    title: str | None = None,
    fig: Any = None,
) -> Any:
    """One record without and with control: time panels of ``signals`` (default by the
    record's name, else the outputs at O it holds), or for an impulse record (with
    spectra) the forces at O over time and their spectra. Returns the figure."""
    text = response.description if title is None else title
    if response.frequencies_hz is not None and signals is None:
        return _impulse_panels(response, IMPULSE_SPECTRUM_MAX_HZ, text, fig)
    default = _CASE_SIGNALS.get(response.name,
                                tuple(n for n in _AT_O if n in response.open_loop))
    return _time_panels(response, default if signals is None else signals, text, fig)


def _time_panels(resp: ControlledResponse, names: tuple[str, ...], title: str,
                 fig: Any) -> Any:
    fig = _figure(fig, (9.0, 2.2 * len(names) + 0.6))
    axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    zero = zero_by_symmetry(resp, names)
    for ax, name in zip(axes, names, strict=True):
        label, scale = _label(name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if name in zero:
            _zero_note(ax, name)
            continue
        _open_closed_band(ax, resp, name, scale)
    # on an envelope's log axis the uncontrolled line runs along the top: the legend
    # goes between the two lines
    logs = axes[0].get_yscale() == "log"
    axes[0].legend(fontsize=8, loc="center right" if logs else "upper right")
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(float(resp.t[0]), float(resp.t[-1]))
    _suptitle(fig, title)
    return fig


def plot_impulse(
    result: ActiveControlResult,
    *,
    axis: str = "x",
    frequency_max_hz: float = IMPULSE_SPECTRUM_MAX_HZ,
    fig: Any = None,
) -> Any:
    """Impulse response at node 1 (Figs. 14-15): forces at O over time (top row), their
    amplitude spectra on a log scale up to ``frequency_max_hz`` (middle row), and the
    node-1 displacements x, y, z and the actuator voltages (bottom row), without and with
    control. A channel zero by symmetry (e.g. Fx, Fy of an axial impulse) gets no panel;
    the title names it.

    ``axis``: ``"x"`` (radial impulse, Fig. 14) or ``"z"`` (axial, Fig. 15). Returns the
    figure.
    """
    key = f"impulse_{axis}"
    if key not in result.responses:
        raise ValueError(f"axis must be 'x' or 'z', got {axis!r}")
    resp: ControlledResponse = result.responses[key]
    return _impulse_panels(resp, frequency_max_hz, f"{resp.description}; "
                           f"{_gain_text(result)}", fig)


def _impulse_panels(resp: ControlledResponse, frequency_max_hz: float, title: str,
                    fig: Any) -> Any:
    """Forces at O over time (top row) and their amplitude spectra (middle row), the
    wheel CoM's displacements and the actuator voltages (bottom row); a channel zero by
    symmetry (:func:`zero_by_symmetry`) gets no panel, and the figure names it."""
    f = resp.frequencies_hz
    assert f is not None  # impulse responses always carry spectra
    forces_all = tuple(n for n in _AT_O[:3] if n in resp.open_loop)
    moves_all = tuple(n for n in ("x", "y", "z") if n in resp.open_loop)
    if not forces_all:
        raise ValueError(f"impulse record {resp.name!r} holds no force at O "
                         f"(signals: {', '.join(resp.open_loop)})")
    zero = zero_by_symmetry(resp, forces_all) + zero_by_symmetry(resp, moves_all)
    forces = [n for n in forces_all if n not in zero]
    if not forces:  # every force at round-off: draw the first, and do not call it zero
        forces = [forces_all[0]]
        zero = [n for n in zero if n != forces_all[0]]
    moves = [n for n in moves_all if n not in zero]
    bottom = len(moves) + 1  # the voltages last
    fig = _figure(fig, (4.0 * max(len(forces), bottom), 8.5))
    grid = fig.add_gridspec(3, 1, hspace=0.45)
    band = f <= frequency_max_hz
    floor = 1e-18  # log axis: exact zeros drawn at the floor
    upper = grid[0:2, :].subgridspec(2, len(forces), wspace=0.3, hspace=0.45)
    lower = grid[2, :].subgridspec(1, bottom, wspace=0.35)
    tops = []
    for j, name in enumerate(forces):
        top, mid = fig.add_subplot(upper[0, j]), fig.add_subplot(upper[1, j])
        top.set_ylabel(_label(name)[0])
        mid.set_ylabel(f"{_label(name)[0].rsplit(' [', 1)[0]} amplitude [N]")
        _open_closed(top, resp, name, 1.0)
        mid.semilogy(f[band], np.maximum(resp.spectra_open[name][band], floor), **_OPEN)
        mid.semilogy(f[band], np.maximum(resp.spectra_closed[name][band], floor), **_CLOSED)
        mid.set_xlabel("frequency [Hz]")
        mid.set_xlim(0.0, frequency_max_hz)
        mid.grid(True, alpha=0.3, which="both")
        tops.append(top)
    for j, name in enumerate(moves):
        ax = fig.add_subplot(lower[0, j])
        label, scale = _label(name)
        ax.set_ylabel(label)
        _open_closed(ax, resp, name, scale)
    _actuator_voltages(fig.add_subplot(lower[0, bottom - 1]), resp)
    tops[0].legend(fontsize=8, loc="upper right")
    if zero:
        words = "; ".join(_label(n)[0].rsplit(" [", 1)[0] for n in zero)
        title += f"\nzero by symmetry (round-off, not drawn): {words}"
    _suptitle(fig, title)
    return fig


def _open_closed_band(ax: Any, resp: ControlledResponse, name: str, scale: float) -> None:
    """Without and with control; a long record (more than :data:`ENVELOPE_CYCLES`
    cycles, a solid band on screen) as its amplitude envelope, the largest ``|y|`` over
    spans of about two cycles, on a logarithmic axis (so a controlled amplitude of a few
    per cent of the uncontrolled one still reads), from :data:`ENVELOPE_DECADES` below
    the smaller steady amplitude; the steady amplitude of each (the largest ``|y|`` over
    the last tenth of the record) is written in the panel."""
    y_open = scale * resp.signal(name, controlled=False)
    cycles = _cycles(resp.t, y_open)
    if cycles <= ENVELOPE_CYCLES:
        ax.plot(resp.t, y_open, **_OPEN)
        ax.plot(resp.t, scale * resp.signal(name, controlled=True), **_CLOSED)
        return
    text, steady, top = [], [], 0.0
    for style, controlled in ((_OPEN, False), (_CLOSED, True)):
        y = scale * resp.signal(name, controlled=controlled)
        tc, _, hi = _envelope(resp.t, np.abs(y), max(cycles, _cycles(resp.t, y)))
        ax.plot(tc, np.where(hi > 0.0, hi, np.nan), color=style["color"], linewidth=1.4,
                label=f"{style['label']} (envelope of |y|)")
        amplitude = scale * resp.steady_amplitude(name, controlled=controlled)
        steady.append(amplitude)
        top = max(top, float(np.max(hi)))
        text.append(f"{style['label']}: {amplitude:.3g}")
    ax.set_yscale("log")
    low = min(v for v in steady if v > 0.0) if any(v > 0.0 for v in steady) else top
    if top > 0.0:
        ax.set_ylim(low * 10.0 ** -ENVELOPE_DECADES, 2.0 * top)
    label = _label(name)[0]
    unit = label.rsplit("[", 1)[-1].rstrip("]")
    ax.set_ylabel(f"|{label.rsplit(' [', 1)[0]}| [{unit}]")
    ax.text(0.99, 0.04, "steady amplitude " + ", ".join(text) + f" {unit}",
            transform=ax.transAxes, fontsize=8, ha="right",
            bbox={"facecolor": "white", "alpha": 0.8, "linewidth": 0})


def _open_closed(ax: Any, resp: ControlledResponse, name: str, scale: float) -> None:
    ax.plot(resp.t, scale * resp.signal(name, controlled=False), **_OPEN)
    ax.plot(resp.t, scale * resp.signal(name, controlled=True), **_CLOSED)
    ax.set_xlabel("time [s]")
    ax.set_xlim(float(resp.t[0]), float(resp.t[-1]))
    ax.grid(True, alpha=0.3)


def _actuator_voltages(ax: Any, resp: ControlledResponse) -> None:
    """Controlled actuator voltages, one line per group of equal ones (zero without
    control)."""
    va = [n for n in resp.closed_loop if n.startswith("Va_")]
    if not va:
        ax.text(0.5, 0.5, "no actuators", transform=ax.transAxes, ha="center")
        return
    V = np.column_stack([resp.closed_loop[n] for n in va])
    groups = _distinct_columns(V)
    if len(groups) > MAX_VOLTAGE_LINES:  # too many to tell apart: the largest and a bound
        big = int(np.argmax(np.max(np.abs(V), axis=0)))
        bound = np.max(np.abs(V), axis=1)
        # a polygon of every sample (40 000 vertices, 1 MB of SVG): rasterized in the
        # vector formats, the PNG the same
        ax.fill_between(resp.t, -bound, bound, color="0.85", linewidth=0, rasterized=True,
                        label=f"largest |Va| of the {len(va)} loops")
        ax.plot(resp.t, V[:, big], color="tab:purple", linewidth=0.8,
                label=f"largest loop: {loop_label(va[big][3:])}")
    else:
        for grp in groups:
            ax.plot(resp.t, V[:, grp[0]], linewidth=0.8,
                    label=_loops_label([va[k][3:] for k in grp]))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("actuator voltage with control [V]")
    ax.set_xlim(float(resp.t[0]), float(resp.t[-1]))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, loc="upper right")


