"""Run-up and run-down transients: the response while the spin speed changes.

The spine is integrated at the speed ``W(t)`` of a :class:`~wheeliso.disturbance.SpeedProfile`
(:mod:`wheeliso.analysis.speed_varying`: ``M q'' + (C + W G1) q' + (K + W' G1) q = B u``,
exact piecewise-LTI steps of the exponential midpoint rule). Each harmonic of order ``h``
runs on the phase ``h theta(t)``, ``theta = integral of W dt``, with its amplitude at the
current speed (``C W(t)^2`` for imbalance and tables) plus, for disturbances that have one
(:class:`~wheeliso.disturbance.AcceleratingDisturbance`: the imbalance), the term of the
angular acceleration (``Us dW/dt`` tangential). Harmonic tables (empirical, measured at
constant speeds) have none.

Step rule
---------
One step per output sample, ``dt = 2 pi / (samples_per_period * max|h| * max|W|)``
(shortened so whole steps fill the profile): ``samples_per_period`` (default 32) samples
per period of the highest excitation frequency. At constant speed the steps are exact; at
a varying one the error is second order in ``dt`` and driven by the speed's change per step
(tests/verification/test_run_up.py: halving the step moves the envelope by less than
:data:`STEP_TOLERANCE`).

Envelope
--------
The record is cut into windows of one period of the lowest harmonic (one revolution for
the imbalance, counted on ``integral of |W| dt``). The envelope of a channel is its largest
``|y|`` in each window: each local maximum of the samples refined by a parabola through it
and its neighbours (the sampled peak of a sinusoid at 32 samples per period is low by up
to ``1 - cos(pi / 32) = 0.5 %``; refined, by about 1e-5), and the values at the window's
edges interpolated (where ``|y|`` grows or decays through the window); it is placed at the
speed of the window's middle sample. Channels: the six outputs at O and the radial resultants
``F_radial_out = sqrt(Fx_out^2 + Fy_out^2)`` and ``M_radial_out`` (for a load turning with
the spin their steady value is the constant magnitude of the rotating vector). The steady
amplitude beside it is that of
:func:`~wheeliso.analysis.response.disturbance_response` to the same disturbances at the
envelope's speeds (and at the critical speeds in the profile's range): ``sum_h |Y_h|``, the
peak bound, which a single harmonic reaches.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.response import disturbance_response, harmonic_response
from wheeliso.analysis.run_up_envelope import (
    edge_values,
    envelope,
    peak_samples,
    refined_magnitude,
    windows,
)
from wheeliso.analysis.run_up_result import InitialState, RunUpPeak, RunUpResult
from wheeliso.analysis.speed_varying import StepForcing, integrate_speed_varying
from wheeliso.disturbance import (
    AcceleratingDisturbance,
    Disturbance,
    Harmonic,
    Imbalance,
    SpeedProfile,
)
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.progress import ProgressLike, Stages
from wheeliso.wheel import Wheel

__all__ = ["DEFAULT_SAMPLES_PER_PERIOD", "INITIAL_STATES", "MAX_RUN_UP_SAMPLES",
           "RADIAL_CHANNELS", "STEP_TOLERANCE", "DisturbanceSum", "RunUpPeak", "RunUpResult",
           "RunUpSettings", "run_up", "run_up_disturbances", "run_up_samples"]

log = logging.getLogger("wheeliso.analysis")

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Most samples (= steps) of one run-up: 2e6 samples hold 16 MB per output and the CSV
#: about 100 bytes per sample; at the default rate a 0-6000 rpm imbalance run-up of 60 s
#: has 1.9e5.
MAX_RUN_UP_SAMPLES = 2_000_000
DEFAULT_SAMPLES_PER_PERIOD = 32
#: Fewest and most samples per period of the highest excitation frequency.
MIN_SAMPLES_PER_PERIOD = 8
MAX_SAMPLES_PER_PERIOD = 1024
#: ``"steady"``: the wheel ran at the first speed long enough to be in its steady state;
#: ``"rest"``: it starts from rest (zero displacement and velocity) at the first speed.
INITIAL_STATES: tuple[InitialState, ...] = ("steady", "rest")
#: Relative change of the envelope when the step is halved, at the default rate
#: (pinned by tests/verification/test_run_up.py).
STEP_TOLERANCE = 1e-3
#: The radial resultants: (channel, x output, y output).
RADIAL_CHANNELS = (("F_radial_out", "Fx_out", "Fy_out"), ("M_radial_out", "Mx_out", "My_out"))


@dataclass(frozen=True)
class RunUpSettings:
    """What a design's ``[run_up]`` asks for.

    Attributes
    ----------
    profile : SpeedProfile
        The spin speed over time.
    samples_per_period : int
        Samples (= steps) per period of the highest excitation frequency.
    initial : {"steady", "rest"}
        The state at the first speed (:data:`INITIAL_STATES`).
    """

    profile: SpeedProfile
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD
    initial: InitialState = "steady"

    def __post_init__(self) -> None:
        spp = self.samples_per_period
        if isinstance(spp, bool) or not isinstance(spp, int) or not (
                MIN_SAMPLES_PER_PERIOD <= spp <= MAX_SAMPLES_PER_PERIOD):
            raise InputError(f"samples_per_period must be a whole number in "
                             f"[{MIN_SAMPLES_PER_PERIOD}, {MAX_SAMPLES_PER_PERIOD}], got {spp!r}")
        if self.initial not in INITIAL_STATES:
            raise InputError(f"initial state must be one of {', '.join(INITIAL_STATES)}, got "
                             f"{self.initial!r}")


@dataclass(frozen=True)
class DisturbanceSum:
    """Several disturbances acting at once: their harmonics side by side (the steady
    response superposes those of one frequency)."""

    parts: tuple[Disturbance, ...]

    @property
    def name(self) -> str:
        """The parts' names joined by ``+``."""
        return "+".join(d.name for d in self.parts)

    @property
    def description(self) -> str:
        """The parts' descriptions joined by ``+``."""
        return " + ".join(d.description for d in self.parts)

    def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
        """Every part's harmonics."""
        return tuple(h for d in self.parts for h in d.harmonics(wheel, speeds))


def run_up_disturbances(disturbances: Sequence[Disturbance]) -> tuple[Disturbance, ...]:
    """The disturbances that drive a design's run-up: all of them, except that the static
    and dynamic imbalance are left out when the combined one (their sum) is there."""
    combined = any(isinstance(d, Imbalance) and d.case == "combined" for d in disturbances)
    return tuple(d for d in disturbances if not (
        combined and isinstance(d, Imbalance) and d.case != "combined"))


def _top_frequency(profile: SpeedProfile, disturbances: Sequence[Disturbance],
                   wheel: Wheel) -> tuple[float, float]:
    """Highest excitation frequency ``max|h| max|W|`` [rad/s] and the lowest ``|h|``."""
    orders = [abs(h.order) for d in disturbances
              for h in d.harmonics(wheel, [profile.max_abs_speed])]
    if not orders:
        raise InputError("a run-up needs a disturbance with at least one harmonic")
    top = max(orders) * profile.max_abs_speed
    if top <= 0.0:
        raise InputError("the speed profile never spins the wheel (every speed is 0): "
                         "nothing is excited")
    return top, min(orders)


def run_up_samples(profile: SpeedProfile, disturbances: Sequence[Disturbance], wheel: Wheel,
                   samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD) -> int:
    """Samples (= steps + 1) of the run-up by the step rule (module docstring), checked.

    Raises
    ------
    InputError
        No harmonic, a profile that never spins or turns the wheel less than one period of
        the lowest harmonic (no envelope), more than :data:`MAX_RUN_UP_SAMPLES` samples.
    """
    top, h_min = _top_frequency(profile, disturbances, wheel)
    turns = profile.turned() * h_min / (2.0 * math.pi)
    if turns < 1.0:
        raise InputError(f"the speed profile turns the wheel {turns / h_min:.3g} revolutions, "
                         f"less than one period of its lowest harmonic ({1 / h_min:g} "
                         "revolutions): no envelope; lengthen the run")
    # whole steps of at most the rule's dt; 1e-12 keeps round-off from adding a step
    steps = profile.duration * samples_per_period * top / (2.0 * math.pi) * (1.0 - 1e-12)
    # a count beyond 1e15 (duration_s = 1e300, or inf past 1.8e308) stays a float
    n: float = max(math.ceil(steps), 1) + 1 if steps < 1e15 else steps + 1.0
    if n > MAX_RUN_UP_SAMPLES:
        shown = f"{n}" if n < 1e9 else f"{n:.3g}"  # not 300 digits
        raise InputError(f"the run-up needs {shown} samples (the duration "
                         f"{profile.duration:g} s "
                         f"x samples_per_period {samples_per_period} x the highest "
                         f"excitation frequency {top / (2 * math.pi):.4g} Hz); at most "
                         f"{MAX_RUN_UP_SAMPLES} (MAX_RUN_UP_SAMPLES)")
    return int(n)


def _harmonic_arrays(system: SecondOrderSystem, wheel: Wheel,
                     disturbances: Sequence[Disturbance], speeds: FloatArray,
                     accelerations: FloatArray) -> dict[float, ComplexArray]:
    """Input phasors (len(speeds), m) per order: ``F(W) + Fa W'`` summed over the
    disturbances (:class:`~wheeliso.disturbance.AcceleratingDisturbance` for ``Fa``)."""
    out: dict[float, ComplexArray] = {}

    def add(h: Harmonic, factor: FloatArray | float) -> None:
        F = out.setdefault(h.order, np.zeros((speeds.size, system.n_inputs), dtype=complex))
        for name, v in h.phasors.items():
            if v.shape != (speeds.size,):
                raise InputError(f"harmonic {h.order:g}: phasors of {name!r} have shape "
                                 f"{v.shape}, expected ({speeds.size},)")
            F[:, system.input_index(name)] += v * factor

    for d in disturbances:
        for h in d.harmonics(wheel, speeds):
            add(h, 1.0)
        if isinstance(d, AcceleratingDisturbance):
            for h in d.acceleration_harmonics(wheel, speeds):
                add(h, accelerations)
    return out


def _steady_start(system: SecondOrderSystem, wheel: Wheel,
                  disturbances: Sequence[Disturbance], speed: float) -> FloatArray:
    """``[q, q']`` at ``t_0`` of the steady state at the constant speed ``speed``."""
    F = _harmonic_arrays(system, wheel, disturbances, np.array([speed]), np.zeros(1))
    q = np.zeros(system.n_dofs)
    dq = np.zeros(system.n_dofs)
    for h, Fh in F.items():
        X = harmonic_response(system, [speed], Fh, frequencies=[h * speed]).dofs[0]
        q += X.real
        dq += (1j * h * speed * X).real
    return np.concatenate([q, dq])


def _channels(system: SecondOrderSystem, Y: FloatArray) -> tuple[tuple[str, ...], FloatArray]:
    names = list(system.outputs)
    cols = [Y]
    for name, xn, yn in RADIAL_CHANNELS:
        if xn in system.outputs and yn in system.outputs:
            names.append(name)
            cols.append(np.hypot(Y[:, system.output_index(xn)],
                                 Y[:, system.output_index(yn)])[:, None])
    return tuple(names), np.hstack(cols)


def _steady(system: SecondOrderSystem, wheel: Wheel, disturbances: Sequence[Disturbance],
            speeds: FloatArray, channels: tuple[str, ...]) -> FloatArray:
    resp = disturbance_response(system, wheel, DisturbanceSum(tuple(disturbances)), speeds)
    radial = {c: (x, y) for c, x, y in RADIAL_CHANNELS}
    return np.array([resp.resultant(*radial[c]) if c in radial else resp.amplitude(c)
                     for c in channels]).reshape(len(channels), speeds.size)


def _critical_in_range(critical: Sequence[CriticalSpeed], names: set[str],
                       profile: SpeedProfile) -> tuple[tuple[CriticalSpeed, ...], list[float]]:
    """The critical speeds the run's disturbances excite within the profile's speeds, and
    their signed speeds as the profile passes them."""
    lo, hi = profile.speed_range
    kept, signed = [], []
    for c in critical:
        hits = [s for s in (abs(c.speed), -abs(c.speed)) if lo <= s <= hi]
        if hits and names & set(c.excitations):
            kept.append(c)
            signed += hits
    return tuple(kept), signed


def run_up(
    system: SecondOrderSystem,
    wheel: Wheel,
    disturbances: Sequence[Disturbance],
    profile: SpeedProfile,
    *,
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD,
    initial: InitialState = "steady",
    x0: ArrayLike | None = None,
    critical: Sequence[CriticalSpeed] = (),
    progress: ProgressLike = None,
) -> RunUpResult:
    """Response of ``system`` while the wheel follows ``profile`` (module docstring).

    Parameters
    ----------
    system : SecondOrderSystem
        With the inputs the disturbances load (wheeliso models: ``Fx..Tz``).
    wheel : Wheel
        Passed to the disturbances (imbalance amplitudes and phases).
    disturbances : sequence of Disturbance
        Acting together (a design's: :func:`run_up_disturbances`).
    profile : SpeedProfile
        ``W(t)``.
    samples_per_period : int
        Samples (= steps) per period of the highest excitation frequency.
    initial : {"steady", "rest"}
        State at ``t_0``: the steady state at the first speed, or rest.
    x0 : array_like, shape (2 n_dofs,), optional
        ``[q, q']`` at ``t_0`` instead of ``initial``.
    critical : sequence of CriticalSpeed
        Critical speeds (e.g. the pipeline's, marked with the disturbances exciting them);
        those of the run's disturbances in the profile's range are kept and added to the
        steady grid.
    progress : wheeliso.progress.Progress, tqdm bar or callable, optional
        Told of the stages (integration, envelope) and of the samples done after each
        chunk, :func:`run_up_samples` in all (:mod:`wheeliso.progress`); the stages
        also go to the ``wheeliso.analysis`` log.

    Examples
    --------
    A fast run-up through the paper's 644 rpm critical speed peaks lower and later than
    the steady state (13.1 N at 644 rpm):

    >>> from wheeliso import Imbalance, SpeedProfile, reduced_model, rpm, to_rpm
    >>> from wheeliso import zhou_li_2012
    >>> design = zhou_li_2012()
    >>> system = reduced_model(design.wheel, design.support)
    >>> ru = run_up(system, design.wheel, [Imbalance("combined")],
    ...             SpeedProfile.ramp(rpm(400.0), rpm(900.0), 10.0))
    >>> peak = ru.peak("F_radial_out")
    >>> print(f"{peak.value:.2f} N at {to_rpm(peak.speed):.0f} rpm")
    3.10 N at 695 rpm
    """
    RunUpSettings(profile, samples_per_period, initial)  # validates
    dists = tuple(disturbances)
    _, h_min = _top_frequency(profile, dists, wheel)
    n = run_up_samples(profile, dists, wheel, samples_per_period)
    t = np.linspace(profile.start, profile.times[-1], n)
    theta, w, a = profile.angle(t), profile.speed(t), profile.acceleration(t)
    dt = float(t[1] - t[0])
    ws = np.diff(theta) / dt
    steps = _harmonic_arrays(system, wheel, dists, ws, np.diff(w) / dt)
    samples = _harmonic_arrays(system, wheel, dists, w, a)
    forcing = [StepForcing(h, steps[h], samples[h]) for h in steps]
    start = _start_state(system, wheel, dists, initial, x0, float(w[0]))
    stages = Stages.of(progress, total=n, logger=log)
    stages.stage(f"run-up: {n} samples over {profile.times[-1] - profile.start:g} s")
    Y = integrate_speed_varying(system, t, theta, w, a, forcing, start,
                                progress=stages.advance)
    stages.stage("run-up: envelope and steady state")
    result = _result(system, wheel, dists, profile, t, w, ws, Y, h_min, critical,
                     samples_per_period, initial)
    stages.done()
    return result


def _start_state(system: SecondOrderSystem, wheel: Wheel, dists: tuple[Disturbance, ...],
                 initial: InitialState, x0: ArrayLike | None, w0: float) -> FloatArray:
    """``[q, q']`` at the run-up's start: ``x0`` when given, else the steady state at the
    first speed ``w0`` [rad/s] or rest (``initial``)."""
    if x0 is not None:
        start = np.asarray(x0, dtype=float).reshape(-1)
        if start.size != 2 * system.n_dofs:
            raise InputError(f"x0 must hold {2 * system.n_dofs} values [q, q'], got "
                             f"{start.size}")
        return start
    if initial == "steady":
        return _steady_start(system, wheel, dists, w0)
    return np.zeros(2 * system.n_dofs)


def _result(system: SecondOrderSystem, wheel: Wheel, dists: tuple[Disturbance, ...],
            profile: SpeedProfile, t: FloatArray, w: FloatArray, ws: FloatArray,
            Y: FloatArray, h_min: float, critical: Sequence[CriticalSpeed],
            samples_per_period: int, initial: InitialState) -> RunUpResult:
    """Envelope, peaks and the steady amplitude beside them."""
    dt = float(t[1] - t[0])
    channels, values = _channels(system, Y)
    turned = np.concatenate([[0.0], np.cumsum(np.abs(ws) * dt)])
    period = 2.0 * np.pi / h_min
    starts = windows(turned, period)
    if starts.size < 2:  # run_up_samples refuses such profiles; round-off at the edge
        raise InputError("the speed profile turns the wheel less than one period of its "
                         "lowest harmonic: no envelope; lengthen the run")
    refined = refined_magnitude(values)
    centres = (starts[:-1] + starts[1:] - 1) // 2
    crit, crit_speeds = _critical_in_range(critical, {d.name for d in dists}, profile)
    steady_speeds = np.unique(np.concatenate([w[centres], crit_speeds]))
    peaks, at = peak_samples(refined, starts)
    return RunUpResult(
        times=t, speeds=w, outputs=Y, output_names=system.outputs, channels=channels,
        envelope_times=t[centres], envelope_speeds=w[centres],
        envelope=envelope(refined, starts, edge_values(values, turned, starts, period)),
        steady_speeds=steady_speeds,
        steady=_steady(system, wheel, dists, steady_speeds, channels),
        peak_values=peaks, peak_speeds=w[at], peak_times=t[at], critical=crit,
        disturbances=tuple(d.name for d in dists),
        description=" + ".join(d.description for d in dists), profile=profile,
        time_step=dt, samples_per_period=samples_per_period, initial=initial,
        window_revolutions=1.0 / h_min)
