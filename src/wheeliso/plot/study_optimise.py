"""The figure of an optimisation study (``FIGURES["optimise"]`` in :mod:`wheeliso.plot.study`).

Left: the convergence history, the best feasible objective so far per generation (the base
design's value dashed) and each generation's share of feasible designs. Right: each
parameter's optimum (or, with no feasible design, the closest design) and the base design
within its bounds. With a Pareto front (``[study.optimise] pareto``) a third panel shows
it over every design evaluated. Nothing is computed beyond arranging the outcome's tables.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from wheeliso.plot.style import fixed_figure, fixed_suptitle
from wheeliso.study.metrics import column_label

__all__ = ["plot_optimise"]

_BEST, _BASE, _FEAS = "tab:blue", "0.35", "tab:green"


def plot_optimise(outcome: Any, parameters: Sequence[Any], fig: Any = None) -> Any:
    """Convergence history and the best design against its bounds (see the module)."""
    s = outcome.plot_settings
    pareto = outcome.tables.get("pareto")
    n = 2 if pareto is None else 3
    fig = fig or fixed_figure((5.2 * n, 4.8), left=0.8, right=0.3, bottom=0.9, top=1.0,
                              wspace=0.55)
    axes = fig.subplots(1, n)
    _history(axes[0], s["history"], s["objective"], outcome.numbers)
    _design(axes[1], s["optimum"], parameters, bool(s["feasible"]))
    if pareto is not None:
        _pareto(axes[2], outcome.table, pareto, s, s["pareto"])
    found = "optimum" if s["feasible"] else "no feasible design: closest"
    fixed_suptitle(fig, f"Optimisation: minimise {column_label(s['objective'])} with every "
                   "criterion met "
                   f"({found} {outcome.numbers.get(_label(outcome.numbers), math.nan):.4g})")
    return fig


def _label(numbers: Any) -> str:
    return next((k for k in numbers if k.startswith(("optimum ", "closest design "))), "")


def _history(ax: Any, history: Any, objective: str, numbers: Any) -> None:
    g = history["generation"].to_numpy(dtype=int)
    best = history[f"best_{objective}"].to_numpy(dtype=float)
    twin = ax.twinx()
    twin.bar(g, history["feasible_fraction"].to_numpy(dtype=float), color=_FEAS, alpha=0.25,
             width=0.8, label="feasible share of the generation")
    twin.set_ylim(0.0, 1.0)
    twin.set_ylabel("feasible share of the generation", color=_FEAS)
    ax.set_zorder(twin.get_zorder() + 1)
    ax.patch.set_visible(False)
    ax.step(g, best, where="post", color=_BEST, marker="o", ms=3,
            label="best feasible design so far")
    base = numbers.get(f"base design {objective}")
    if base is not None:
        ax.axhline(base, color=_BASE, ls="--", lw=1, label=f"base design ({base:.4g})")
    ax.set_xlabel("generation (0: initial population)")
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_ylabel(column_label(objective))
    ax.set_title("convergence", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")


def _design(ax: Any, design: Any, parameters: Sequence[Any], feasible: bool) -> None:
    col = "optimum" if feasible else "closest"
    y = np.arange(len(parameters))[::-1]
    lo, hi = design["lower"].to_numpy(float), design["upper"].to_numpy(float)
    span = hi - lo
    for yi, a, b, p in zip(y, lo, hi, parameters, strict=True):
        ax.plot([0.0, 1.0], [yi, yi], color="0.6", lw=4, solid_capstyle="butt", zorder=1)
        ax.text(0.0, yi + 0.22, p.label, ha="left", fontsize=8)
        k = p.display_scale  # the bounds and values in the unit the label names
        ax.text(1.0, yi + 0.22, f"{a * k:.4g} .. {b * k:.4g}", ha="right", fontsize=7,
                color="0.3")
    base = (design["base"].to_numpy(float) - lo) / span
    best = (design[col].to_numpy(float) - lo) / span
    inside = (base >= 0.0) & (base <= 1.0)
    ax.plot(base[inside], y[inside], "o", mfc="white", mec=_BASE, ms=8, label="base design",
            zorder=2)
    ax.plot(best, y, "D", color=_BEST, ms=7, label=col, zorder=3)
    for yi, x, v, p in zip(y, best, design[col].to_numpy(float), parameters, strict=True):
        ax.text(x, yi - 0.3, f"{v * p.display_scale:.4g}", ha="center", fontsize=8,
                color=_BEST)
    ax.set_yticks(y, [p.key for p in parameters])
    ax.tick_params(axis="y", left=False, labelleft=False)
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylim(-0.7, len(parameters) - 0.35)
    ax.set_xlabel("position within the bounds (0: lower, 1: upper)")
    ax.set_title(f"{col} within the bounds", fontsize=10)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2,
              frameon=False)


def _pareto(ax: Any, table: Any, front: Any, s: Any, second: str) -> None:
    objective, ok = s["objective"], np.asarray(s["feasible_rows"], dtype=bool)
    x, y = table[second].to_numpy(float), table[objective].to_numpy(float)
    ax.plot(x[ok], y[ok], ".", color="0.6", ms=3, label="feasible designs")
    ax.plot(x[~ok], y[~ok], "x", color="tab:red", alpha=0.35, ms=3,
            label="infeasible or failed designs")
    ax.plot(front[second].to_numpy(float), front[objective].to_numpy(float), "o-",
            color=_BEST, mec="black", ms=5, lw=1.5, zorder=3,
            label="Pareto front (non-dominated feasible)")
    ax.set_xlabel(column_label(second))
    ax.set_ylabel(column_label(objective))
    ax.set_title("trade-off", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
