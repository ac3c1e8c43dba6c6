"""Run-up and run-down: the envelope at O against spin speed, the steady amplitude beside it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from wheeliso.analysis.modal import mode_type_name
from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.plot.style import new_axes
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.run_up import RunUpResult

#: Channels drawn per quantity: (channel, legend label, colour); radial resultants first.
_SERIES = {
    "force": (("F_radial_out", "radial force at O, sqrt(Fx^2 + Fy^2)", "tab:red"),
              ("Fz_out", "axial force Fz at O", "tab:green")),
    "moment": (("M_radial_out", "radial moment at O, sqrt(Mx^2 + My^2)", "tab:blue"),
               ("Mz_out", "axial moment Mz at O", "tab:purple")),
}
_UNIT = {"force": "N", "moment": "N m"}
#: A channel below this fraction of the largest of its quantity is round-off (e.g. the
#: axial force of an axisymmetric FE model under imbalance) and is not drawn.
NEGLIGIBLE = 1e-6


def _series(result: RunUpResult, quantity: str) -> list[tuple[str, str, str]]:
    """The channels of ``quantity`` the result has and that are not zero throughout (the
    outputs of that quantity one by one when it has no radial resultant)."""
    chosen = [s for s in _SERIES[quantity] if s[0] in result.channels]
    if not any(c.endswith("radial_out") for c, _, _ in chosen):
        chosen = [(n, n, f"C{i}") for i, n in enumerate(result.output_names)
                  if n in OUTPUT_NAMES and output_channel(n).quantity == quantity]
    size = {c: max(float(result.envelope_of(c).max(initial=0.0)),
                   float(result.steady_of(c).max(initial=0.0))) for c, _, _ in chosen}
    top = max(size.values(), default=0.0)
    return [s for s in chosen if size[s[0]] > NEGLIGIBLE * top]


def plot_run_up_envelope(
    result: RunUpResult,
    ax: Any = None,
    *,
    quantity: Literal["force", "moment"] = "force",
    log: bool = False,
    title: str | None = None,
) -> Any:
    """Envelope of the run (solid) and steady amplitude (dashed) at O against speed [rpm].

    The largest value of the run is marked; the critical speeds in the profile's range are
    dotted vertical lines. Returns the axes.
    """
    if quantity not in _SERIES:
        raise ValueError(f"quantity must be 'force' or 'moment', got {quantity!r}")
    ax = new_axes(ax)
    for name, label, colour in _series(result, quantity):
        env, steady = result.envelope_of(name), result.steady_of(name)
        if log:
            env, steady = np.where(env > 0, env, np.nan), np.where(steady > 0, steady, np.nan)
        ax.plot(to_rpm(result.envelope_speeds), env, color=colour, linewidth=1.4,
                label=f"{label}: run")
        ax.plot(to_rpm(result.steady_speeds), steady, color=colour, linewidth=1.0,
                linestyle="--", label="  steady state at constant speed")
        p = result.peak(name)
        ax.plot([to_rpm(p.speed)], [p.value], marker="v", color=colour, linestyle="none",
                label=f"  run peak {p.value:.3g} {_UNIT[quantity]} at "
                      f"{to_rpm(p.speed):.0f} rpm")
    for c in result.critical:
        ax.axvline(float(to_rpm(abs(c.speed))), color="0.4", linestyle=":", linewidth=1.0,
                   label=f"critical speed {to_rpm(abs(c.speed)):.0f} rpm "
                         f"({mode_type_name(c.mode_type)})")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("spin speed [rpm]")
    n = result.window_revolutions
    per = "revolution" if n == 1.0 else f"{n:.3g} revolutions"
    ax.set_ylabel(f"{quantity}: peak per {per} [{_UNIT[quantity]}]")
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return ax


def plot_run_up(result: RunUpResult, fig: Any = None, *, log: bool = False) -> Any:
    """Force (left) and moment (right) envelopes of a run-up; returns the figure."""
    if fig is None:
        from wheeliso.plot.style import fixed_figure

        fig = fixed_figure((13.0, 5.0))
    ax_f, ax_m = fig.subplots(1, 2)
    w0, w1 = (float(to_rpm(w)) for w in (result.speeds[0], result.speeds[-1]))
    kind = "run-up" if w1 >= w0 else "run-down"
    what = f"{kind} {w0:.0f} -> {w1:.0f} rpm in {result.profile.duration:g} s"
    panels: tuple[tuple[Any, Literal["force", "moment"]], ...] = (
        (ax_f, "force"), (ax_m, "moment"))
    for ax, q in panels:
        plot_run_up_envelope(result, ax, quantity=q, log=log,
                             title=f"{q} at O, {what}")
    return fig
