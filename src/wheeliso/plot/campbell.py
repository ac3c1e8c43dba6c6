"""Campbell diagram figure."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.plot.style import MODE_STYLE, new_axes
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.campbell import CampbellResult
    from wheeliso.analysis.critical import CriticalSpeed


def plot_campbell(
    result: CampbellResult,
    ax: Any = None,
    *,
    critical: Sequence[CriticalSpeed] = (),
    speed_range: tuple[float, float] | None = None,
    orders: Sequence[float] = (1,),
    title: str | None = None,
    speed_max: float | None = None,
    frequency_max_hz: float | None = None,
    legend: str | None = "upper left",
) -> Any:
    """Draw natural frequency [Hz] versus spin speed [rpm].

    Branches are styled by whirl direction / mode type; the lines ``omega = k Omega``
    are drawn for ``orders`` (whole or fractional): ``k = 1`` in black, the others thin
    and grey, each labelled with its ``k`` where it leaves the view (labels that would
    overlap a neighbour's are left out; the legend lists the orders). Critical speeds
    are marked (filled: excited by a disturbance, ``CriticalSpeed.excitations``, or by
    imbalance when never marked;
    open: not) and the working range ``speed_range`` [rad/s] of ``|Omega|`` is shaded.
    Excited ones are annotated with their speed, those on ``k = 1`` first, unless the
    text would overlap an earlier one. ``speed_max`` [rad/s] and ``frequency_max_hz``
    crop the view (default: the whole grid, and every branch's range). ``legend`` is the
    legend's ``loc``, or ``None`` for none (e.g. one legend for a figure of several).
    """
    ax = new_axes(ax)
    x = np.asarray(to_rpm(result.speeds))
    f = result.frequencies_hz
    x_max = float(x[-1]) if speed_max is None else float(to_rpm(speed_max))
    f_max = 1.05 * float(np.nanmax(f)) if frequency_max_hz is None else frequency_max_hz
    in_x = x <= x_max
    seen: set[str] = set()
    drawn = with_gaps(f, x)
    for b, label in enumerate(result.labels):
        colour, style, text = MODE_STYLE.get(label, ("black", "-", label))
        visible = bool(np.any(f[in_x, b] <= f_max))  # the legend lists what is in view
        ax.plot(x, drawn[:, b], color=colour, linestyle=style, linewidth=1.6,
                label=text if visible and label not in seen else None)
        if visible:
            seen.add(label)
    _branch_labels(ax, x, f, result.labels, x_max, f_max)
    _order_lines(ax, x, orders, x_max, f_max)
    if speed_range is not None:
        lo, hi = (float(to_rpm(v)) for v in speed_range)
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.12,
                   label="working speed range" if lo < x_max else None)
    _critical_markers(ax, [c for c in critical
                           if float(to_rpm(c.speed)) <= x_max and c.frequency_hz <= f_max])
    _annotate_critical(ax, [c for c in critical if _excited(c)], (float(x[0]), x_max), f_max)
    ax.set_xlim(float(x[0]), x_max)
    ax.set_ylim(0.0, f_max)
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(title or f"Campbell diagram: {result.system_name}")
    ax.grid(True, alpha=0.3)
    if legend is not None:
        ax.legend(fontsize=8, loc=legend)
    return ax


#: A label whose point is above this fraction of the view's height is kept off the top
#: edge (a branch leaving through the top: right of its exit; an order line's end at the
#: top-right corner: just outside the frame).
_TOP_BAND = 0.93

#: Short names of the branches by mode type, numbered by type ("1F", "2B"; "axial").
_SHORT = {"forward": "F", "backward": "B", "radial": "R", "axial_translation": "axial",
          "axial_rotation": "rotation", "local": "local"}


def branch_short_labels(labels: Sequence[str]) -> list[str]:
    """A short name per branch, in branch order: forward and backward whirls and radial
    modes numbered by type in that order ("1F", "1B", "2F", ...), the others by type
    ("axial", "rotation"), numbered only when a type occurs more than once."""
    count: dict[str, int] = {}
    total = {t: list(labels).count(t) for t in set(labels)}
    out = []
    for t in labels:
        count[t] = count.get(t, 0) + 1
        short = _SHORT.get(t, t)
        if t in ("forward", "backward", "radial"):
            out.append(f"{count[t]}{short}")
        else:
            out.append(f"{short} {count[t]}" if total[t] > 1 else short)
    return out


def with_gaps(f: np.ndarray, rpm: np.ndarray) -> np.ndarray:
    """Branches ``f`` [Hz], shape (N,) or (N, branches), over speeds ``rpm`` with a gap
    where one jumps (the kept modes changed there, e.g. a free structure's nutation mode
    turning oscillatory: :func:`wheeliso.analysis.critical.jumps`), drawn as no vertical
    line."""
    from wheeliso.analysis.critical import jumps

    out = np.array(f, dtype=float)
    out[1:][jumps(out, np.asarray(rpm, dtype=float) / 60.0)] = np.nan
    return out


def _branch_labels(ax: Any, x: np.ndarray, f: np.ndarray, labels: Sequence[str],
                   x_max: float, f_max: float) -> None:
    """Each branch's short name above it where it leaves the view, or further left along
    it (at 3/4, 1/2, 1/4 of its part in view) where a neighbour's name is there."""
    kept: list[tuple[float, float]] = []
    span = max(x_max - float(x[0]), 1e-300)
    for b, short in enumerate(branch_short_labels(labels)):
        inside = np.flatnonzero((x <= x_max) & (f[:, b] <= f_max))
        if inside.size == 0:
            continue
        for frac in (1.0, 0.75, 0.5, 0.25):
            j = int(inside[max(0, int(round(frac * inside.size)) - 1)])
            u, v = (x[j] - x[0]) / span, f[j, b] / f_max
            if not any(abs(u - a) < 0.06 and abs(v - c) < 0.035 for a, c in kept):
                kept.append((u, v))
                # leaving through the top: right of the exit, below the frame's edge
                # (the rising branch is left of it); else above the branch, left of it
                top = v > _TOP_BAND and frac == 1.0 and f[j, b] >= 0.99 * f_max
                ax.annotate(short, (float(x[j]), float(f[j, b])),
                            ha="left" if top else "right", va="top" if top else "bottom",
                            fontsize=7, color=MODE_STYLE.get(labels[b], ("black",))[0],
                            textcoords="offset points", xytext=(3, -2) if top else (-3, 2))
                break


def _critical_markers(ax: Any, shown: Sequence[CriticalSpeed]) -> None:
    """The crossings ``shown`` as circles, filled where excited: one line of markers a
    kind (the same circles as one a crossing, a tenth of the drawing on a harmonic
    table's many crossings), the kind met first drawn and listed first."""
    kinds = sorted({_excited(c) for c in shown}, key=lambda k: _first(shown, k))
    for filled in kinds:
        mine = [c for c in shown if _excited(c) == filled]
        ax.plot([float(to_rpm(c.speed)) for c in mine], [c.frequency_hz for c in mine],
                marker="o", markersize=7, markerfacecolor="black" if filled else "none",
                markeredgecolor="black", linestyle="none",
                label="critical speed (excited)" if filled else "crossing, not excited")


def _excited(c: CriticalSpeed) -> bool:
    return bool(c.excitations) or c.excited_by_imbalance


def _first(critical: Sequence[CriticalSpeed], filled: bool) -> int:
    for i, c in enumerate(critical):
        if _excited(c) == filled:
            return i
    return -1


#: Smallest distances (axes fraction, x and y) between two speed annotations.
_ANNOTATION_GAP = (0.09, 0.045)


def _annotate_critical(ax: Any, excited: Sequence[CriticalSpeed], xlim: tuple[float, float],
                       f_max: float) -> None:
    """Each excited crossing's speed beside it, order 1 first, none over another."""
    span = max(xlim[1] - xlim[0], 1e-300)
    kept: list[tuple[float, float]] = []
    for c in sorted(excited, key=lambda c: (c.order != 1.0, c.order, c.speed)):
        r = float(to_rpm(c.speed))
        u, v = (r - xlim[0]) / span, c.frequency_hz / f_max
        if not (0.0 <= u <= 1.0 and 0.0 <= v <= 1.0) or any(
                abs(u - a) < _ANNOTATION_GAP[0] and abs(v - b) < _ANNOTATION_GAP[1]
                for a, b in kept):
            continue
        kept.append((u, v))
        ax.annotate(f"{r:.0f} rpm", (r, c.frequency_hz), textcoords="offset points",
                    xytext=(6, -12), fontsize=8)


#: Font size of the order labels [pt], and the smallest gap between two of them [pt].
_LABEL_PT, _LABEL_GAP_PT = 7.0, 4.0
#: Orders the legend entry of the lines omega = k Omega lists by value, at most.
_LISTED_ORDERS = 8


def _order_text(orders: list[float]) -> str:
    """The legend entry of the grey order lines: ``k = 2, 3, 3.88, ...`` (four a line,
    narrow enough for the legend beside the views)."""
    shown = [f"{k:g}" for k in orders[:_LISTED_ORDERS]]
    if len(orders) > _LISTED_ORDERS:
        shown.append(f"... ({len(orders)} orders)")
    lines = [", ".join(shown[i:i + 4]) for i in range(0, len(shown), 4)]
    return "\u03c9 = k \u03a9, k = " + ",\n    ".join(lines)


def _order_lines(ax: Any, x: np.ndarray, orders: Sequence[float], x_max: float,
                 f_max: float) -> None:
    """The lines ``omega = k Omega`` [Hz over rpm], each labelled with ``k`` at the edge
    of the view ``[x[0], x_max] x [0, f_max]`` where it leaves it, unless the label would
    overlap a neighbour's (the legend lists the orders). Labels are measured in points
    from their characters (about 0.64 em each, a digit in DejaVu Sans) and the axes'
    size in the figure; the lowest orders are placed first."""
    x0 = float(x[0])
    span = max(x_max - x0, 1e-300)
    others = sorted(float(v) for v in orders if float(v) != 1.0)
    grey_label: str | None = _order_text(others) if others else None
    labels: list[tuple[str, float, tuple[float, float], float]] = []
    for k in sorted(float(v) for v in orders):
        if k == 1.0:
            ax.plot(x, np.abs(x) / 60.0, color="black", linewidth=1.0,
                    label="\u03c9 = \u03a9")
        else:
            ax.plot(x, k * np.abs(x) / 60.0, color="0.6", linewidth=0.6, label=grey_label)
            grey_label = None
        x_top = 60.0 * f_max / k  # where the line meets the top of the view
        if x_top <= x_max and (x_top - x0) / span < _TOP_BAND:
            labels.append(("top", (x_top - x0) / span, (x_top, f_max), k))
        elif x_top <= x_max:  # through the top-right corner: labelled as at the right edge
            labels.append(("right", 1.0, (x_top, f_max), k))
        else:
            labels.append(("right", k * x_max / 60.0 / f_max, (x_max, k * x_max / 60.0), k))
    box = ax.get_position()
    width_pt, height_pt = (72.0 * box.width * ax.figure.get_figwidth(),
                           72.0 * box.height * ax.figure.get_figheight())
    # top edge: right-aligned labels side by side, from the right (lowest k) leftwards
    left = np.inf
    for _, pos, xy, k in sorted((lab for lab in labels if lab[0] == "top"),
                                key=lambda lab: -lab[1]):
        right_pt = pos * width_pt - 2.0
        if pos < 0.0 or right_pt > left - _LABEL_GAP_PT:
            continue  # outside the view, or on a neighbour's label
        left = right_pt - 0.64 * _LABEL_PT * len(f"{k:g}")
        ax.annotate(f"{k:g}", xy, ha="right", va="top", fontsize=_LABEL_PT, color="0.3",
                    textcoords="offset points", xytext=(-2, -1))
    # right edge: labels stacked upwards from the lowest
    top = -np.inf
    for _, pos, xy, k in sorted((lab for lab in labels if lab[0] == "right"),
                                key=lambda lab: (lab[1], lab[3])):  # lowest k first
        bottom_pt = pos * height_pt + 1.0
        if pos < 0.0 or bottom_pt < top + _LABEL_GAP_PT:
            continue
        top = bottom_pt + _LABEL_PT
        high = pos > _TOP_BAND  # the top corner: just outside the frame, right of it
        ax.annotate(f"{k:g}", xy, ha="left" if high else "right",
                    va="top" if high else "bottom", fontsize=_LABEL_PT, color="0.3",
                    textcoords="offset points", xytext=(2, 0) if high else (-2, 1),
                    annotation_clip=False)
