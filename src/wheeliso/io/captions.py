"""What each figure of the report shows and how it was computed: one caption per figure.

The HTML report prints these under the figures; a test checks that every figure
:func:`wheeliso.io.report.report_files` can list has one. Adding a figure to the report
adds its row here.
"""

from __future__ import annotations

__all__ = ["FIGURE_CAPTIONS", "caption"]

FIGURE_CAPTIONS: dict[str, str] = {
    "campbell": (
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
        "shaded in the full view, may lie beyond the local one)."),
    "transmission_static": (
        "Steady force and moment transmitted to the spacecraft at O against spin speed, for "
        "the static imbalance Us alone: the complex amplitudes of the linear model solved at "
        "each speed, beside the input force at the wheel; in the middle, the isolator's "
        "transmissibility: the force at O over the force of the same load on a rigid mount "
        "(the wheel bolted at O), below the dashed 1 where the isolator isolates. Peak "
        "amplitudes; logarithmic axes, four "
        "decades below the peak; an output below 1e-9 of the largest of its panel is "
        "round-off of a channel zero by symmetry and is named in the legend's title, not "
        "drawn."),
    "transmission_dynamic": (
        "The same for the dynamic imbalance Ud alone: moment input at the wheel, force and "
        "moment at O."),
    "platform_3d": (
        "The finite element mesh of the platform: the beam elements of the folds "
        "(horizontal and vertical beams), the rigid links from the wheel centre of mass to "
        "the plate nodes, the wheel's outline, the clamped base nodes, the plate centre A "
        "and the point O of the mounting plane below it."),
    "mode_shapes": (
        "The lowest undamped mode shapes of the FE model at rest, drawn from the nodal "
        "displacements of each mode over the undeformed mesh (grey), exaggerated: each "
        "mode's largest translation drawn as 15 % of the platform size."),
    "transmission_fe_vs_reduced": (
        "Force and moment at O from the FE model (its modal basis) beside the reduced 6-DOF "
        "model built from the platform's equivalent support (Ks and h_AS from the effective "
        "stiffness at A), for the static and the dynamic imbalance, on logarithmic axes; "
        "the bottom row is the ratio of their amplitudes, reduced over FE, in dB at each "
        "speed (signed: below 0 dB the reduced model under-predicts; the reduced model "
        "interpolated onto the FE model's speeds). With piezo layers the FE model carries "
        "them while Ks is the bare platform's (the paper's section 3.3), so the two differ "
        "by the layers' stiffness too, as the legend says."),
    "waterfall": (
        "Waterfall of the harmonic table: each harmonic's steady amplitude at O, at its "
        "frequency h Omega, against spin speed, in log colour (where the speeds are "
        "denser than the markers, each marker is the largest amplitude of the speeds it "
        "covers; waterfall.csv holds every speed); the natural-frequency branches of the "
        "Campbell diagram overlaid, on a logarithmic frequency axis (from half the lowest "
        "natural frequency) so the low crossings get room."),
    "spectra": (
        "Spectra at O: the one-sided PSD of each force and moment and its cumulative RMS "
        "against frequency, on the isolator and hard-mounted (rigid base at O). A harmonic "
        "disturbance is averaged over the wheel-speed distribution (each harmonic's power "
        "spread over the frequencies its speeds visit, on a speed grid refined at the "
        "crossings); a broadband load PSD goes through |H|^2 of the model at its speed. An "
        "output zero on a mount (e.g. the force of a dynamic imbalance, a couple, "
        "hard-mounted) is named in its panel's legend, not drawn."),
    "run_up": (
        "Run-up (or run-down) transient: the envelope at O, the largest |y| in each "
        "revolution of the wheel, against spin speed (solid), beside the steady amplitude at "
        "constant speed (dashed), for the radial resultants sqrt(Fx^2 + Fy^2), "
        "sqrt(Mx^2 + My^2) and the axial components. The record (run_up.csv) is integrated "
        "by exact piecewise-LTI steps at the varying speed, each harmonic on the phase "
        "h integral(Omega dt), with the imbalance's tangential load; the run's peak is "
        "marked, the critical speeds dotted."),
    "control_static": (
        "Displacement x and tilt alpha of the wheel centre of mass, force Fx and moment Mx "
        "at O, without and with velocity feedback, for the static imbalance at the "
        "evaluation speed: exact LTI time responses of the open and closed loop from rest. "
        "A record of many cycles is drawn as its amplitude envelope (the largest |y| over "
        "spans of about two cycles) on a logarithmic axis, so the controlled amplitude "
        "reads beside the uncontrolled one; the steady amplitudes (largest |y| over the "
        "last tenth) are written in each panel."),
    "control_dynamic": (
        "The same four signals without and with control for the dynamic imbalance."),
    "control_axial_harmonic": (
        "Axial displacement z of the wheel centre of mass and axial force Fz at O, without "
        "and with control, for the axial harmonic load of the paper's study."),
    "control_impulse_x": (
        "Response to a lateral impulse at the wheel, without and with control: each force "
        "at O over time and its single-sided amplitude spectrum 2|FFT|/N of the record [N] "
        "(log; it scales with the record's length, so compare the two loops, not runs of "
        "different lengths), the wheel centre of mass's "
        "displacements and the actuator voltages with control (more than four distinct "
        "loops: the largest loop's trace inside the band of the largest |Va| of all). A "
        "channel zero by symmetry gets no panel; the title names it."),
    "control_impulse_z": (
        "The same for an axial impulse at the wheel (the axial motion is decoupled from the "
        "lateral one, so only the axial channels have panels)."),
    "control_gain_study": (
        "Against the feedback gain Gc, at the evaluation speed, for the static imbalance: "
        "the steady amplitude of the force Fx at O (left) and of each actuator voltage, one "
        "line per group of loops with equal voltages (right); closed-loop complex steady "
        "states. The chosen gain is marked, and the actuators' voltage limit dashed "
        "(voltage_limit_V, or the material's derated default)."),
    "actuator_voltage": (
        "Steady actuator voltage against spin speed: for every speed of the working range "
        "(and the evaluation speed), the closed loop's complex amplitude of each loop's "
        "Va for each disturbance (summed over its harmonics; the largest disturbance and "
        "loop drawn), against the voltage limit (dashed: voltage_limit_V, by default the "
        "material's derated depolarisation field times the actuator-layer thickness)."),
    "clipped_run_up": (
        "A run-up through the evaluation speed with the actuator voltages clipped at the "
        "limit (nonlinear: the plant receives clip(Va)), beside the same run with "
        "unlimited actuators: scipy.integrate.solve_ivp (LSODA, rtol 1e-7, atol 1e-12) on "
        "the control Ritz basis, from the linear steady state at the first speed. Top: "
        "Fx_out; bottom: the loop with the largest voltage, applied against linear, with "
        "the limit; the spin speed on the top axis."),
    "placements": (
        "Candidate layer placements ranked by their weakest modal Hankel singular value "
        "(exact two-state Gramians per mode, symmetric pairs measured together) over the "
        "modes that matter (below 1.2 x the top excitation frequency and loaded by the "
        "disturbances); red: a placement that misses one of them (PBH at rest, at the "
        "evaluation speed and at the top speed, or a zero by symmetry). Logarithmic "
        "axis from a decade below the smallest score; a score that is round-off of zero "
        "(at most 1e-9 of the best: a mode missed by symmetry) is marked 0 at its foot."),
    "control_laws_force": (
        "Steady force Fx at O against spin speed for every compared control law, beside "
        "the platform with its piezo layers in open loop and the passive platform without "
        "layers, for the static imbalance: each law designed once at the design speed "
        "(the controlled critical speed, dotted) and solved at every speed on the study's "
        "Ritz basis (complex steady state of the closed loop, the law's own states "
        "included)."),
    "control_laws_campbell": (
        "Closed-loop Campbell diagrams: for each law, every oscillatory eigenvalue of the "
        "closed loop (plant and controller) below the plot's frequency limit at every "
        "speed of the sweep, coloured by damping ratio, and below it all damping ratios "
        "with their minimum per speed; a law designed at one speed checked at all of them "
        "(the title says whether it stays stable)."),
}


def caption(stem: str) -> str:
    """The caption of the figure ``stem`` (``"campbell"``); a KeyError names a figure that
    has none (a test checks that every figure has one)."""
    return FIGURE_CAPTIONS[stem]
