"""Figures of the actuator limits and of the layer placement.

:func:`plot_voltage_demand` (a :class:`~wheeliso.control.limits.voltage.VoltageDemand`),
:func:`plot_clipped` (a :class:`~wheeliso.control.limits.clipped.ClippedSimulation`) and
:func:`plot_placements` (a :class:`~wheeliso.control.limits.placement.PlacementRanking`). Each
takes ``ax=``/``fig=`` (a new one when ``None``), draws and returns it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.plot.control import SIGNAL_AXES, loop_label
from wheeliso.plot.style import fixed_figure, fixed_suptitle
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.limits.clipped import ClippedSimulation
    from wheeliso.control.limits.placement import PlacementRanking
    from wheeliso.control.limits.voltage import VoltageDemand

__all__ = ["plot_voltage_demand", "plot_clipped", "plot_placements"]


def plot_voltage_demand(demand: VoltageDemand, *, ax: Any = None) -> Any:
    """Largest steady ``|Va|`` of the loops against speed, the limit dashed."""
    if ax is None:
        ax = fixed_figure((6.4, 4.0)).add_subplot(1, 1, 1)
    rpm = to_rpm(demand.speeds)
    ax.plot(rpm, demand.voltages.max(axis=1), color="C0",
            label=f"largest of the {len(demand.loop_names)} loops")
    ax.axhline(demand.limit, color="C3", ls="--", label=f"limit {demand.limit:.4g} V")
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("steady actuator voltage |Va| [V]")
    ax.set_title(f"{demand.law}:\n{_verdict(demand)}", fontsize="medium")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    return ax


def _verdict(demand: VoltageDemand) -> str:
    """``peak 52.4 V at 690 rpm > limit 30 V (limit / peak 0.572)``, or within it
    (the peak to 4 digits, so 30.04 V does not read as 30 V over a 30 V limit)."""
    if demand.peak <= 0.0:
        return f"no voltage needed (limit {demand.limit:.4g} V)"
    sign, word = (">", "over") if not demand.within_limit else ("<=", "within")
    return (f"peak {demand.peak:.4g} V at {abs(float(to_rpm(demand.peak_speed))):.0f} rpm "
            f"{sign} limit {demand.limit:.4g} V: {word} the limit "
            f"(limit / peak {demand.margin:.3g})")


def plot_clipped(sim: ClippedSimulation, *, output: str = "Fx_out", fig: Any = None) -> Any:
    """Two panels over time: ``output`` clipped vs linear; the loop with the largest
    commanded voltage (named in plain words, :func:`~wheeliso.plot.control.loop_label`),
    applied vs linear, with the limit; the speed on the top axis."""
    if fig is None:
        fig = fixed_figure((7.2, 6.0), top=1.3, hspace=0.15)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    t = sim.times
    ax1.plot(t, sim.output(output, clipped=False), color="C0", lw=0.8, label="linear")
    ax1.plot(t, sim.output(output), color="C1", lw=0.8, label="clipped")
    label, scale = SIGNAL_AXES.get(output, (None, 1.0))  # plain words for outputs at O
    ax1.set_ylabel(label if label and scale == 1.0
                   else f"{output} [{'N m' if output.startswith('M') else 'N'}]")
    ax1.legend(loc="upper left")
    j = int(np.argmax(np.abs(sim.va_linear).max(axis=0)))
    ax2.plot(t, sim.va_linear[:, j], color="C0", lw=0.8, label="linear")
    ax2.plot(t, sim.va_applied[:, j], color="C1", lw=0.8, label="clipped (applied)")
    for s in (1, -1):
        ax2.axhline(s * sim.limit, color="C3", ls="--", lw=1.0,
                    label=f"limit +-{sim.limit:.4g} V" if s == 1 else None)
    ax2.set_ylabel("actuator voltage Va [V]")
    ax2.set_xlabel("time [s]")
    ax2.legend(loc="upper left", title=loop_label(sim.loop_names[j]), title_fontsize="small")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax2.set_xlim(t[0], t[-1])  # no margin: the top axis maps times inside the run only
    if np.all(np.diff(sim.speeds) > 0):  # a monotonic run-up: its speed on the top axis
        # continued linearly beyond both ends: the locator proposes speeds outside the
        # run, and clamped they would land on the first or last time, mislabelled
        speed_rpm = np.asarray(to_rpm(sim.speeds), dtype=float)
        top = ax1.secondary_xaxis("top", functions=(_linear_map(t, speed_rpm),
                                                    _linear_map(speed_rpm, t)))
        top.set_xlabel("spin speed [rpm]")
    fixed_suptitle(fig, f"{sim.law}; {sim.description}; "
                   f"saturated {100 * sim.saturated_fraction:.0f} % of the time", width=70)
    return fig


def _linear_map(x: np.ndarray, y: np.ndarray) -> Any:
    """``x -> y`` (``x`` increasing) linear between the samples and continued along the
    end segments: scipy's ``interp1d(x, y, fill_value="extrapolate")`` with the same
    arithmetic, without importing ``scipy.interpolate`` for an axis (0.03 s of CPU in a
    report's drawing process, where scipy.special and scipy.fft are loaded already; 0.2 s
    beside numpy, scipy.linalg and matplotlib alone)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)

    def f(v: Any) -> np.ndarray:
        v = np.asarray(v, dtype=float)
        at = v.ravel()
        hi = np.searchsorted(x, at).clip(1, x.size - 1)
        lo = hi - 1
        out = (y[hi] - y[lo]) / (x[hi] - x[lo]) * (at - x[lo]) + y[lo]
        return out.reshape(v.shape)

    return f


#: A score at most this times the best is round-off of a zero (a placement that misses
#: a mode by symmetry): drawn as "0" at the foot of the axis, not as a bar.
PLACEMENT_ZERO_RTOL = 1e-9
#: Decades the log axis of the scores shows below the smallest score that is not zero.
PLACEMENT_DECADES = 1.0


def plot_placements(ranking: PlacementRanking, *, ax: Any = None) -> Any:
    """Score of every candidate placement (bars, best first; red: misses a mode that
    matters). A placement that misses a mode and scores round-off of zero (at most
    :data:`PLACEMENT_ZERO_RTOL` of the best) has no bar: a red "0" marks it at the
    foot of the log axis, which spans :data:`PLACEMENT_DECADES` below the smallest other
    score instead of 25 decades."""
    if ax is None:
        ax = fixed_figure((7.2, 4.4), bottom=1.6).add_subplot(1, 1, 1)
    rows = ranking.rows
    x = np.arange(len(rows))
    scores = np.array([r.score for r in rows], dtype=float)
    best = float(np.max(scores)) if scores.size else 0.0
    # zero: a placement that misses a mode that matters (the ranking's own flag) and
    # scores round-off beside the best; a small score without a miss keeps its bar
    zero = np.array([bool(r.missed) for r in rows], dtype=bool) & (
        scores <= PLACEMENT_ZERO_RTOL * best)
    colors = ["C3" if r.missed else "C0" for r in rows]
    ax.bar(x[~zero], scores[~zero], color=[c for c, z in zip(colors, zero, strict=True)
                                           if not z])
    ax.set_xticks(x, [r.name for r in rows], rotation=60, ha="right", fontsize=7)
    ax.set_xlim(-0.6, len(rows) - 0.4)  # a "0" mark at the end stays inside the frame
    ax.set_yscale("log")
    if best <= 0.0:
        ax.text(0.5, 0.5, "every score is zero", transform=ax.transAxes, ha="center")
    elif np.any(~zero):
        floor = float(np.min(scores[~zero])) * 10.0 ** -PLACEMENT_DECADES
        ax.set_ylim(floor, 2.0 * best)
        for i in x[zero]:
            ax.annotate("0", (float(i), floor), xytext=(0, 3), textcoords="offset points",
                        ha="center", va="bottom", color=colors[i], fontsize=9,
                        fontweight="bold")
    ax.set_ylabel("score: weakest modal Hankel SV [-]")
    title = "layer placements (red: misses a mode that matters"
    ax.set_title(title + ("; 0: zero by symmetry)" if np.any(zero) and best > 0.0
                          else ")"))
    ax.grid(True, axis="y", alpha=0.3)
    return ax
