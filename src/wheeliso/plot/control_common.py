"""What the figures of the active-control study share: signal axes and labels, loop names,
envelopes of long records, the styles without and with control (:mod:`wheeliso.plot.control`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from wheeliso.control.study.results import (
        ActiveControlResult,
        ControlledResponse,
    )

__all__ = ["SIGNAL_AXES"]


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
