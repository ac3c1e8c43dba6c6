"""Figures of the active-control study's gain study and its tables (Zhou & Li 2012, Fig. 16):
the steady amplitude and actuator voltage against the gain, the steady amplitudes and the
damping of the closed loop on an ``ax`` (:mod:`wheeliso.plot.control`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.analysis.modal import mode_type_name
from wheeliso.plot.control_common import (
    _AT_O,
    _axes,
    _distinct_columns,
    _figure,
    _loops_label,
)
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.study.results import (
        ActiveControlResult,
        DampingRow,
        GainStudy,
        SteadyAmplitudes,
    )

__all__ = ["plot_gain_study", "plot_gain_curves", "plot_steady_amplitudes", "plot_damping_table"]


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
