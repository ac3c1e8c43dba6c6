"""Bounds of design-file values: resource limits and physical ranges.

Every number a user can use to blow up time or memory has an upper bound, and every
physical quantity a range it can physically take; docs/input.md lists them with their
reasons. Messages give the key, the value in the key's unit and the allowed range.
"""

from __future__ import annotations

from wheeliso.disturbance import table as _table
from wheeliso.reading import DESIGN_FILE as _DESIGN_FILE

#: Most speeds in a sweep (the tracked Campbell diagram holds every eigenvector).
MAX_SPEEDS = 20000
#: Largest ``|speed|`` [rpm] of a working range, a sweep top, a control or impulse speed and
#: ``--speed``: spacecraft wheels run below about 10 000 rpm and the fastest
#: energy-storage flywheels near 60 000 rpm; 1e5 rpm is above any built flywheel.
MAX_SPEED_RPM = 100_000.0
#: Largest imbalance phase magnitude [deg]: one turn either way.
MAX_PHASE_DEG = 360.0
#: Largest mass [kg] of the flywheel or the wheel base: 10x the rotor of the ISS control
#: moment gyroscopes (about 100 kg), the heaviest spacecraft momentum devices.
MAX_MASS_KG = 1000.0
#: Smallest mass [kg] of the flywheel or the wheel base: 1 g, below the flywheel of the
#: smallest CubeSat wheels (tens of grams); below it a mass is a typing slip (1e-300).
MIN_MASS_KG = 1.0e-3
#: Largest principal moment of inertia [kg m^2]: a 1000 kg disc of 1.4 m radius.
MAX_INERTIA_KG_M2 = 1000.0
#: Smallest principal moment of inertia [kg m^2]: a 1 g ring of 1 mm radius.
MIN_INERTIA_KG_M2 = 1.0e-9
#: Largest translational stiffness [N/m] at S: 50x the axial stiffness of a solid 10 cm
#: steel cube (2e10 N/m); keeps the eigenproblem well scaled.
MAX_STIFFNESS_N_PER_M = 1.0e12
#: Largest rotational stiffness [N m/rad] at S: the same cube in bending is 2e7 N m/rad.
MAX_ROTATIONAL_STIFFNESS_N_M_PER_RAD = 1.0e10
#: Smallest translational stiffness [N/m] at S (and of a bearing): a 6 kg wheel on 1 N/m
#: sways at 0.07 Hz, far below any isolator (the paper's first mode is near 14 Hz); the
#: eigenproblem then spans 12 decades of stiffness up to MAX_STIFFNESS_N_PER_M.
MIN_STIFFNESS_N_PER_M = 1.0
#: Smallest rotational stiffness [N m/rad]: the paper's wheel (0.03 kg m^2 about x) rocks
#: at 0.03 Hz on 1e-3 N m/rad.
MIN_ROTATIONAL_STIFFNESS_N_M_PER_RAD = 1.0e-3
#: Largest explicit damping [N s/m or N m s/rad]: 200x the critical damping of a 6 kg
#: wheel on the stiffest support allowed (2 sqrt(k m) = 5e6 N s/m).
MAX_DAMPING = 1.0e9
#: Largest stiffness-proportional damping coefficient beta [s] (support and Rayleigh bb):
#: zeta = beta omega / 2 is already 1 at 0.3 Hz.
MAX_DAMPING_BETA_S = 1.0
#: Largest Rayleigh mass coefficient aa [1/s]: zeta = aa / (2 omega) is 1 at 80 Hz.
MAX_RAYLEIGH_ALPHA_PER_S = 1000.0
#: Lengths, widths, thicknesses and heights [m]: at least 1 um (below it a strip is no
#: beam and t^3 underflows the section), at most 10 m (a wheel platform is centimetres
#: tall; this catches millimetres typed into a metre key).
MIN_LENGTH_M = 1.0e-6
MAX_LENGTH_M = 10.0
#: Elastic moduli [Pa]: soft silicone (1e5 Pa) to 10x diamond (1.2e12 Pa).
MIN_MODULUS_PA = 1.0e3
MAX_MODULUS_PA = 1.0e13
#: Densities [kg/m^3]: aerogel (1) to 4x osmium (22 600).
MIN_DENSITY_KG_M3 = 1.0
MAX_DENSITY_KG_M3 = 1.0e5
#: Fewest folded beams: the effective-stiffness method (Eq. 6) fits a diagonal Ks at one
#: point S on the axis, which needs the axisymmetric lateral stiffness (kx = ky) that only
#: three or more equally spaced beams give.
MIN_N_BEAMS = 3
#: Most folded beams (strips that clash are refused by the geometry check anyway).
MAX_N_BEAMS = 32
#: Most beam elements per segment, a bound of accuracy, not of cost: the frequencies
#: converge to 1e-6 by 16 elements, and past 32 the round-off of the assembled stiffness
#: (the smallest eigenvalue of the scaled K falls as elements^-4) outgrows the basis
#: check's tolerance (1e-4): on the paper's 1.5 mm strips the direct solves are within
#: 4.8e-5 of the model solved accurately at 32, 7.8e-5 at 40, 1.4e-4 at 48, 4.6e-4 at 64
#: elements per segment, and every basis (8 or 40 modes, the modes' own round-off) within
#: 4.2e-5 of it at 32, 2.1e-4 at 40, 9.8e-5 at 48, 4.6e-4 at 64: the check refuses 40 and
#: 64 (docs/fe.md, "Where the mesh limits come from").
MAX_ELEMENTS_PER_SEGMENT = 32
#: Most beam elements in the whole platform (every beam's segments x elements per
#: segment; CBARs of a deck), a bound of cost: 16 384 elements are about 98 000 dofs, where
#: the build and K_A take 0.6 s each, the 40 modes 3 s (12 beams of 5 segments) to 12 s
#: (12 beams of 20 segments: clusters of equal local modes), 0.5 GB (docs/fe.md, "Where
#: the mesh limits come from").
MAX_FE_ELEMENTS = 16384
#: Most segments of one fold ([[platform.fold.segment]]): the clearance check compares
#: every pair of segments of the platform (a bracket or a four-fold beam has < 10).
MAX_FOLD_SEGMENTS = 20
#: Smallest modal-basis tolerance: the basis error cannot go below round-off (~1e-12).
MIN_MODAL_TOLERANCE = 1.0e-9
#: Most modes of the control Ritz basis: the state space has twice as many states and
#: the time responses step its matrix exponential 2e6 times at most.
MAX_CONTROL_MODES = 200
#: Most points of the gain study: one complex solve of the full FE model each (the
#: paper's Fig. 16 has 26); 1e7 points hang.
MAX_GAIN_STUDY_POINTS = 1000
#: Largest ``|gain|`` Gc [-] and amplifier constant Rf [Ohm]: 1000x the paper's knee (200)
#: and a 1 GOhm electrometer resistor; the active damping grows as Gc Rf.
MAX_GAIN = 2.0e5
MAX_AMPLIFIER_OHM = 1.0e9
#: Smallest amplifier constant Rf [Ohm]: below 1 Ohm the charge amplifier is a short
#: circuit (the paper's assumed value is 1e5 Ohm, its fit 1.265e5 Ohm).
MIN_AMPLIFIER_OHM = 1.0
#: LQG / H2 weights and noise intensities: 1e-12 .. 1e12 in their units. Only their
#: ratios shape the law, and the Riccati solvers lose the smaller of two weights 24
#: decades apart to round-off; a weight of 1e-300 is a zero, which makes the cost or the
#: noise singular.
MIN_LQG_WEIGHT = 1.0e-12
MAX_LQG_WEIGHT = 1.0e12
#: Piezo layers at most this many times the strip thickness: the laminated-beam model
#: (Euler-Bernoulli, thin layers bonded on the faces) and the fold clearance check assume
#: thin layers (paper: 0.25 mm on 1.5 mm).
MAX_LAYER_TO_STRIP = 2.0
#: Longest records [s]: 2e6 samples of the 1 ms harmonic step and the 0.25 ms impulse
#: step (each signal holds 16 MB per record).
MAX_RECORD_S = 2000.0
MAX_IMPULSE_RECORD_S = 500.0
#: Impulse widths are whole numbers of the 0.25 ms impulse step (exact zoh).
IMPULSE_STEP_S = 2.5e-4
#: Largest force amplitude [N] of the control study's inputs (1000 N is 17x the weight of
#: the 6 kg wheel on Earth; the model is linear, larger values only scale).
MAX_FORCE_N = 1.0e3
#: Harmonic orders k of the lines omega = k Omega: at most 10 orders, each in
#: [0.01, 20], whole or fractional (each order is one crossing search over the whole
#: Campbell diagram; the bounds of each order are a harmonic table's, defined with it).
MAX_HARMONIC_ORDERS = 10
MAX_HARMONIC_ORDER = _table.MAX_ORDER
MIN_HARMONIC_ORDER = _table.MIN_ORDER
#: Longest design name [characters] (a report title).
MAX_NAME_LENGTH = 200
#: Largest design file and study file [bytes] (wheeliso.reading.DESIGN_FILE states why).
MAX_FILE_BYTES = _DESIGN_FILE.max_bytes
#: Largest rigid-mount frequency [Hz] of a two-body wheel's bearing ([wheel.bearing]),
#: given or implied by a stiffness: 10 kHz, above any wheel's own structural modes
#: (tens to hundreds of Hz); a stiffer bearing is the rigid wheel (omit the table), and
#: the eigenproblem would span the isolator's few Hz to it.
MAX_BEARING_FREQUENCY_HZ = 1.0e4
#: Largest frequency limit [Hz] of a design criterion (criteria.*_hz): 100 kHz, ultrasound,
#: above every structural mode a micro-vibration model holds (the bearing bound is 10 kHz).
MAX_CRITERION_FREQUENCY_HZ = 1.0e5
#: Smallest rigid-mount frequency [Hz] of a bearing, given or implied by a stiffness: 1 Hz,
#: below every isolator's modes (the paper's first is near 14 Hz); a softer bearing is no
#: bearing (the flywheel would hang loose in the wheel).
MIN_BEARING_FREQUENCY_HZ = 1.0
#: Most points of a spectrum's frequency grid (spectrum.n_frequencies): spectra.csv has a
#: row per point, source and mount, and each broadband point is one solve per input.
MAX_SPECTRUM_FREQUENCIES = 20000
#: Most bins of a wheel-speed histogram (spectrum.speed_bin_edges_rpm): every edge is a
#: node of each disturbance's speed grid; a speed profile needs tens of bins.
MAX_SPEED_BINS = 1000
#: Largest weight of a speed bin (spectrum.speed_bin_weights, relative time: hours,
#: seconds, counts): 1e15 s is 30 million years; it keeps the sum of 1000 weights finite.
MAX_SPEED_BIN_WEIGHT = 1.0e15
#: Largest actuator voltage limit [V] (control.voltage_limit_V): 10 kV, above any piezo
#: amplifier for bonded layers (PZT layers take a few hundred volts, thick PVDF ~1 kV).
MAX_VOLTAGE_V = 1.0e4
#: Longest clipped run-up [s] (control.clipped_duration_s): the nonlinear integration
#: costs seconds per second of run on the paper's platform (docs/control.md).
MAX_CLIPPED_DURATION_S = 60.0
#: Most designs one study may evaluate (grid points, samples, an optimiser's evaluations):
#: 1e6 reduced designs take about 10 h on one core at the 100 000/h target, and the
#: results file holds about 1 kB per design.
MAX_STUDY_DESIGNS = 1_000_000
