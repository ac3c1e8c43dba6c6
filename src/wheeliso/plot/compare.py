"""The overlays of a comparison (:mod:`wheeliso.pipeline.compare`): the force at O against
the hard mount per design, and the designs' Campbell diagrams, one colour per design."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.plot.style import fixed_figure
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.pipeline.compare import Comparison

__all__ = ["DESIGN_COLOURS", "plot_compare_campbell", "plot_compare_transmissibility"]

#: One colour per design, in order (matplotlib's tab10: distinct, colour-blind aware).
DESIGN_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple",
                  "tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan")
#: Line style per design beside its colour, so the curves stay apart in grey print.
_STYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1)), "-", "--", "-.", ":")


def _axes(ax: Any) -> Any:
    return ax if ax is not None else fixed_figure((8.0, 5.0), top=0.5).add_subplot()


def _label(name: str) -> str:
    """A design's name as legend text (a ``$`` is text, not mathtext)."""
    return name.replace("$", r"\$")


def _ranges(ax: Any, comparison: Comparison, *, hz: bool) -> list[tuple[Any, str]]:
    """Each design's working range of ``|Omega|``: one shaded band when all ranges are
    equal, else a bar in each design's colour along the bottom; returns the legend entry
    of the bars (none for the band: it is labelled)."""
    from matplotlib.patches import Patch

    ranges = [c.speed_range for c in comparison.columns]
    scale = (lambda w: w / (2 * math.pi)) if hz else (lambda w: float(to_rpm(w)))
    if all(r == ranges[0] for r in ranges):
        lo, hi = ranges[0]
        ax.axvspan(scale(lo), scale(hi), color="0.5", alpha=0.12,
                   label="working speed range (every design)")
        return []
    n = len(ranges)
    for i, (lo, hi) in enumerate(ranges):
        ax.axvspan(scale(lo), scale(hi), ymin=i / n * 0.06, ymax=(i + 1) / n * 0.06,
                   color=DESIGN_COLOURS[i], alpha=0.6)
    return [(Patch(color="0.5", alpha=0.6), "working range of each design (bar, its colour)")]


def _legend(ax: Any, extra: list[tuple[Any, str]], loc: str) -> None:
    handles, labels = ax.get_legend_handles_labels()
    ax.legend([*handles, *(h for h, _ in extra)], [*labels, *(t for _, t in extra)],
              fontsize=7, loc=loc)


def plot_compare_transmissibility(comparison: Comparison, ax: Any = None, *,
                                  log: bool = True) -> Any:
    """The in-plane force resultant at O over the hard mount's (the same load, the wheel
    bolted at O), per design, against the spin frequency ``|Omega| / 2 pi`` [Hz] (the
    frequency of the imbalance, order 1), over each design's sweep; 1 (no isolation)
    dashed, the working ranges marked. Returns the axes."""
    ax = _axes(ax)
    ax.axhline(1.0, color="black", linestyle="--", linewidth=1.0,
               label="1: hard mount (no isolation)")
    top = 0.0
    for i, c in enumerate(comparison.columns):
        ratio = np.full(c.force_out.shape, np.nan)
        np.divide(c.force_out, c.force_hard, out=ratio, where=c.force_hard > 0)
        f = np.abs(c.speeds) / (2 * math.pi)
        order = np.argsort(f, kind="stable")
        label = _label(c.name)
        if not np.any(c.force_hard > 0):  # a pure moment: named, with nothing drawn
            label += ": no hard-mount force to divide by (not drawn)"
        ax.plot(f[order], np.where(ratio > 0, ratio, np.nan)[order], color=DESIGN_COLOURS[i],
                linestyle=_STYLES[i], linewidth=1.6, label=label)
        top = max(top, float(f.max()))
    extra = _ranges(ax, comparison, hz=True)
    _legend(ax, extra, "best")
    if log:
        ax.set_yscale("log")
    ax.set_xlim(0.0, top)
    ax.set_xlabel("spin frequency |Omega| / 2 pi [Hz] (the frequency of order 1)")
    ax.set_ylabel("force at O over the hard mount's [-]")
    ax.set_title(f"transmissibility of the force at O ({comparison.disturbance} "
                 "disturbance)")
    ax.grid(True, alpha=0.3, which="both")
    return ax


def plot_compare_campbell(comparison: Comparison, ax: Any = None) -> Any:
    """Every design's Campbell branches (with the gyroscopic term) in its colour, the line
    ``omega = |Omega|`` in black and the other order lines of the crossings thin and grey,
    the critical speeds marked in the design's colour (filled: excited by a disturbance;
    open: not), over the designs' sweeps. The view reaches 1.15 times the higher of the
    line ``omega = |Omega|`` at the top speed and the highest excited crossing. Returns
    the axes."""
    ax = _axes(ax)
    x_top = max(float(to_rpm(np.max(c.campbell_speeds))) for c in comparison.columns)
    x_low = min(float(to_rpm(np.min(c.campbell_speeds))) for c in comparison.columns)
    excited = [x.frequency_hz for c in comparison.columns for x in c.critical if x.excited_by]
    f_max = 1.15 * max([max(abs(x_low), x_top) / 60.0, *excited])
    for i, c in enumerate(comparison.columns):
        x = np.asarray(to_rpm(c.campbell_speeds), dtype=float)
        for b in range(c.campbell_hz.shape[1]):
            if np.nanmin(c.campbell_hz[:, b]) > f_max:
                continue
            ax.plot(x, c.campbell_hz[:, b], color=DESIGN_COLOURS[i], linestyle=_STYLES[i],
                    linewidth=1.1, label=_label(c.name) if b == 0 else None)
        for filled in (True, False):
            pts = [(float(to_rpm(x.speed)), x.frequency_hz) for x in c.critical
                   if bool(x.excited_by) == filled and x.frequency_hz <= f_max]
            if pts:
                ax.plot(*zip(*pts, strict=True), marker="o", markersize=7, linestyle="none",
                        markeredgecolor=DESIGN_COLOURS[i],
                        markerfacecolor=DESIGN_COLOURS[i] if filled else "none")
    for filled, text in ((True, "critical speed, excited (filled)"),
                         (False, "crossing no disturbance excites (open)")):
        ax.plot([], [], marker="o", markersize=7, linestyle="none", markeredgecolor="0.3",
                markerfacecolor="0.3" if filled else "none", label=text)
    xs = np.array([x_low, 0.0, x_top]) if x_low < 0 else np.array([x_low, x_top])
    others = sorted({x.order for c in comparison.columns for x in c.critical} - {1.0})
    for k in others:
        ax.plot(xs, k * np.abs(xs) / 60.0, color="0.6", linewidth=0.6,
                label=(f"omega = k |Omega|, k = {', '.join(f'{o:g}' for o in others)}"
                       if len(others) <= 4 else
                       f"omega = k |Omega|, {len(others)} orders from {others[0]:g} to "
                       f"{others[-1]:g}") if k == others[0] else None)
    ax.plot(xs, np.abs(xs) / 60.0, color="black", linewidth=1.0, label="omega = |Omega|")
    extra = _ranges(ax, comparison, hz=False)
    ax.set_xlim(x_low, x_top)
    ax.set_ylim(0.0, f_max)
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title("Campbell diagrams overlaid, one colour per design")
    ax.grid(True, alpha=0.3)
    _legend(ax, extra, "upper left")
    return ax
