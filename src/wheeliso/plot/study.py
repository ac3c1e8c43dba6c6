"""Figures of design studies, one per kind (``FIGURES``: kind name -> function).

- grid: the metric over two parameters (a line over one) with the boundary of the
  designs meeting every criterion, failing cells hatched, the best design marked;
- tolerance: a histogram of each criterion's value over the Monte Carlo draws with its
  limit(s) and the nominal marked (a criterion's margin with 0 marked when the table has
  no value column);
- sample: the metric against each parameter, designs meeting every criterion coloured.

Each takes ``(outcome, parameters, fig=None)`` and returns the figure; nothing computes
beyond arranging the table's columns.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from wheeliso.plot.study_optimise import plot_optimise
from wheeliso.plot.style import fixed_figure
from wheeliso.study.metrics import column_label

__all__ = ["FIGURES", "plot_grid", "plot_outcome", "plot_sample", "plot_tolerance"]

_PASS, _FAIL, _BEST = "tab:green", "tab:red", "black"


def plot_outcome(outcome: Any, parameters: Sequence[Any], fig: Any = None) -> Any:
    """The figure of ``outcome``'s kind (``outcome.figure`` or its ``kind``)."""
    return FIGURES[outcome.figure or outcome.kind](outcome, parameters, fig=fig)


def _ok(table: Any) -> np.ndarray:
    return np.asarray(table["error"] == "", dtype=bool)


def _passes(table: Any) -> np.ndarray:
    return np.asarray(table["passes_all"].to_numpy(dtype=float) == 1.0)


def plot_grid(outcome: Any, parameters: Sequence[Any], fig: Any = None) -> Any:
    """Map of ``plot_settings["metric"]`` over the first two parameters of a grid."""
    metric = outcome.plot_settings.get("metric", "")
    table = outcome.table
    fig = fig or fixed_figure((7.5, 5.4), right=1.4, top=0.8)
    ax = fig.add_subplot()
    if len(parameters) == 1:
        _grid_line(ax, table, parameters[0], metric)
    else:
        _grid_map(fig, ax, table, parameters, metric, outcome.best)
    fig.suptitle(f"Grid study: {column_label(metric)}" + ("" if len(parameters) < 3 else
                 " (other parameters at the best design's values)"), fontsize=10)
    return fig


def _grid_line(ax: Any, table: Any, p: Any, metric: str) -> None:
    t = table.sort_values(p.key)
    x, y, ok = t[p.key].to_numpy(float) * p.display_scale, t[metric].to_numpy(float), _passes(t)
    ax.plot(x, y, color="0.5", lw=1)
    ax.plot(x[ok], y[ok], "o", color=_PASS, label="meets every criterion")
    ax.plot(x[~ok], y[~ok], "x", color=_FAIL, label="fails a criterion or could not run")
    ax.set_xlabel(p.label)
    ax.set_ylabel(column_label(metric))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


def _grid_map(fig: Any, ax: Any, table: Any, parameters: Sequence[Any], metric: str,
              best: Any) -> None:
    px, py = parameters[0], parameters[1]
    t = table
    for p in parameters[2:]:  # a slice through the best design (else the first value)
        at = best[p.key] if best is not None else float(t[p.key].iloc[0])
        t = t[t[p.key] == at]
    xs, ys = np.unique(t[px.key].to_numpy(float)), np.unique(t[py.key].to_numpy(float))
    z = np.full((ys.size, xs.size), math.nan)
    ok = np.zeros((ys.size, xs.size))
    ix = np.searchsorted(xs, t[px.key].to_numpy(float))
    iy = np.searchsorted(ys, t[py.key].to_numpy(float))
    z[iy, ix] = t[metric].to_numpy(float)
    ok[iy, ix] = _passes(t)
    # drawn in the display units (mm for the key's m)
    xs, ys = xs * px.display_scale, ys * py.display_scale
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(z), shading="nearest", cmap="viridis")
    cbar = fig.colorbar(mesh, ax=ax, pad=0.02)
    cbar.set_label(column_label(metric))
    _boundary(ax, xs, ys, ok)
    if best is not None:
        ax.plot(best[px.key] * px.display_scale, best[py.key] * py.display_scale, "*",
                color=_BEST, ms=14, mfc="gold", label="best design")
    ax.set_xlabel(px.label)
    ax.set_ylabel(py.label)
    ax.legend(fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3, frameon=False)


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges around grid values (midpoints; the end cells as wide as their neighbour)."""
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5]) if v[0] == 0 else v[0] * np.array([0.95, 1.05])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _boundary(ax: Any, xs: np.ndarray, ys: np.ndarray, ok: np.ndarray) -> None:
    """Hatch the failing cells and draw the edges between passing and failing cells."""
    from matplotlib import patheffects
    from matplotlib.patches import Rectangle

    ex, ey = _edges(xs), _edges(ys)
    for i, j in zip(*np.nonzero(ok == 0), strict=True):
        ax.add_patch(Rectangle((ex[j], ey[i]), ex[j + 1] - ex[j], ey[i + 1] - ey[i],
                               fill=False, hatch="//", edgecolor="0.15", lw=0))
    segs = [([ex[j + 1]] * 2, [ey[i], ey[i + 1]]) for i in range(ok.shape[0])
            for j in range(ok.shape[1] - 1) if ok[i, j] != ok[i, j + 1]]
    segs += [([ex[j], ex[j + 1]], [ey[i + 1]] * 2) for i in range(ok.shape[0] - 1)
             for j in range(ok.shape[1]) if ok[i, j] != ok[i + 1, j]]
    outline = [patheffects.Stroke(linewidth=4.0, foreground="black"), patheffects.Normal()]
    for x, y in segs:
        ax.plot(x, y, color="white", lw=2.5, path_effects=outline)
    ax.plot([], [], color="white", lw=2.5, path_effects=outline, label="pass/fail boundary")
    ax.add_patch(Rectangle((0, 0), 0, 0, fill=False, hatch="//", edgecolor="0.15", lw=0,
                           label="fails a criterion (or could not run)"))


def plot_sample(outcome: Any, parameters: Sequence[Any], fig: Any = None) -> Any:
    """``plot_settings["metric"]`` against each parameter, one panel each."""
    metric = outcome.plot_settings.get("metric", "")
    table = outcome.table
    n = len(parameters)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig = fig or fixed_figure((3.8 * cols + 0.8, 3.0 * rows + 0.5), top=0.5, wspace=0.35,
                              hspace=0.6)
    ok, run = _passes(table), _ok(table)
    y = table[metric].to_numpy(float)
    for j, p in enumerate(parameters):
        ax = fig.add_subplot(rows, cols, j + 1)
        x = table[p.key].to_numpy(float) * p.display_scale
        ax.plot(x[run & ~ok], y[run & ~ok], ".", color=_FAIL, ms=4,
                label="fails a criterion")
        ax.plot(x[ok], y[ok], ".", color=_PASS, ms=4, label="meets every criterion")
        if outcome.best is not None:
            at = outcome.best[p.key] * p.display_scale
            ax.axvline(at, color=_BEST, lw=0.8, ls="--", label="best design")
        ax.set_xlabel(p.label)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4))
        if j % cols == 0:
            ax.set_ylabel(column_label(metric))
        ax.grid(alpha=0.3)
        if j == 0:
            ax.legend(fontsize=7)
    failed = int((~run).sum())
    fig.suptitle(f"Sample study: {column_label(metric)} over {len(table)} designs"
                 + (f" ({failed} could not be evaluated, not drawn)" if failed else ""),
                 fontsize=10)
    return fig


def _criterion_panels(table: Any) -> list[tuple[str, list[str]]]:
    """(value column, its limit columns) per criterion, else (margin column, [])."""
    panels = []
    for c in (str(c) for c in table.columns if str(c).startswith("margin_")):
        key = c.removeprefix("margin_")
        values = [str(v) for v in table.columns if str(v).startswith(f"{key}_")]
        limits = [str(v) for v in table.columns if str(v).startswith(("limit_", "limit_lo_",
                                                                     "limit_hi_"))
                  and key in str(v)]
        if values:
            panels.append((values[0], limits))
        else:
            panels.append((c, []))
    return panels


def plot_tolerance(outcome: Any, parameters: Sequence[Any], fig: Any = None) -> Any:
    """Histograms of each criterion's value over the draws, limits and nominal marked."""
    table = outcome.table
    draws, nominal = table.iloc[1:], table.iloc[0]
    panels = [(c, lim) for c, lim in _criterion_panels(table)
              if np.isfinite(draws[c].to_numpy(float)).any()]
    n = max(len(panels), 1)
    cols = min(n, 2)
    rows = math.ceil(n / cols)
    fig = fig or fixed_figure((4.2 * cols + 0.8, 2.9 * rows + 0.9), top=0.9, wspace=0.3)
    for j, (col, limits) in enumerate(panels):
        ax = fig.add_subplot(rows, cols, j + 1)
        v = draws[col].to_numpy(float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=30, color="tab:blue", alpha=0.7)
        lims = [float(np.nanmedian(draws[c].to_numpy(float))) for c in limits] or [0.0]
        unit = col.rsplit("_", 1)[-1] if limits else ""
        _mark_limits(ax, v, lims, "limit" if limits else "limit (margin 0)", unit)
        ax.axvline(float(nominal[col]), color=_BEST, ls="--", lw=1, label="nominal design")
        ax.set_xlabel(column_label(col))
        ax.set_ylabel("draws")
        ax.legend(fontsize=7)
    level = next((k.split(" interval")[0] for k in outcome.numbers if "interval, low" in k), "")
    lo = next((v for k, v in outcome.numbers.items() if "interval, low" in k), math.nan)
    hi = next((v for k, v in outcome.numbers.items() if "interval, high" in k), math.nan)
    p_all = outcome.numbers.get("pass probability, all criteria", math.nan)
    fig.suptitle(f"Tolerance study: {len(draws)} draws; every criterion met with probability "
                 f"{p_all:.3f} ({level} interval {lo:.3f} to {hi:.3f})", fontsize=10)
    return fig


def _mark_limits(ax: Any, v: np.ndarray, limits: Sequence[float], label: str,
                 unit: str = "") -> None:
    """A line at each limit near the draws; limits far outside them (more than the draws'
    spread away) are named at the panel's edge instead, so the histogram stays readable."""
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    span = max(hi - lo, 1e-12 * max(abs(lo), abs(hi), 1.0))
    left, right = lo - 0.15 * span, hi + 0.15 * span
    far: dict[bool, list[str]] = {True: [], False: []}
    drawn = False
    for x in (x for x in limits if np.isfinite(x)):
        if lo - span <= x <= hi + span:
            ax.axvline(x, color=_FAIL, lw=1.5, label=None if drawn else label)
            left, right, drawn = min(left, x - 0.1 * span), max(right, x + 0.1 * span), True
        else:
            far[x > hi].append(f"{x:.4g}")
    ax.set_xlim(left, right)
    for is_right, values in far.items():
        if values:
            text = f"{label}{'s' if len(values) > 1 else ''} {', '.join(values)} {unit}".strip()
            text = f"{text} \u2192" if is_right else f"\u2190 {text}"
            ax.annotate(text, xy=(1.0 if is_right else 0.0, 1.02), xycoords="axes fraction",
                        ha="right" if is_right else "left", va="bottom", color=_FAIL,
                        fontsize=8)


#: Figure per kind name; a new kind adds its function here.
FIGURES: dict[str, Callable[..., Any]] = {
    "grid": plot_grid,
    "sample": plot_sample,
    "tolerance": plot_tolerance,
    "optimise": plot_optimise,
}
