"""The figures of the report, one row each (``FIGURES``): stem, when it applies to a
design, how it is drawn, the CSV of its curves and its caption.

The report (:mod:`~wheeliso.io.reports.write`) loops over this table: :func:`figures_of`
of a design lists its figures in writing order, for ``report_files`` and ``write_report``
alike, and :mod:`wheeliso.io.reports.captions` reads the captions from it.
Adding a figure to the report is one row here and one drawing function in :mod:`wheeliso.plot`.

The table lives in ``io``, not in ``plot``: a row's test reads the design and its data
writer is one of ``io``'s CSV writers, while ``plot`` is imported only lazily, inside the
drawing functions of :mod:`~wheeliso.io.reports.figure_draws`
(tests/unit/test_layering.py), so a run without figures never
imports matplotlib's side of wheeliso.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso.io.reports import figure_data as fd
from wheeliso.io.reports import limits_files as lr
from wheeliso.io.reports import payload_waterfall as pw
from wheeliso.io.reports import pointing_files as pf
from wheeliso.io.reports.figure_draws import (
    _always,
    _clipped,
    _control,
    _draw_campbell,
    _draw_control_case,
    _draw_fe_vs_reduced,
    _draw_gain_study,
    _draw_impulse,
    _draw_law,
    _draw_mode_shapes,
    _draw_platform_3d,
    _draw_transmission,
    _draw_waterfall,
    _placement,
    _platform,
    _some,
    _waterfall_response,
    _write_controlled,
    _write_fe_vs_reduced,
    _write_law,
    compares_laws,
    harmonic_table,
)
from wheeliso.io.reports.run_up_files import run_up_figure, write_run_up_csv
from wheeliso.io.reports.spectra_files import spectra_figure, write_spectra_csv

if TYPE_CHECKING:
    from wheeliso.pipeline import DesignAnalysis
    from wheeliso.spec import Design

__all__ = ["ReportFigure", "FIGURES", "drawing_order", "figures_of", "harmonic_table",
           "compares_laws"]


@dataclass(frozen=True)
class ReportFigure:
    """One figure of the report: ``<stem>.<format>`` and, with ``data``, ``<stem>.csv``."""

    #: File stem (``"campbell"``): the figure's files and its CSV are named for it.
    stem: str
    #: Whether a design has this figure (known before the analysis runs).
    applies: Callable[[Design], bool]
    #: ``draw(analysis, log)``: the matplotlib figure (``log``: logarithmic amplitude axes).
    draw: Callable[[DesignAnalysis, bool], Any]
    #: ``data(analysis, path)`` writes the CSV of the figure's curves; ``None``: no CSV.
    data: Callable[[DesignAnalysis, Path], None] | None
    #: What the figure shows and how it was computed (printed under it in ``report.html``).
    caption: str
    #: The stem of the CSV ``data`` writes, where not the figure's own (two figures drawn
    #: from one table: ``spectra.csv`` beside ``spectra_force`` and ``spectra_moment``).
    table: str | None = None
    #: The figure's drawing time, about, in transmission figures (each 0.35 to 0.55 s CPU
    #: with its PNG; measured on the examples after matplotlib's import; the spectra's
    #: with four sources, the FE figures' on the three-fold platform): the
    #: drawing processes take the costliest first (:func:`drawing_order`), so that the
    #: longest figure is not the last one started while the other core waits.
    cost: float = 1.0

    @property
    def csv(self) -> str:
        """The name of the CSV of the figure's curves (with ``data``)."""
        return f"{self.table or self.stem}.csv"


# Every figure the report can write, in writing order (described in the module docstring;
# no `#:` here, so autodoc does not print the table's repr)
FIGURES: tuple[ReportFigure, ...] = (
    ReportFigure(
        "campbell", _always, _draw_campbell,
        lambda a, p: fd.write_campbell_csv(a.campbell, p), cost=0.8, caption=(
        "Campbell diagram: the damped natural frequencies against spin speed, full view and "
        "a local view of the low speeds. Branches are tracked from speed to speed by "
        "eigenvector similarity (MAC) and styled by their whirl direction or mode type; the "
        "lines omega = k Omega are the excitation orders (each labelled with its k where it "
        "leaves the view, where there is room; the legend lists the orders, the first "
        "eight and how many there are); critical speeds "
        "(crossings, "
        "refined by Brent's method to 1e-6 rad/s) are marked filled where a disturbance of "
        "the design excites them. The working speed range is shaded. Branches carry short "
        "names (1F, 1B: first forward and backward whirl; axial; rotation). One legend "
        "beside both views lists what at least one of them shows (e.g. the working range, "
        "shaded in the full view, may lie beyond the local one).")),
    ReportFigure(
        "transmission_static", _always, _draw_transmission("static"),
        lambda a, p: fd.write_transmission_csv(a.responses["static"], p,
                                               rigid=a.rigid_mount.get("static")), caption=(
        "Steady force and moment transmitted to the spacecraft at O against spin speed, for "
        "the static imbalance Us alone: the complex amplitudes of the linear model solved at "
        "each speed, beside the input force at the wheel; in the middle, the isolator's "
        "transmissibility: the force at O over the force of the same load on a rigid mount "
        "(the wheel bolted at O), below the dashed 1 where the isolator isolates. Peak "
        "amplitudes; logarithmic axes, four "
        "decades below the peak; an output below 1e-9 of the largest of its panel is "
        "round-off of a channel zero by symmetry and is named in the legend's title, not "
        "drawn.")),
    ReportFigure(
        "transmission_dynamic", _always, _draw_transmission("dynamic"),
        lambda a, p: fd.write_transmission_csv(a.responses["dynamic"], p,
                                               rigid=a.rigid_mount.get("dynamic")), caption=(
        "The same for the dynamic imbalance Ud alone: moment input at the wheel, force and "
        "moment at O.")),
    ReportFigure(
        "platform_3d", _platform, _draw_platform_3d,
        lambda a, p: fd.write_mesh_csv(_some(a.platform).modes, p), cost=0.7, caption=(
        "The finite element mesh of the platform: the beam elements of the folds "
        "(horizontal and vertical beams), the rigid links from the wheel centre of mass to "
        "the plate nodes, the wheel's outline, the clamped base nodes, the plate centre A "
        "and the point O of the mounting plane below it.")),
    ReportFigure(
        "mode_shapes", _platform, _draw_mode_shapes,
        lambda a, p: fd.write_mode_shapes_csv(_some(a.platform).modes, p), cost=1.2, caption=(
        "The lowest undamped mode shapes of the FE model at rest, drawn from the nodal "
        "displacements of each mode over the undeformed mesh (grey), exaggerated: each "
        "mode's largest translation drawn as 15 % of the platform size.")),
    ReportFigure(
        "transmission_fe_vs_reduced", _platform, _draw_fe_vs_reduced, _write_fe_vs_reduced,
        cost=1.6, caption=(
        "Force and moment at O from the FE model (its modal basis) beside the reduced 6-DOF "
        "model built from the platform's equivalent support (Ks and h_AS from the effective "
        "stiffness at A), for the static and the dynamic imbalance, on logarithmic axes; "
        "the bottom row is the ratio of their amplitudes, reduced over FE, in dB at each "
        "speed (signed: below 0 dB the reduced model under-predicts; the reduced model "
        "interpolated onto the FE model's speeds). With piezo layers the FE model carries "
        "them while Ks is the bare platform's (the paper's section 3.3), so the two differ "
        "by the layers' stiffness too, as the legend says.")),
    ReportFigure(
        "waterfall", lambda d: harmonic_table(d) is not None, _draw_waterfall,
        lambda a, p: fd.write_waterfall_csv(_waterfall_response(a), p), caption=(
        "Waterfall of the harmonic table: each harmonic's steady amplitude at O, at its "
        "frequency h Omega, against spin speed, in log colour (where the speeds are "
        "denser than the markers, each marker is the largest amplitude of the speeds it "
        "covers; waterfall.csv holds every speed); the natural-frequency branches of the "
        "Campbell diagram overlaid, on a logarithmic frequency axis (from half the lowest "
        "natural frequency) so the low crossings get room.")),
    ReportFigure(  # the spectra in two figures, so that two processes share them
        "spectra_force", lambda d: d.spectrum is not None,
        lambda a, log: spectra_figure(a, "force"),
        lambda a, p: write_spectra_csv(_some(a.spectra), p), table="spectra", cost=1.8,
        caption=(
        "Spectra of the forces at O, one row per source: the one-sided PSD of each force "
        "and its cumulative RMS against frequency, on the isolator and hard-mounted (rigid "
        "base at O). A harmonic disturbance is averaged over the wheel-speed distribution "
        "(each harmonic's power spread over the frequencies its speeds visit, on a speed "
        "grid refined at the crossings); a broadband load PSD goes through |H|^2 of the "
        "model at its speed. An output zero on a mount (e.g. the force of a dynamic "
        "imbalance, a couple, hard-mounted) is named in its panel's legend, not drawn; "
        "spectra.csv holds every curve of this figure and the next.")),
    ReportFigure(
        "spectra_moment", lambda d: d.spectrum is not None,
        lambda a, log: spectra_figure(a, "moment"), None, table="spectra", cost=1.8, caption=(
        "The same for the moments at O (e.g. Mz of an imbalance, zero on both mounts, is "
        "named in the legend).")),
    ReportFigure(  # the CSV is the record the envelope is taken from
        "run_up", lambda d: d.run_up is not None,
        lambda a, log: run_up_figure(_some(a.run_up), a.design.name, log=log),
        lambda a, p: write_run_up_csv(_some(a.run_up), p), caption=(
        "Run-up (or run-down) transient: the envelope at O, the largest |y| in each "
        "revolution of the wheel, against spin speed (solid), beside the steady amplitude at "
        "constant speed (dashed), for the radial resultants sqrt(Fx^2 + Fy^2), "
        "sqrt(Mx^2 + My^2) and the axial components. The record (run_up.csv) is integrated "
        "by exact piecewise-LTI steps at the varying speed, each harmonic on the phase "
        "h integral(Omega dt), with the imbalance's tangential load; the run's peak is "
        "marked, the critical speeds dotted.")),
    ReportFigure(
        "campbell_structure", pf.has_structure, pf.draw_campbell_structure,
        lambda a, p: fd.write_campbell_csv(pf.coupled_of(a).campbell, p), caption=(
        "Campbell diagram of the wheel on its isolator coupled to the structure: the damped "
        "natural frequencies of the coupled system (the structure's modes among them) "
        "against spin speed, tracked and styled as in the Campbell diagram on the rigid "
        "mount; a mode with little motion of the wheel (a mode of the structure, or of the "
        "isolator alone) is drawn as such. The view reaches 1.2 times the highest "
        "excitation line or the sixth elastic mode at rest, whichever is higher "
        "(campbell_structure.csv holds every branch). The lines are each wheel's orders "
        "omega = |h r| |Omega| (h the settings' harmonic orders, r the wheel's speed "
        "ratio); their crossings, refined by Brent's method, are the coupled critical "
        "speeds of summary.md.")),
    ReportFigure(
        "waterfall_payload", pw.has_payload_waterfall, pw.draw_payload_waterfall,
        pw.write_payload_waterfall_csv, caption=(
        "Waterfall of the harmonic table at the payload of the wheel on the structure: "
        "each harmonic's steady amplitude (the largest over the payload nodes' three "
        "translations [µm], left, and three rotations [µrad], right), at its frequency "
        "h Omega, against spin speed, in log colour, with the coupled Campbell diagram's "
        "branches overlaid; with several wheels, the first wheel's harmonics "
        "(waterfall_payload.csv holds every speed, node and axis).")),
    ReportFigure(
        "los_speed", pf.has_pointing, pf.draw_los_speed,
        lambda a, p: pf.write_los_speed_csv(pf.pointing_of(a), p), caption=(
        "The line of sight against wheel speed, one panel per line of sight [µrad]: the "
        "deterministic lines (every harmonic of the design's disturbances at each working "
        "speed through the coupled model and the sensitivity matrix, lines of one "
        "frequency added as phasors, several wheels' in phase) as their peak bound sum |A| "
        "(the bound on the lines' APE, exact for one line) and their RMS over time "
        "sqrt(sum |A|^2 / 2), with that RMS averaged over the working speeds (uniform "
        "density, the summary's speed-averaged RMS) dotted. The worst speed (largest "
        "peak) is circled. With a broadband PSD, the random part's RMS (at its one "
        "speed) is the purple dotted line. Each "
        "requirement of the budget on the line of sight is drawn as its limit (dashed) "
        "and as its value n_sigma sigma + D at its worst speed (diamond), the number its "
        "verdict compares; requirements with windows (RPE, MPE, PDE) weight the lines, so "
        "their values differ from the peak bound.")),
    ReportFigure(
        "los_lines", pf.has_pointing, pf.draw_los_lines,
        lambda a, p: pf.write_los_lines_csv(pf.pointing_of(a), p), caption=(
        "The deterministic lines of each line of sight at its worst speed: the amplitude "
        "|A| of each line against its frequency (stems, the largest labelled with their "
        "harmonic order h = 2 pi f / |Omega|) and the cumulative RMS over time "
        "sqrt(sum of |A|^2 / 2 over the lines up to f), whose steps show which harmonics "
        "contribute; its last value is the lines' RMS at that speed.")),
    ReportFigure(
        "los_psd", pf.has_random_los, pf.draw_los_psd,
        lambda a, p: pf.write_los_psd_csv(pf.pointing_of(a), p), caption=(
        "The random part of the line of sight: the one-sided PSD of each line of sight "
        "[µrad^2/Hz], T H S_u H^H T^T of the broadband load PSD through the coupled model "
        "at its speed, and its cumulative RMS sqrt(integral of S df up to f) (trapezoids "
        "on the PSD's grid, from its lowest frequency) on a linear axis, whose steps show "
        "the modes that contribute; the natural frequencies of the coupled system at rest "
        "are the thin grey lines.")),
    ReportFigure(
        "los_psd_distributed", pf.has_distributed_los, pf.draw_los_psd_distributed,
        lambda a, p: pf.write_distributed_psd_csv(pf.pointing_of(a), p), caption=(
        "The wheels' harmonics over the speed distribution of [spectrum]: the one-sided "
        "PSD of each line of sight [µrad^2/Hz], each wheel's harmonic lines T Y_payload "
        "spread over the frequencies its speed visits (its speed ratio times the "
        "distribution's speeds) with the density of its speed, the wheels uncorrelated "
        "(their PSDs added), and its cumulative RMS on a linear axis; the natural "
        "frequencies of the coupled system at rest are the thin grey lines. The second "
        "set of the budget's verdicts judges this PSD plus the broadband one.")),
    ReportFigure(
        "control_static", _control, _draw_control_case("static"),
        _write_controlled("static"), caption=(
        "Displacement x and tilt alpha of the wheel centre of mass, force Fx and moment Mx "
        "at O, without and with velocity feedback, for the static imbalance at the "
        "evaluation speed: exact LTI time responses of the open and closed loop from rest. "
        "A record of many cycles is drawn as its amplitude envelope (the largest |y| over "
        "spans of about two cycles) on a logarithmic axis, so the controlled amplitude "
        "reads beside the uncontrolled one; the steady amplitudes (largest |y| over the "
        "last tenth) are written in each panel.")),
    ReportFigure(
        "control_dynamic", _control, _draw_control_case("dynamic"),
        _write_controlled("dynamic"), caption=(
        "The same four signals without and with control for the dynamic imbalance.")),
    ReportFigure(
        "control_axial_harmonic", _control, _draw_control_case("axial_harmonic"),
        _write_controlled("axial_harmonic"), caption=(
        "Axial displacement z of the wheel centre of mass and axial force Fz at O, without "
        "and with control, for the axial harmonic load of the paper's study.")),
    ReportFigure(
        "control_impulse_x", _control, _draw_impulse("x"),
        _write_controlled("impulse_x"), caption=(
        "Response to a lateral impulse at the wheel, without and with control: each force "
        "at O over time and its single-sided amplitude spectrum 2|FFT|/N of the record [N] "
        "(log; it scales with the record's length, so compare the two loops, not runs of "
        "different lengths), the wheel centre of mass's "
        "displacements and the actuator voltages with control (more than four distinct "
        "loops: the largest loop's trace inside the band of the largest |Va| of all). A "
        "channel zero by symmetry gets no panel; the title names it.")),
    ReportFigure(
        "control_impulse_z", _control, _draw_impulse("z"),
        _write_controlled("impulse_z"), caption=(
        "The same for an axial impulse at the wheel (the axial motion is decoupled from the "
        "lateral one, so only the axial channels have panels).")),
    ReportFigure(
        "control_gain_study", _control, _draw_gain_study,
        lambda a, p: fd.write_gain_study_csv(_some(a.control).gain_study, p), caption=(
        "Against the feedback gain Gc, at the evaluation speed, for the static imbalance: "
        "the steady amplitude of the force Fx at O (left) and of each actuator voltage, one "
        "line per group of loops with equal voltages (right); closed-loop complex steady "
        "states. The chosen gain is marked, and the actuators' voltage limit dashed "
        "(voltage_limit_V, or the material's derated default).")),
    ReportFigure(
        "actuator_voltage", _control, lambda a, log: lr.limit_figure("actuator_voltage", a),
        lambda a, p: lr.write_voltage_csv(_some(a.actuator_limits).demand, p), caption=(
        "Steady actuator voltage against spin speed: for every speed of the working range "
        "(and the evaluation speed), the closed loop's complex amplitude of each loop's "
        "Va for each disturbance (summed over its harmonics; the largest disturbance and "
        "loop drawn), against the voltage limit (dashed: voltage_limit_V, by default the "
        "material's derated depolarisation field times the actuator-layer thickness).")),
    ReportFigure(
        "clipped_run_up", _clipped, lambda a, log: lr.limit_figure("clipped_run_up", a),
        lambda a, p: lr.write_clipped_csv(_some(_some(a.actuator_limits).clipped), p),
        caption=(
        "A run-up through the evaluation speed with the actuator voltages clipped at the "
        "limit (nonlinear: the plant receives clip(Va)), beside the same run with "
        "unlimited actuators: scipy.integrate.solve_ivp (LSODA, rtol 1e-7, atol 1e-12) on "
        "the control Ritz basis, from the linear steady state at the first speed. Top: "
        "Fx_out; bottom: the loop with the largest voltage, applied against linear, with "
        "the limit; the spin speed on the top axis.")),
    ReportFigure(
        "placements", _placement, lambda a, log: lr.limit_figure("placements", a),
        lambda a, p: lr.write_placements_csv(_some(a.placement), p), caption=(
        "Candidate layer placements ranked by their weakest modal Hankel singular value "
        "(exact two-state Gramians per mode, symmetric pairs measured together) over the "
        "modes that matter (below 1.2 x the top excitation frequency and loaded by the "
        "disturbances); red: a placement that misses one of them (PBH at rest, at the "
        "evaluation speed and at the top speed, or a zero by symmetry). Logarithmic "
        "axis from a decade below the smallest score; a score that is round-off of zero "
        "(at most 1e-9 of the best: a mode missed by symmetry) is marked 0 at its foot.")),
    ReportFigure(
        "control_laws_force", compares_laws, _draw_law("force"), _write_law("force"),
        caption=(
        "Steady force Fx at O against spin speed for every compared control law, beside "
        "the platform with its piezo layers in open loop and the passive platform without "
        "layers, for the static imbalance: each law designed once at the design speed "
        "(the controlled critical speed, dotted) and solved at every speed on the study's "
        "Ritz basis (complex steady state of the closed loop, the law's own states "
        "included).")),
    ReportFigure(
        "control_laws_campbell", compares_laws, _draw_law("campbell"), _write_law("campbell"),
        caption=(
        "Closed-loop Campbell diagrams: for each law, every oscillatory eigenvalue of the "
        "closed loop (plant and controller) below the plot's frequency limit at every "
        "speed of the sweep, coloured by damping ratio, and below it all damping ratios "
        "with their minimum per speed; a law designed at one speed checked at all of them "
        "(the title says whether it stays stable).")),
)


def figures_of(design: Design) -> list[ReportFigure]:
    """The figures the report of ``design`` writes, in writing order."""
    return [f for f in FIGURES if f.applies(design)]


def drawing_order(figs: list[ReportFigure]) -> list[int]:
    """The indices of ``figs`` in the order the drawing processes take them: the
    costliest first (``cost``), equal costs in writing order. The files and the page
    do not depend on it (each figure is drawn alone, ``report.html`` in writing order)."""
    return sorted(range(len(figs)), key=lambda i: -figs[i].cost)
