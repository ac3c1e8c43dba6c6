"""Write the report of an analysis: summaries, figures and ``report.html``, into one folder."""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from wheeliso.analysis.modal import is_wheel_mode
from wheeliso.disturbance import HarmonicTable
from wheeliso.io.figure_files import DEFAULT_FORMATS, FigureWriter
from wheeliso.io.html_report import REPORT_HTML, html_report
from wheeliso.io.limits_report import limit_figure, limit_stems
from wheeliso.io.netcdf import NETCDF_FILE
from wheeliso.io.run_up_report import run_up_figure, write_run_up_csv
from wheeliso.io.spectra_report import spectra_figure, write_spectra_csv
from wheeliso.io.summary import ROUNDOFF_RTOL, summary_dict, summary_markdown
from wheeliso.models.outputs import output_channel
from wheeliso.units import to_g_cm, to_g_cm2, to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.response import DisturbanceResponse
    from wheeliso.disturbance import ImbalanceCase
    from wheeliso.pipeline import DesignAnalysis
    from wheeliso.spec import Design

__all__ = ["WATERFALL_COLUMNS", "write_report", "report_files"]

#: Figures written with the CSV of their curves beside them (``<stem>.csv``).
_DATA_STEMS = ("campbell", "transmission_static", "transmission_dynamic", "platform_3d",
               "mode_shapes", "transmission_fe_vs_reduced", "waterfall", "control_static",
               "control_dynamic", "control_axial_harmonic", "control_impulse_x",
               "control_impulse_z", "control_gain_study", "spectra", "run_up",
               "actuator_voltage", "clipped_run_up", "placements",
               "control_laws_force", "control_laws_campbell")

#: Columns of ``waterfall.csv``: the outputs at O with their units.
WATERFALL_COLUMNS = ("speed_rpm", "harmonic", "frequency_hz", "Fx_out_N", "Fy_out_N",
                     "Fz_out_N", "Mx_out_N_m", "My_out_N_m", "Mz_out_N_m")


def _harmonic_table(design: Design) -> HarmonicTable | None:
    """The design's harmonic table (the first, if several), or ``None``."""
    return next((d for d in design.disturbances if isinstance(d, HarmonicTable)), None)


def _figure_stems(design: Design) -> list[str]:
    stems = ["campbell", "transmission_static", "transmission_dynamic"]
    if design.platform is not None:
        stems += ["platform_3d", "mode_shapes", "transmission_fe_vs_reduced"]
    if _harmonic_table(design) is not None:
        stems += ["waterfall"]
    if design.spectrum is not None:
        stems += ["spectra"]
    if design.run_up is not None:
        stems += ["run_up"]
    if design.control is not None:
        stems += ["control_static", "control_dynamic", "control_axial_harmonic",
                  "control_impulse_x", "control_impulse_z", "control_gain_study"]
    stems += limit_stems(design)
    if _compares_laws(design):
        from wheeliso.io.control_laws_report import FIGURE_STEMS

        stems += list(FIGURE_STEMS)
    return stems


def _compares_laws(design: Design) -> bool:
    """Whether the design has ``[[control.compare]]`` (control_laws.csv and figures)."""
    return design.control is not None and bool(design.control.compare)


def report_files(design: Design, formats: Sequence[str] = DEFAULT_FORMATS, *,
                 netcdf: bool = False) -> list[str]:
    """Names of the files :func:`write_report` writes for ``design``, in writing order,
    with the figures in ``formats`` (:data:`~wheeliso.io.figure_files.FIGURE_FORMATS`;
    none: no figure files, the CSVs still).

    Known before the analysis runs, so an output folder can be checked first. ``netcdf``:
    also ``results.nc`` (:mod:`wheeliso.io.netcdf`).
    """
    tables = [stem + ".csv" for stem in _figure_stems(design) if stem in _DATA_STEMS]
    tables += ["control_laws.csv"] if _compares_laws(design) else []
    tables += [NETCDF_FILE] if netcdf else []
    figures = FigureWriter(formats)
    return ["summary.json", "summary.md", *tables] + [
        name for stem in _figure_stems(design) for name in figures.names(stem)] + [
        REPORT_HTML]


def write_report(
    analysis: DesignAnalysis, folder: Path, *, log: bool = True,
    provenance: dict[str, Any] | None = None, formats: Sequence[str] = DEFAULT_FORMATS,
    netcdf: bool = False,
) -> tuple[list[str], dict[str, Any]]:
    """Write ``summary.json``, ``summary.md``, the CSV behind each figure and the figures
    (in ``formats``, PNG only by default; none: not drawn; amplitudes on logarithmic axes
    unless ``log`` is false) into ``folder``, then
    ``report.html`` (every figure drawn as inline SVG, text as text: the same SVG as
    ``<stem>.svg`` when SVG is written).

    Returns the names of the files written (:func:`report_files` of the design and
    ``formats``, in that order) and the summary written to ``summary.json``, with
    ``provenance`` in it.
    """
    written: list[str] = []
    summary = summary_dict(analysis, provenance)
    (folder / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n",
                                         encoding="utf-8")
    (folder / "summary.md").write_text(summary_markdown(summary), encoding="utf-8")
    written += ["summary.json", "summary.md"]
    data = _write_data(analysis, folder)
    written += data
    if netcdf:
        from wheeliso.io.netcdf import write_netcdf

        write_netcdf(analysis, folder / NETCDF_FILE, [folder / n for n in data])
        written.append(NETCDF_FILE)
    out = FigureWriter(formats)
    if out.formats:
        written += _figures(analysis, folder, out, log=log)
    written.append(_write_html(summary, folder, written, out))
    expected = report_files(analysis.design, formats, netcdf=netcdf)
    if written != expected:  # report_files is what output folders are checked against
        raise RuntimeError(f"report wrote {written}, report_files promised {expected}")
    return written, summary


def _figures(analysis: DesignAnalysis, folder: Path, out: FigureWriter, *,
             log: bool) -> list[str]:
    """Draw and save every figure of the report, in :func:`report_files` order."""
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    written: list[str] = []
    table = _harmonic_table(analysis.design)
    fig = fixed_figure((13.0, 5.5), right=2.0, top=0.95, wspace=0.18)
    _campbell(analysis, fig)
    written += _save(fig, folder / "campbell", out)

    wheel = analysis.design.wheel
    us, ud = to_g_cm(wheel.static_imbalance), to_g_cm2(wheel.dynamic_imbalance)
    cases: tuple[tuple[ImbalanceCase, str], ...] = (
        ("static", f"static imbalance Us = {us:g} g cm"),
        ("dynamic", f"dynamic imbalance Ud = {ud:g} g cm^2"))
    for case, what in cases:
        fig = fixed_figure((16.0 if case in analysis.rigid_mount else 11.0, 4.5), top=0.8)
        _transmission(analysis, fig, case, log=log)
        fixed_suptitle(fig, f"Transmitted to the spacecraft, {what} "
                       f"({analysis.design.name})", 110)
        written += _save(fig, folder / f"transmission_{case}", out)

    if analysis.platform is not None:
        written += _platform_figures(analysis, folder, cases, out, log=log)
    if table is not None:
        written += _waterfall_figure(analysis, analysis.responses[table.name], folder, out)
    if analysis.spectra is not None:
        written += _save(spectra_figure(analysis), folder / "spectra", out)
    if analysis.run_up is not None:
        written += _save(run_up_figure(analysis.run_up, analysis.design.name, log=log),
                         folder / "run_up", out)
    if analysis.control is not None:
        written += _control_figures(analysis, folder, out)
    for stem in limit_stems(analysis.design):
        written += _save(limit_figure(stem, analysis), folder / stem, out)
    if analysis.control_laws is not None:
        from wheeliso.io.control_laws_report import laws_figures

        for stem, fig in laws_figures(analysis.control_laws).items():
            written += _save(fig, folder / stem, out)
    return written


def _write_data(analysis: DesignAnalysis, folder: Path) -> list[str]:
    """The CSV of each figure's curves (:mod:`wheeliso.io.figure_data`), in
    :func:`report_files` order."""
    from wheeliso.io import figure_data as fd

    writers: dict[str, Any] = {
        "campbell": lambda p: fd.write_campbell_csv(analysis.campbell, p),
        "transmission_static": lambda p: fd.write_transmission_csv(
            analysis.responses["static"], p, rigid=analysis.rigid_mount.get("static")),
        "transmission_dynamic": lambda p: fd.write_transmission_csv(
            analysis.responses["dynamic"], p, rigid=analysis.rigid_mount.get("dynamic")),
    }
    pa = analysis.platform
    if pa is not None:
        writers["platform_3d"] = lambda p: fd.write_mesh_csv(pa.modes, p)
        writers["mode_shapes"] = lambda p: fd.write_mode_shapes_csv(pa.modes, p)
        writers["transmission_fe_vs_reduced"] = lambda p: fd.write_comparison_csv(
            [(case, model, resp) for case in ("static", "dynamic") for model, resp in
             (("FE", analysis.responses[case]), ("reduced", pa.reduced.responses[case]))], p)
    ctl = analysis.control
    if ctl is not None:
        for case in ("static", "dynamic", "axial_harmonic", "impulse_x", "impulse_z"):
            writers[f"control_{case}"] = (
                lambda p, r=ctl.responses[case]: fd.write_controlled_csv(r, p))
        writers["control_gain_study"] = lambda p: fd.write_gain_study_csv(ctl.gain_study, p)
    laws = analysis.control_laws
    if laws is not None:
        from wheeliso.io import control_laws_report as clr

        writers["control_laws_force"] = lambda p: clr.write_laws_force_csv(laws, p)
        writers["control_laws_campbell"] = lambda p: clr.write_laws_campbell_csv(laws, p)
        writers["control_laws"] = lambda p: clr.write_laws_table(laws, p)
    spectra = analysis.spectra
    if spectra is not None:
        writers["spectra"] = lambda p: write_spectra_csv(spectra, p)
    run_up = analysis.run_up
    if run_up is not None:  # the record the envelope is taken from
        writers["run_up"] = lambda p: write_run_up_csv(run_up, p)
    table = _harmonic_table(analysis.design)
    if table is not None:
        writers["waterfall"] = lambda p: _write_waterfall(analysis.responses[table.name], p)
    _limit_writers(analysis, writers)
    names = [n for n in report_files(analysis.design) if n.endswith(".csv")]
    for name in names:
        writers[name[:-4]](folder / name)
    return names


def _write_html(summary: dict[str, Any], folder: Path, written: list[str],
                out: FigureWriter) -> str:
    """``report.html`` from the summary, its Markdown and the images of the figures just
    drawn (none with ``--no-figures``: the page says so)."""
    text = html_report(summary, (folder / "summary.md").read_text(encoding="utf-8"),
                       out.images, written, figures_drawn=bool(out.formats))
    (folder / REPORT_HTML).write_text(text, encoding="utf-8")
    return REPORT_HTML


def _write_waterfall(resp: DisturbanceResponse, path: Path) -> None:
    """One row per (speed, harmonic): the peak amplitude |Y_h| of each output at O.

    Harmonics ``h`` and ``-h`` share the frequency ``|h| W`` and are one sinusoid there
    (:class:`~wheeliso.analysis.response.DisturbanceResponse`): one row, ``harmonic = |h|``.
    """
    names = ["Fx_out", "Fy_out", "Fz_out", "Mx_out", "My_out", "Mz_out"]  # columns 4-9
    amps = {n: resp.amplitudes(n) for n in names}  # (n_harmonics, N) each
    rpm = to_rpm(resp.speeds)
    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(WATERFALL_COLUMNS)
        for j, r in enumerate(rpm):
            for i, h in enumerate(resp.orders):
                f_hz = h * abs(float(resp.speeds[j])) / (2 * np.pi)
                out.writerow([repr(float(r)), repr(h), repr(f_hz),
                              *(repr(float(amps[n][i, j])) for n in names)])


def _waterfall_figure(analysis: DesignAnalysis, resp: DisturbanceResponse,
                      folder: Path, out: FigureWriter) -> list[str]:
    from wheeliso.plot.style import fixed_figure, fixed_suptitle
    from wheeliso.plot.waterfall import plot_waterfall

    fig = fixed_figure((13.0, 5.0), right=1.9, top=0.8, wspace=0.45)
    ax_f, ax_m = fig.subplots(1, 2)
    plot_waterfall(resp, ax_f, campbell=analysis.campbell, title="force at O", unit="N",
                   outputs=("Fx_out", "Fy_out", "Fz_out"))
    plot_waterfall(resp, ax_m, campbell=analysis.campbell, title="moment at O", unit="N m",
                   outputs=("Mx_out", "My_out", "Mz_out"))
    fixed_suptitle(fig, f"Waterfall, {resp.description} ({analysis.design.name})", 110)
    return _save(fig, folder / "waterfall", out)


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


def _control_figures(analysis: DesignAnalysis, folder: Path, out: FigureWriter) -> list[str]:
    """Controlled vs uncontrolled responses, impulse responses and the gain study."""
    from wheeliso.plot.control import plot_gain_study, plot_impulse, plot_time_responses

    res = analysis.control
    assert res is not None
    written: list[str] = []
    for case in ("static", "dynamic", "axial_harmonic"):
        written += _save(plot_time_responses(res, case=case,
                                             note=_limit_note(analysis, case)),
                         folder / f"control_{case}", out)
    for axis in ("x", "z"):
        written += _save(plot_impulse(res, axis=axis), folder / f"control_impulse_{axis}",
                         out)
    limits = analysis.actuator_limits  # always there with [control]
    written += _save(plot_gain_study(res, voltage_limit=None if limits is None else
                                     limits.demand.limit), folder / "control_gain_study", out)
    return written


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


def _platform_figures(analysis: DesignAnalysis, folder: Path,
                      cases: tuple[tuple[ImbalanceCase, str], ...], out: FigureWriter, *,
                      log: bool) -> list[str]:
    from wheeliso.plot import plot_mode_shapes, plot_platform, plot_transmission_comparison
    from wheeliso.plot.response import plot_transmission_difference
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    pa = analysis.platform
    assert pa is not None
    written: list[str] = []
    fig = fixed_figure((7.5, 6.5), left=0.1, right=0.1, bottom=0.1, top=0.4)
    ax = fig.add_subplot(projection="3d")
    plot_platform(pa.modes, ax, h_AO=analysis.design.platform.h_AO if
                  analysis.design.platform else None)
    # a long design name wraps above the view instead of running off the figure
    fixed_suptitle(fig, f"{analysis.design.name}: platform and wheel", 75)
    written += _save(fig, folder / "platform_3d", out)

    fig = fixed_figure((15.0, 8.0), left=0.5, right=0.3, bottom=0.1, top=0.7, wspace=0.25,
                       hspace=0.25)
    n_shapes = pa.modes.frequencies_hz.size
    # labels of the damped modes; undamped shapes beyond them (overdamped when damped)
    types = (list(analysis.at_rest.types) + ["overdamped when damped"] * n_shapes)[:n_shapes]
    plot_mode_shapes(pa.modes, fig, n_modes=pa.modes.frequencies_hz.size, types=types)
    from wheeliso.plot.fe_drawings import MODE_SCALE_FRACTION

    fixed_suptitle(fig, "Mode shapes at rest (FE model, undamped); displacements exaggerated: "
                   f"each mode's largest translation drawn as {MODE_SCALE_FRACTION:.0%} of "
                   "the platform size (grey: at rest)", 120)
    written += _save(fig, folder / "mode_shapes", out)

    fig = fixed_figure((11.0, 11.0), left=0.95, top=0.8, hspace=0.5)
    axes = fig.subplots(3, 2)
    outputs = [output_channel(n) for n in ("Fx_out", "Mx_out")]
    # with piezo layers the FE model is the laminated platform, while Ks (and so the
    # reduced model) is the bare platform's, as the paper's section 3.3 has it: say so
    fe_name, reduced_name = (("FE model", "reduced model (Ks at S)") if pa.bare is None else
                             ("FE model (with its piezo layers)",
                              "reduced model (Ks at S of the bare platform)"))
    for row, (case, what) in enumerate(cases):
        pair = {fe_name: analysis.responses[case], reduced_name: pa.reduced.responses[case]}
        for col, c in enumerate(outputs):
            plot_transmission_comparison(pair, axes[row, col], output=c.name, log=log,
                                         speed_range=analysis.speed_range,
                                         title=f"{c.words}, {what}")
    diffs = {f"{case} imbalance": (analysis.responses[case], pa.reduced.responses[case])
             for case, _ in cases}
    for col, c in enumerate(outputs):
        plot_transmission_difference(diffs, axes[2, col], output=c.name,
                                     speed_range=analysis.speed_range,
                                     title=f"{c.symbol} at O: reduced model / FE model")
    fixed_suptitle(fig, "FE model vs reduced model from its equivalent support (Ks at S)")
    written += _save(fig, folder / "transmission_fe_vs_reduced", out)
    return written


def _save(fig: Any, stem: Path, out: FigureWriter) -> list[str]:
    return out.save(fig, stem)


def _limit_writers(analysis: DesignAnalysis, writers: dict[str, Any]) -> None:
    """The CSV writers of the actuator limits and the placement (io.limits_report)."""
    from wheeliso.io import limits_report as lr

    lim, ranking = analysis.actuator_limits, analysis.placement
    if lim is not None:
        writers["actuator_voltage"] = lambda p: lr.write_voltage_csv(lim.demand, p)
        if lim.clipped is not None:
            clipped = lim.clipped
            writers["clipped_run_up"] = lambda p: lr.write_clipped_csv(clipped, p)
    if ranking is not None:
        writers["placements"] = lambda p: lr.write_placements_csv(ranking, p)
