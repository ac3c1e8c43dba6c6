"""Figures of a control-law comparison (:class:`wheeliso.control.study.compare.LawComparison`).

* :func:`plot_law_forces`: the steady ``Fx_out`` against spin speed for every law, with
  the uncontrolled (laminated, open loop) and the passive (no layers) platform;
* :func:`plot_law_campbell`: per law, the closed-loop damped frequencies against speed
  (a closed-loop Campbell diagram, points coloured by damping ratio) above the damping
  ratios against speed with their minimum.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.study.compare import LawComparison

__all__ = ["plot_law_forces", "plot_law_campbell", "coinciding", "CAMPBELL_MAX_HZ",
           "COINCIDE_RTOL"]

#: Two curves closer than this fraction of the earlier one's peak at every speed are one
#: line on the page (a 1.4 pt line on a 5-inch log axis spans about 1e-2 of a decade).
COINCIDE_RTOL = 1e-3

#: Upper frequency of the closed-loop Campbell panels [Hz] (the platform modes and the
#: controllers' own poles near them; the Ritz basis' local modes sit far above).
CAMPBELL_MAX_HZ = 40.0


def coinciding(curves: list[np.ndarray], rtol: float = COINCIDE_RTOL
               ) -> list[tuple[int, float] | None]:
    """For each curve, the first earlier curve it coincides with (largest difference at
    most ``rtol`` of that curve's peak) and the largest difference as a fraction of that
    peak; ``None`` if it coincides with none."""
    out: list[tuple[int, float] | None] = []
    for i, c in enumerate(curves):
        hit: tuple[int, float] | None = None
        for j in range(i):
            peak = float(np.max(np.abs(curves[j]))) if curves[j].size else 0.0
            if peak > 0 and c.shape == curves[j].shape:
                apart = float(np.max(np.abs(c - curves[j]))) / peak
                if apart <= rtol:
                    hit = (j, apart)
                    break
        out.append(hit)
    return out


def plot_law_forces(cmp: LawComparison, *, fig: Any = None, log: bool = True) -> Any:
    """``|Fx_out|`` [N] against speed [rpm] per law, uncontrolled and passive beside.

    A law whose curve coincides with an earlier one's (:func:`coinciding`: LQG and H2 on
    the paper's platform are 1e-5 of the peak apart) is drawn dashed on top of it and its
    legend entry says so, so neither hides the other."""
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    fig = fig if fig is not None else fixed_figure((9.0, 5.0), right=2.4, top=0.8)
    ax = fig.add_subplot(1, 1, 1)
    rpm = to_rpm(cmp.speeds)
    if cmp.passive_Fx_out_N is not None:
        ax.plot(rpm, cmp.passive_Fx_out_N, color="0.6", lw=1.2, label="passive (no layers)")
    ax.plot(rpm, cmp.uncontrolled_Fx_out_N, color="k", lw=1.2, ls="--",
            label="uncontrolled (layers, open loop)")
    curves = [np.asarray(r.Fx_out_N, dtype=float) for r in cmp.laws]
    on = coinciding(curves)
    for i, r in enumerate(cmp.laws):
        label = f"{r.name}: peak {r.peak_Fx_out_N:.3g} N"
        hit = on[i]
        if hit is None:
            ax.plot(rpm, curves[i], lw=1.4, label=label)
            continue
        j, apart = hit
        # drawn dashed and wider on top of the law it coincides with, so both show
        ax.plot(rpm, curves[i], lw=2.6, ls=(0, (2.0, 2.5)), alpha=0.9,
                label=f"{label}\n(on {cmp.laws[j].name}: apart by\n{apart:.0e} of its peak)")
    ax.axvline(to_rpm(cmp.critical_speed), color="0.4", lw=0.8, ls=":")
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("steady amplitude of force Fx at O [N]")
    if log:
        ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fixed_suptitle(fig, f"Transmitted force per control law, {cmp.imbalance} imbalance "
                   f"(design speed {to_rpm(cmp.design_speed):.0f} rpm, critical speed dotted)",
                   90)
    return fig


def plot_law_campbell(cmp: LawComparison, *, fig: Any = None,
                      max_hz: float = CAMPBELL_MAX_HZ) -> Any:
    """Per law (columns): closed-loop frequencies [Hz] and damping ratios against speed."""
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    n = max(len(cmp.laws), 1)
    fig = fig if fig is not None else fixed_figure((3.6 * n + 1.4, 7.0), right=1.2,
                                                   top=0.9, wspace=0.35, hspace=0.3)
    axes = fig.subplots(2, n, squeeze=False, sharex=True)
    rpm = to_rpm(cmp.speeds)
    sc = None
    for j, r in enumerate(cmp.laws):
        f, z = r.sweep.frequencies_hz, r.sweep.damping
        x = np.broadcast_to(rpm[:, None], f.shape)
        keep = np.isfinite(f) & (f <= max_hz)
        top, bottom = axes[0, j], axes[1, j]
        # every eigenvalue of every law at every speed (10^5 markers): rasterized in the
        # vector formats (SVG, PDF), which would otherwise write each marker (2 s of SVG)
        sc = top.scatter(x[keep], f[keep], c=np.log10(np.maximum(z[keep], 1e-4)), s=2,
                         cmap="viridis", vmin=-4, vmax=0, linewidths=0, rasterized=True)
        top.set_ylim(0, max_hz)
        top.set_title(f"{r.name}: {'stable' if r.stable_over_speed_range else 'UNSTABLE'}",
                      fontsize=9)
        every = np.isfinite(f)  # all damping ratios, as the title says: the minimum (red)
        bottom.scatter(x[every], z[every], s=2, color="C0", linewidths=0, rasterized=True)
        bottom.plot(rpm, r.sweep.min_damping, color="C3", lw=1.0,
                    label=f"min {r.min_damping_ratio:.2g}")
        bottom.set_yscale("log")
        bottom.set_ylim(1e-4, 1.0)
        bottom.set_xlabel("spin speed [rpm]")
        bottom.legend(loc="upper right", fontsize=7, frameon=False)
        for ax in (top, bottom):
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].set_ylabel("closed-loop frequency [Hz]")
    axes[1, 0].set_ylabel("damping ratio [-]")
    if sc is not None:  # in the right margin, beside the frequency row
        w = fig.get_figwidth()
        box = axes[0, -1].get_position()
        cax = fig.add_axes((1.0 - 0.95 / w, box.y0, 0.15 / w, box.height))
        cb = fig.colorbar(sc, cax=cax)
        cb.set_label("log10 damping ratio")
    fixed_suptitle(fig, f"Closed-loop Campbell diagrams: every eigenvalue below {max_hz:g} Hz "
                   f"of each law (designed at {to_rpm(cmp.design_speed):.0f} rpm) at every "
                   "speed, and all damping ratios with their minimum (red)", 100)
    return fig
