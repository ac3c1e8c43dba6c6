"""What the rows of the report's figure table call: when a figure applies to a design, how
it is drawn (importing :mod:`wheeliso.plot` only inside the functions) and which CSV of
its curves is written (:data:`wheeliso.io.reports.figures.FIGURES`)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, TypeVar

import numpy as np

from wheeliso.analysis.modal import is_wheel_mode
from wheeliso.disturbance import HarmonicTable
from wheeliso.io.reports import figure_data as fd
from wheeliso.io.reports.summary import ROUNDOFF_RTOL
from wheeliso.models.outputs import output_channel
from wheeliso.units import to_g_cm, to_g_cm2

if TYPE_CHECKING:
    from wheeliso.disturbance import ImbalanceCase
    from wheeliso.pipeline import DesignAnalysis
    from wheeliso.spec import Design

__all__ = ["harmonic_table", "compares_laws"]


_T = TypeVar("_T")


def _some(x: _T | None) -> _T:
    assert x is not None  # the row applies, so the analysis has it
    return x


def harmonic_table(design: Design) -> HarmonicTable | None:
    """The design's harmonic table (the first, if several), or ``None``."""
    return next((d for d in design.disturbances if isinstance(d, HarmonicTable)), None)


def compares_laws(design: Design) -> bool:
    """Whether the design has ``[[control.compare]]`` (control_laws.csv and figures)."""
    return design.control is not None and bool(design.control.compare)


def _always(design: Design) -> bool:
    return True


def _platform(design: Design) -> bool:
    return design.platform is not None


def _control(design: Design) -> bool:
    return design.control is not None


def _clipped(design: Design) -> bool:
    return design.control is not None and bool(design.control.clipped_simulation)


def _placement(design: Design) -> bool:
    return design.control is not None and bool(design.control.placement)


def _cases(analysis: DesignAnalysis) -> tuple[tuple[ImbalanceCase, str], ...]:
    """The two imbalance cases with the words the titles use."""
    wheel = analysis.design.wheel
    us, ud = to_g_cm(wheel.static_imbalance), to_g_cm2(wheel.dynamic_imbalance)
    return (("static", f"static imbalance Us = {us:g} g cm"),
            ("dynamic", f"dynamic imbalance Ud = {ud:g} g cm^2"))


def _draw_campbell(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot.style import fixed_figure

    fig = fixed_figure((13.0, 5.5), right=2.0, top=0.95, wspace=0.18)
    _campbell(analysis, fig)
    return fig


def _campbell(analysis: DesignAnalysis, fig: Any) -> None:
    from wheeliso.plot import plot_campbell
    from wheeliso.plot.style import fixed_suptitle

    diag = analysis.campbell
    ax_full, ax_zoom = fig.subplots(1, 2)
    # every line searched for critical speeds; the view reaches the settings' lines only
    # (a table's high orders leave it at the top, labelled there)
    orders = analysis.critical_orders or analysis.settings.harmonic_orders
    common: dict[str, Any] = dict(critical=analysis.critical, speed_range=analysis.speed_range,
                                  orders=orders)
    f = diag.frequencies_hz
    system_branches = [b for b, lab in enumerate(diag.labels) if lab != "local"] or [0]
    top_line = (max(analysis.settings.harmonic_orders) * float(np.abs(diag.speeds).max())
                / (2 * np.pi))
    f_cap = 1.05 * max(float(f[:, system_branches].max()), top_line)
    common["legend"] = None
    plot_campbell(diag, ax_full, title="full view", frequency_max_hz=f_cap, **common)
    # the local view zooms on the six system modes, not the wheel's own (two-body wheel)
    zoom = [b for b in system_branches if not is_wheel_mode(diag.labels[b])] or system_branches
    f0 = float(analysis.at_rest.frequencies_hz[zoom].max())
    w_zoom = 2.0 * np.pi * 1.6 * f0  # where the omega = Omega line leaves the view
    plot_campbell(diag, ax_zoom, title="local view",
                  speed_max=min(w_zoom, float(diag.speeds[-1])), frequency_max_hz=1.6 * f0,
                  **common)
    # one legend for both views, beside them (inside, it would hide the order lines)
    # what either view shows, once (each view labels only what is in it)
    entries: dict[str, Any] = {}
    for ax in (ax_full, ax_zoom):
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(list(entries.values()), list(entries), loc="center right", fontsize=8)
    # long design and model names wrap instead of running off the figure
    fixed_suptitle(fig, f"Campbell diagram: {analysis.design.name} "
                   f"({analysis.system.name})", 120)


def _draw_transmission(case: ImbalanceCase) -> Callable[[DesignAnalysis, bool], Any]:
    def draw(analysis: DesignAnalysis, log: bool) -> Any:
        from wheeliso.plot.style import fixed_figure, fixed_suptitle

        what = dict(_cases(analysis))[case]
        fig = fixed_figure((16.0 if case in analysis.rigid_mount else 11.0, 4.5), top=0.8)
        _transmission(analysis, fig, case, log=log)
        fixed_suptitle(fig, f"Transmitted to the spacecraft, {what} "
                       f"({analysis.design.name})", 110)
        return fig
    return draw


def _transmission(analysis: DesignAnalysis, fig: Any, case: ImbalanceCase, *,
                  log: bool) -> None:
    from wheeliso.plot import plot_transmission
    from wheeliso.plot.response import plot_transmissibility

    rigid = analysis.rigid_mount.get(case)
    axes = fig.subplots(1, 2 if rigid is None else 3)
    ax_f, ax_m = axes[0], axes[-1]
    quantities: tuple[tuple[Any, Literal["force", "moment"]], ...] = (
        (ax_f, "force"), (ax_m, "moment"))
    for ax, q in quantities:
        plot_transmission(analysis.responses[case], ax, quantity=q, log=log,
                          speed_range=analysis.speed_range, zero_rtol=ROUNDOFF_RTOL)
    if rigid is not None:  # the isolator's figure of merit, beside the force
        plot_transmissibility(analysis.responses[case], rigid, axes[1], quantity="force",
                              log=log, speed_range=analysis.speed_range,
                              zero_rtol=ROUNDOFF_RTOL)


def _draw_platform_3d(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot import plot_platform
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    pa = _some(analysis.platform)
    fig = fixed_figure((7.5, 6.5), left=0.1, right=0.1, bottom=0.1, top=0.4)
    ax = fig.add_subplot(projection="3d")
    plot_platform(pa.modes, ax, h_AO=analysis.design.platform.h_AO if
                  analysis.design.platform else None)
    # a long design name wraps above the view instead of running off the figure
    fixed_suptitle(fig, f"{analysis.design.name}: platform and wheel", 75)
    return fig


def _draw_mode_shapes(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot import plot_mode_shapes
    from wheeliso.plot.fe_drawings import MODE_SCALE_FRACTION
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    pa = _some(analysis.platform)
    fig = fixed_figure((15.0, 8.0), left=0.5, right=0.3, bottom=0.1, top=0.7, wspace=0.25,
                       hspace=0.25)
    n_shapes = pa.modes.frequencies_hz.size
    # labels of the damped modes; undamped shapes beyond them (overdamped when damped)
    types = (list(analysis.at_rest.types) + ["overdamped when damped"] * n_shapes)[:n_shapes]
    plot_mode_shapes(pa.modes, fig, n_modes=pa.modes.frequencies_hz.size, types=types)
    fixed_suptitle(fig, "Mode shapes at rest (FE model, undamped); displacements exaggerated: "
                   f"each mode's largest translation drawn as {MODE_SCALE_FRACTION:.0%} of "
                   "the platform size (grey: at rest)", 120)
    return fig


def _draw_fe_vs_reduced(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot import plot_transmission_comparison
    from wheeliso.plot.response import plot_transmission_difference
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    pa = _some(analysis.platform)
    reduced = pa.reduced.analysis
    cases = _cases(analysis)
    fig = fixed_figure((11.0, 11.0), left=0.95, top=0.8, hspace=0.5)
    axes = fig.subplots(3, 2)
    outputs = [output_channel(n) for n in ("Fx_out", "Mx_out")]
    # with piezo layers the FE model is the laminated platform, while Ks (and so the
    # reduced model) is the bare platform's, as the paper's section 3.3 has it: say so
    fe_name, reduced_name = (("FE model", "reduced model (Ks at S)") if pa.bare is None else
                             ("FE model (with its piezo layers)",
                              "reduced model (Ks at S of the bare platform)"))
    for row, (case, what) in enumerate(cases):
        pair = {fe_name: analysis.responses[case], reduced_name: reduced.responses[case]}
        for col, c in enumerate(outputs):
            plot_transmission_comparison(pair, axes[row, col], output=c.name, log=log,
                                         speed_range=analysis.speed_range,
                                         title=f"{c.words}, {what}")
    diffs = {f"{case} imbalance": (analysis.responses[case], reduced.responses[case])
             for case, _ in cases}
    for col, c in enumerate(outputs):
        plot_transmission_difference(diffs, axes[2, col], output=c.name,
                                     speed_range=analysis.speed_range,
                                     title=f"{c.symbol} at O: reduced model / FE model")
    fixed_suptitle(fig, "FE model vs reduced model from its equivalent support (Ks at S)")
    return fig


def _write_fe_vs_reduced(analysis: DesignAnalysis, path: Path) -> None:
    reduced = _some(analysis.platform).reduced.analysis
    fd.write_comparison_csv(
        [(case, model, resp) for case in ("static", "dynamic") for model, resp in
         (("FE", analysis.responses[case]), ("reduced", reduced.responses[case]))], path)


def _waterfall_response(analysis: DesignAnalysis) -> Any:
    return analysis.responses[_some(harmonic_table(analysis.design)).name]


def _draw_waterfall(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot.style import fixed_figure, fixed_suptitle
    from wheeliso.plot.waterfall import plot_waterfall

    resp = _waterfall_response(analysis)
    fig = fixed_figure((13.0, 5.0), right=1.9, top=0.8, wspace=0.45)
    ax_f, ax_m = fig.subplots(1, 2)
    plot_waterfall(resp, ax_f, campbell=analysis.campbell, title="force at O", unit="N",
                   outputs=("Fx_out", "Fy_out", "Fz_out"))
    plot_waterfall(resp, ax_m, campbell=analysis.campbell, title="moment at O", unit="N m",
                   outputs=("Mx_out", "My_out", "Mz_out"))
    fixed_suptitle(fig, f"Waterfall, {resp.description} ({analysis.design.name})", 110)
    return fig


def _limit_note(analysis: DesignAnalysis, case: str) -> str | None:
    """The second title line of the control figure of record ``case`` when its own steady
    actuator voltage (the largest ``|Va|`` of any loop over the record's last tenth) is
    over the actuators' limit: the figure is linear, the limit not applied (the clipped
    run-up shows a limited one, where asked); ``None`` within the limit or without
    ``[control]``."""
    limits, res = analysis.actuator_limits, analysis.control
    if limits is None or res is None:
        return None
    resp = res.responses[case]
    peak = max((resp.steady_amplitude(n, controlled=True) for n in resp.closed_loop
                if n.startswith("Va_")), default=0.0)
    if peak <= limits.demand.limit:
        return None
    return (f"linear: the actuators' {limits.demand.limit:.4g} V limit is not applied "
            f"(steady |Va| here {peak:.4g} V"
            + ("; the clipped run: figure clipped_run_up)" if limits.clipped is not None
               else ")"))


def _draw_control_case(case: str) -> Callable[[DesignAnalysis, bool], Any]:
    def draw(analysis: DesignAnalysis, log: bool) -> Any:
        from wheeliso.plot.control import plot_time_responses

        return plot_time_responses(_some(analysis.control), case=case,
                                   note=_limit_note(analysis, case))
    return draw


def _draw_impulse(axis: Literal["x", "z"]) -> Callable[[DesignAnalysis, bool], Any]:
    def draw(analysis: DesignAnalysis, log: bool) -> Any:
        from wheeliso.plot.control import plot_impulse

        return plot_impulse(_some(analysis.control), axis=axis)
    return draw


def _draw_gain_study(analysis: DesignAnalysis, log: bool) -> Any:
    from wheeliso.plot.control import plot_gain_study

    limits = analysis.actuator_limits  # always there with [control]
    return plot_gain_study(_some(analysis.control), voltage_limit=None if limits is None
                           else limits.demand.limit)


def _write_controlled(case: str) -> Callable[[DesignAnalysis, Path], None]:
    return lambda a, p: fd.write_controlled_csv(_some(a.control).responses[case], p)


def _draw_law(which: Literal["force", "campbell"]) -> Callable[[DesignAnalysis, bool], Any]:
    return lambda a, log: _some(a.control_laws).plot(which)


def _write_law(which: Literal["force", "campbell"]) -> Callable[[DesignAnalysis, Path], None]:
    def write(analysis: DesignAnalysis, path: Path) -> None:
        from wheeliso.io.reports import control_laws_files as clr

        writer = clr.write_laws_force_csv if which == "force" else clr.write_laws_campbell_csv
        writer(_some(analysis.control_laws), path)
    return write
