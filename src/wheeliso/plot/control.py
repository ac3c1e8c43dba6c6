"""Figures of the active-control study (Zhou & Li 2012, Figs. 11-16).

The result types of :mod:`wheeliso.control.study.results` delegate their ``.plot()`` here:
:func:`plot_response` (a :class:`~wheeliso.control.study.results.ControlledResponse`: time
panels, impulses with their spectra), :func:`plot_gain_curves` (a ``GainStudy``),
:func:`plot_steady_amplitudes` and :func:`plot_damping_table` (on an ``ax``). The
``plot_time_responses``, ``plot_impulse`` and ``plot_gain_study`` functions take the
whole :class:`~wheeliso.control.study.results.ActiveControlResult`. Each takes an optional
``fig`` (a :class:`matplotlib.figure.Figure`; a new one is made when ``None``) or ``ax``,
draws on it and returns it. No pyplot, no global state; matplotlib is imported only here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.analysis.modal import mode_type_name
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.study.results import (
        ActiveControlResult,
        ControlledResponse,
        DampingRow,
        GainStudy,
        SteadyAmplitudes,
    )

__all__ = ["plot_time_responses", "plot_impulse", "plot_gain_study", "plot_response",
           "plot_gain_curves", "plot_steady_amplitudes", "plot_damping_table", "SIGNAL_AXES"]

#: signal -> (axis label, scale from SI to the plotted unit).
SIGNAL_AXES: dict[str, tuple[str, float]] = {
    "x": ("wheel CoM, x [um]", 1e6),
    "y": ("wheel CoM, y [um]", 1e6),
    "z": ("wheel CoM, z [um]", 1e6),
    "alpha": ("wheel tilt about x [mrad]", 1e3),
    "beta": ("wheel tilt about y [mrad]", 1e3),
    "gamma": ("wheel axial rotation about z [mrad]", 1e3),
    "Fx_out": ("force Fx at O [N]", 1.0),
    "Fy_out": ("force Fy at O [N]", 1.0),
    "Fz_out": ("force Fz at O [N]", 1.0),
    "Mx_out": ("moment Mx at O [N m]", 1.0),
    "My_out": ("moment My at O [N m]", 1.0),
    "Mz_out": ("moment Mz at O [N m]", 1.0),
}

#: Signals compared with each other for "zero by symmetry": one scale per kind.
_KINDS = {"force": ("Fx_out", "Fy_out", "Fz_out"), "moment": ("Mx_out", "My_out", "Mz_out"),
          "translation": ("x", "y", "z"), "rotation": ("alpha", "beta", "gamma")}
#: Segment of a folded beam -> its plain name (:data:`wheeliso.control.VERTICAL_SEGMENTS`).
_SEGMENT_NAMES = {1: "inner horizontal beam lh1", 2: "first vertical beam lv1",
                  3: "middle horizontal beam lh2", 4: "second vertical beam lv2",
                  5: "outer horizontal beam lh3"}
#: Voltage traces drawn one by one at most; more are drawn as the largest loop's trace
#: inside the band of the largest ``|Va|`` of all loops.
MAX_VOLTAGE_LINES = 4
#: Decades shown below the smaller steady amplitude on an envelope's log axis (the
#: record's start from rest, below that, leaves the view at the bottom).
ENVELOPE_DECADES = 1.0
#: A record is drawn as its envelope when it holds more cycles than this.
ENVELOPE_CYCLES = 60

#: Outputs at O drawn by default (forces and moments).
_AT_O = ("Fx_out", "Fy_out", "Fz_out", "Mx_out", "My_out", "Mz_out")

#: Panels per time-response case (Figs. 11-13).
_CASE_SIGNALS = {
    "static": ("x", "alpha", "Fx_out", "Mx_out"),
    "dynamic": ("x", "alpha", "Fx_out", "Mx_out"),
    "axial_harmonic": ("z", "Fz_out"),
}

#: Upper end of the impulse spectra [Hz]: w4 (~55 Hz at 3000 rpm) stays in view.
IMPULSE_SPECTRUM_MAX_HZ = 100.0

_OPEN = {"color": "tab:gray", "linewidth": 0.8, "label": "without control"}
_CLOSED = {"color": "tab:red", "linewidth": 0.9, "label": "with control"}


def _figure(fig: Any, size: tuple[float, float]) -> Any:
    if fig is not None:
        return fig
    from wheeliso.plot.style import fixed_figure

    return fixed_figure(size)


def _suptitle(fig: Any, title: str) -> None:
    """``title`` over ``fig``, each line wrapped to the figure's width (about 11
    characters an inch at 10 pt), so a long load description is never cut."""
    import textwrap

    width = max(40, int(11 * fig.get_figwidth()))
    fig.suptitle("\n".join(textwrap.fill(line, width) for line in title.split("\n")),
                 fontsize=10)


def _label(name: str) -> tuple[str, float]:
    if name in SIGNAL_AXES:
        return SIGNAL_AXES[name]
    return (f"{name} [V]", 1.0) if name.startswith(("Va_", "Vs_")) else (name, 1.0)


def loop_label(name: str) -> str:
    """Plain words for a piezo loop ``b<k>_s<j>`` (fold ``k + 1``, segment ``j``):
    ``"b0_s2"`` -> ``"fold 1, first vertical beam lv1"``; other names as given."""
    import re

    m = re.fullmatch(r"b(\d+)_s(\d+)", name)
    if m is None:
        return name
    seg = int(m.group(2))
    return f"fold {int(m.group(1)) + 1}, {_SEGMENT_NAMES.get(seg, f'segment {seg}')}"


def _loops_label(names: list[str]) -> str:
    """Plain words for a group of loops with equal voltages: one segment on several folds
    is ``"first vertical beam lv1, folds 1-4"``."""
    import re

    parsed = [re.fullmatch(r"b(\d+)_s(\d+)", n) for n in names]
    if len(names) < 2 or any(m is None for m in parsed):
        return "; ".join(loop_label(n) for n in names)
    segs = {int(m.group(2)) for m in parsed if m is not None}
    folds = sorted(int(m.group(1)) + 1 for m in parsed if m is not None)
    if len(segs) != 1:
        return "; ".join(loop_label(n) for n in names)
    seg = segs.pop()
    run = folds == list(range(folds[0], folds[-1] + 1))
    which = f"{folds[0]}-{folds[-1]}" if run else ", ".join(map(str, folds))
    return f"{_SEGMENT_NAMES.get(seg, f'segment {seg}')}, folds {which}"


def zero_by_symmetry(resp: ControlledResponse, names: tuple[str, ...],
                     rtol: float | None = None) -> list[str]:
    """Of ``names``, the signals of ``resp`` that are zero by symmetry: their largest
    magnitude, without and with control, is at most ``rtol`` times the largest of the
    signals of the same kind (forces at O, moments at O, translations, rotations of the
    wheel) in ``resp``. ``rtol`` defaults to the report's round-off rule
    :data:`wheeliso.io.reports.summary.ROUNDOFF_RTOL`; voltages are never zero by symmetry here.
    """
    if rtol is None:
        from wheeliso.io.reports.summary import ROUNDOFF_RTOL

        rtol = ROUNDOFF_RTOL

    def peak(n: str) -> float:
        return max(float(np.max(np.abs(resp.signal(n, controlled=c)))) for c in (False, True))

    zero = []
    for name in names:
        kind = next((k for k in _KINDS.values() if name in k), None)
        if kind is None:
            continue
        scale = max(peak(n) for n in kind if n in resp.open_loop)
        if scale > 0.0 and peak(name) <= rtol * scale:
            zero.append(name)
    return zero


def _zero_note(ax: Any, name: str) -> None:
    label = _label(name)[0].rsplit(" [", 1)[0]
    ax.text(0.5, 0.5, f"{label}:\nzero by symmetry\n(round-off, not drawn)",
            transform=ax.transAxes, ha="center", va="center", fontsize=9, color="0.3")
    ax.set_yticks([])


def _envelope(t: Any, y: Any, cycles: int) -> tuple[Any, Any, Any]:
    """``(t, lower, upper)``: the minimum and maximum of ``y`` in equal spans of samples,
    each holding about two of its ``cycles`` (so a crest and a trough), at most 400
    spans: what a long oscillation fills on screen, drawn as a band."""
    bins = max(1, min(400, cycles // 2, len(t)))
    edges = np.linspace(0, len(t), bins + 1).astype(int)
    spans = [(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]
    tc = np.array([0.5 * (t[a] + t[b - 1]) for a, b in spans])
    return (tc, np.array([y[a:b].min() for a, b in spans]),
            np.array([y[a:b].max() for a, b in spans]))


def _cycles(t: Any, y: Any) -> int:
    """Number of oscillation cycles in ``y`` (half its sign changes)."""
    return int(np.count_nonzero(np.diff(np.signbit(y - np.mean(y)))) // 2)


def _distinct_columns(values: Any, rtol: float = 1e-6) -> list[list[int]]:
    """Group the columns of ``values`` that coincide (symmetric beams give equal
    voltages); one line per group keeps the figure readable."""
    groups: list[list[int]] = []
    scale = max(float(np.abs(values).max()), 1e-300)
    for k in range(values.shape[1]):
        for grp in groups:
            if np.abs(values[:, k] - values[:, grp[0]]).max() <= rtol * scale:
                grp.append(k)
                break
        else:
            groups.append([k])
    return groups


def _axes(ax: Any, size: tuple[float, float]) -> Any:
    if ax is not None:
        return ax
    return _figure(None, size).subplots()


def _gain_text(result: ActiveControlResult) -> str:
    return f"{result.law.describe()}, Rf = {result.settings.Rf:.3g} Ohm"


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
        ax.fill_between(resp.t, -bound, bound, color="0.85", linewidth=0,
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


def plot_gain_study(result: ActiveControlResult, *, fig: Any = None,
                    voltage_limit: float | None = None) -> Any:
    """Fig. 16: steady Fx_out amplitude (left) and actuator voltage amplitudes (right,
    one line per group of loops with equal voltages) versus the gain Gc, static
    imbalance at the evaluation speed. The chosen gain is marked, and ``voltage_limit``
    [V] (the actuators' limit, where one is stated) dashed. Returns the figure."""
    return plot_gain_curves(result.gain_study, fig=fig, voltage_limit=voltage_limit)


def plot_gain_curves(study: GainStudy, *, fig: Any = None,
                     voltage_limit: float | None = None) -> Any:
    """A :class:`~wheeliso.control.study.results.GainStudy`: Fx_out (left) and the actuator
    voltages (right) versus the gain, ``study.chosen_gain`` marked. Returns the figure."""
    gs = study
    fig = _figure(fig, (10.0, 4.0))
    ax_f, ax_v = fig.subplots(1, 2, squeeze=True)
    ax_f.plot(gs.gains, gs.Fx_out, color="tab:red", marker="o", markersize=3,
              label="force Fx at O (static imbalance)")
    ax_f.set_ylabel("steady amplitude of force Fx at O [N]")
    ax_f.set_ylim(bottom=0.0)
    styles = ("-", "--", ":", "-.")
    for k, members in enumerate(_distinct_columns(gs.actuator_voltages)):
        ax_v.plot(gs.gains, gs.actuator_voltages[:, members[0]],
                  linestyle=styles[k % len(styles)], linewidth=1.4,
                  label=_loops_label([gs.loop_names[m] for m in members]))
    ax_v.set_ylabel("actuator voltage amplitude [V]")
    if voltage_limit is not None:
        ax_v.axhline(voltage_limit, color="tab:red", linestyle="--", linewidth=1.0,
                     label=f"voltage limit {voltage_limit:.4g} V")
    ax_v.set_ylim(bottom=0.0)
    for ax in (ax_f, ax_v):
        if gs.chosen_gain is not None:
            ax.axvline(gs.chosen_gain, color="black", linewidth=0.8, linestyle=":",
                       label=f"chosen Gc = {gs.chosen_gain:g}")
        ax.set_xlabel("signal gain Gc [-]")
        ax.set_xlim(float(gs.gains[0]), float(gs.gains[-1]))
        ax.grid(True, alpha=0.3)
    ax_f.legend(fontsize=8)
    ax_v.legend(fontsize=7)
    fig.suptitle(gs.description or f"Gain study at {to_rpm(gs.speed):.0f} rpm", fontsize=10)
    return fig


def plot_steady_amplitudes(
    steady: SteadyAmplitudes, *, names: tuple[str, ...] | None = None, ax: Any = None
) -> Any:
    """Steady amplitudes without and with control, two bars per output (default the
    outputs at O; forces [N] and moments [N m] share the axis). Returns the axes."""
    shown = tuple(n for n in _AT_O if n in steady.open_loop) if names is None else names
    ax = _axes(ax, (7.0, 3.5))
    x = np.arange(len(shown))
    ax.bar(x - 0.2, [steady.open_loop[n] for n in shown], width=0.4, color="tab:gray",
           label="without control")
    ax.bar(x + 0.2, [steady.closed_loop[n] for n in shown], width=0.4, color="tab:red",
           label="with control")
    ax.set_xticks(x, shown)
    ax.set_ylabel("steady amplitude [N, N m]")
    ax.set_title(f"{steady.case} imbalance at {to_rpm(steady.speed):.0f} rpm", fontsize=10)
    ax.legend(fontsize=8)
    return ax


def plot_damping_table(rows: tuple[DampingRow, ...], *, ax: Any = None) -> Any:
    """Damping ratios of the modes of ``rows`` before and after control (bars, log
    axis). Returns the axes."""
    ax = _axes(ax, (7.0, 3.5))
    x = np.arange(len(rows))
    ax.bar(x - 0.2, [r.damping_before for r in rows], width=0.4, color="tab:gray",
           label="without control")
    ax.bar(x + 0.2, [r.damping_after for r in rows], width=0.4, color="tab:red",
           label="with control")
    ax.set_xticks(x, [f"{r.label}\n{mode_type_name(r.mode_type)}" for r in rows], fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("damping ratio [-]")
    ax.legend(fontsize=8)
    return ax
