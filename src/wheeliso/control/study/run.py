"""The active-control study of the intelligent platform (Zhou & Li 2012, section 4.3).

:func:`active_control_study` chains the control modules and main's analysis on the wheel
on the FE folded-beam platform and returns every number and curve of the paper's section
4.3 (Table 4, Eq. 32, Figs. 11-16) in one immutable :class:`ActiveControlResult`; the
figures are drawn by :mod:`wheeliso.plot.control` and the summary by
:mod:`wheeliso.io.reports.control_summary`. Nothing here draws or writes files, and
nothing here computes either: this module only orchestrates. Settings live in
:mod:`~wheeliso.control.study.settings`, result types in
:mod:`~wheeliso.control.study.results`, the Ritz basis in
:mod:`~wheeliso.control.study.basis`, the modal checks and Table 4 in
:mod:`~wheeliso.control.study.damping_table`, the records in
:mod:`~wheeliso.control.study.responses` and the control law in
:mod:`~wheeliso.control.laws.law` (default: the paper's velocity
feedback; any :class:`~wheeliso.control.laws.law.ControlLaw` is taken as ``law=``).

Which model each number comes from:

* **full FE system** (every dof): critical speeds are found on a modal reduction of
  ``n_modes`` (Campbell tracking needs a small system; its first six frequencies agree
  with the full model to < 1e-6), then the damping table (``modal``, complex eigenvalues
  and main's mode types, before and after control), the controllability of the first six
  modes (Eq. 32), the stability check of the chosen gain, the harmonic steady amplitudes
  and the gain study (one complex solve per gain);
* **Ritz basis** of ``n_modes`` undamped modes plus the static actuator and input shapes
  (:func:`~wheeliso.control.study.basis.control_basis`, loops projected by
  :func:`~wheeliso.control.study.basis.project_loops`): the time responses
  and the exported ``python-control`` state space (66 states instead of ~900 on the
  paper's platform).

Time responses are exact at the samples (no truncation error in time):

* harmonic inputs (the imbalance of Eqs. 1-5 and the axial force of Fig. 13) are the sum
  of the exact harmonic steady state and the free response that cancels it at ``t = 0``
  (start from rest); the free response is propagated by ``lti_response`` with the exact
  matrix exponential. The step ``dt`` therefore only sets the sampling of the curves:
  1 ms gives > 40 samples per period of every plotted mode (< 25 Hz) and 30 s in 30 001
  samples;
* the rectangular impulse (1 N for 1 ms, Figs. 14-15) is piecewise constant, hence exact
  with ``zoh`` when its width is a whole number of steps: ``impulse_dt = 0.25 ms`` (4
  steps), Nyquist 2 kHz above all modes of interest, 5 s give a 0.2 Hz spectral resolution.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from wheeliso.control.laws.closed_loop import StabilityResult, check_stability, dissipative
from wheeliso.control.laws.law import ClosedLoop, ControlLaw, VelocityFeedback
from wheeliso.control.piezo.layers import PiezoPlatform, piezo_platform
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.basis import control_basis, project_loops
from wheeliso.control.study.controllability import ControllabilityReport, controllability
from wheeliso.control.study.damping_table import (
    check_rayleigh,
    critical_and_basis,
    damping_table,
    forward_critical_speed,
)
from wheeliso.control.study.detuned import detuned_case
from wheeliso.control.study.pencil_modes import closed_modes
from wheeliso.control.study.responses import (
    _harmonic_response as _harmonic_response,  # the former helper, kept importable here
)
from wheeliso.control.study.responses import (
    amplitude_spectra,
    gain_sweep,
    harmonic_signals,
    input_amplitudes,
    law_steady_amplitudes,
    pulse_signals,
    steady_amplitudes,
    time_grid,
)
from wheeliso.control.study.results import (
    ActiveControlResult,
    ControlledResponse,
    DampingRow,
    GainStudy,
    SteadyAmplitudes,
)
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.disturbance import ImbalanceCase, imbalance_phasor
from wheeliso.errors import InputError
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.models.system import SecondOrderSystem
from wheeliso.progress import ProgressLike, Stages
from wheeliso.units import to_rpm
from wheeliso.wheel import Wheel

__all__ = [
    "ActiveControlSettings",
    "ActiveControlResult",
    "DampingRow",
    "SteadyAmplitudes",
    "ControlledResponse",
    "GainStudy",
    "project_loops",
    "control_basis",
    "active_control_study",
    "MODE_LABELS",
    "STUDY_STAGES",
    "control_study_size",
]

log = logging.getLogger("wheeliso.control")

#: Labels of the six platform modes of the damping table, in order (w1..w6: the
#: ordinal names the reference paper also uses; which figure of the paper each record
#: reproduces is in ``wheeliso.papers.zhou_li_2012.printed.FIGURE_LABELS``).
MODE_LABELS = ("w1", "w2", "w3", "w4", "w5", "w6")


_IMBALANCES: tuple[ImbalanceCase, ...] = ("static", "dynamic")
_Phasors = dict[ImbalanceCase, dict[str, complex]]


#: The study's stages, in order: its ``timings`` keys; it reports one unit per stage.
STUDY_STAGES = ("piezo_platform", "critical_speeds", "damping_table_controllability",
                "steady_and_gain_study", "harmonic_time_responses", "impulse_responses",
                "state_space")


def control_study_size() -> int:
    """Units :func:`active_control_study` reports to its ``progress``: one per stage."""
    return len(STUDY_STAGES)


def _label(stage: str) -> str:
    return f"active control: {stage.replace('_', ' ')}"


class _Laps:
    """Wall time per stage; tells ``progress`` (:mod:`wheeliso.progress`) of each stage
    as it starts and of one unit as it ends, and logs it."""

    def __init__(self, progress: ProgressLike) -> None:
        self.timings: dict[str, float] = {}
        self.stages = Stages.of(progress, total=control_study_size(), logger=log)
        self._clock = time.perf_counter()
        self.stages.stage(_label(STUDY_STAGES[0]))

    def __call__(self, stage: str) -> None:
        now = time.perf_counter()
        self.timings[stage] = now - self._clock
        self._clock = now
        self.stages.advance(1)
        i = STUDY_STAGES.index(stage) + 1
        if i < len(STUDY_STAGES):
            self.stages.stage(_label(STUDY_STAGES[i]))
        else:
            self.stages.done()


def _stability(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
               gains: Sequence[float], speed: float, what: str,
               eigenvalues: Sequence[np.ndarray] | None = None) -> StabilityResult:
    try:
        return check_stability(system, loops, gains, speed, law=law, action="raise",
                               eigenvalues=eigenvalues)
    except InputError as exc:
        raise InputError(f"{what}: {exc}") from None


def _closed_at(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
               s: ActiveControlSettings, W: float) -> tuple[
                   StabilityResult, ClosedLoop, tuple[DampingRow, ...], ControllabilityReport]:
    """Stability (at ``W`` and at the impulse speed), the closed loop at ``W``, its
    damping table and the controllability of the first six modes, on the full system.
    One eigensolution of the closed loop at ``W`` serves its stability and its modes; at
    the impulse speed a :func:`dissipative` loop needs none."""
    closed = law.close(system, loops, W)
    lam, after = closed_modes(closed)
    stab = _stability(system, loops, law, [law.gain], W, "gain", eigenvalues=[lam])
    if not dissipative(closed):  # else stable at every speed: no eigensolution needed
        _stability(system, loops, law, [law.gain], s.impulse_speed, "gain (at impulse_speed)")
    table = damping_table(system, closed, labels=MODE_LABELS, after=after)
    ctrb = controllability(system, W, n_modes=6, B_c=loops.B_a)
    return stab, closed, table, ctrb


def _checked(fe_system: SecondOrderSystem, settings: ActiveControlSettings | None,
             law: ControlLaw | None) -> tuple[ActiveControlSettings, ControlLaw]:
    s = ActiveControlSettings() if settings is None else settings
    if not isinstance(s, ActiveControlSettings):
        raise InputError(f"settings must be ActiveControlSettings, got {type(s).__name__}")
    if law is not None and not isinstance(law, ControlLaw):
        raise InputError(f"law must be a ControlLaw (gain, with_gain, close, describe), got "
                         f"{type(law).__name__}")
    check_rayleigh(fe_system, s.rayleigh)
    if s.n_modes > fe_system.n_dofs:
        raise InputError(f"n_modes = {s.n_modes} exceeds the {fe_system.n_dofs} dofs")
    return s, VelocityFeedback(s.gain, groups=s.loops) if law is None else law


def _platform(fe_system: SecondOrderSystem, s: ActiveControlSettings) -> PiezoPlatform:
    return piezo_platform(
        fe_system, segments=s.segments, beams=s.beams, sensor_thickness=s.sensor_thickness,
        actuator_thickness=s.actuator_thickness, material=s.piezo_material, Rf=s.Rf,
        rayleigh=s.rayleigh,
    )


def _steady_and_gain_study(pp: PiezoPlatform, law: ControlLaw, s: ActiveControlSettings,
                           speed: float, phasors: _Phasors, closed: ClosedLoop,
                           ) -> tuple[dict[str, SteadyAmplitudes], GainStudy]:
    """Steady amplitudes and the gain study on the full system (one complex solve each);
    the controlled actuator voltages are checked against the material's limit."""
    system, loops, W = pp.system, pp.loops, speed
    open_ = law.with_gain(0.0)
    steady: dict[str, SteadyAmplitudes] = {
        c: SteadyAmplitudes(c, W, law_steady_amplitudes(open_, system, loops, W, phasors[c]),
                            steady_amplitudes(closed, W, phasors[c]))
        for c in _IMBALANCES
    }
    va_names = [f"Va_{m}" for m in loops.names]
    gains = np.asarray(s.gains, dtype=float)
    fx, va = gain_sweep(system, loops, law, W, phasors["static"], gains)
    study = GainStudy(gains, W, fx, va, loops.names, chosen_gain=float(law.gain),
                      description=(f"Gain study at {to_rpm(W):.0f} rpm, "
                                   f"Rf = {s.Rf:.3g} Ohm"))
    for case in steady.values():
        for v in va_names:
            s.piezo_material.check_voltage(
                case.closed_loop[v], s.actuator_thickness,
                name=f"steady {v} ({case.case} imbalance, gain {law.gain:g})")
    return steady, study


def _harmonic_responses(red: SecondOrderSystem, red_loops: FeedbackLoops, law: ControlLaw,
                        s: ActiveControlSettings, wheel: Wheel, speed: float,
                        phasors: _Phasors, axial_hz: float) -> dict[str, ControlledResponse]:
    """Imbalance records (Figs. 11-12) and the axial force at ``axial_hz`` (Fig. 13)."""
    W = speed
    red_open = law.with_gain(0.0).close(red, red_loops, W)
    red_closed = law.close(red, red_loops, W)
    out: dict[str, ControlledResponse] = {}
    t = time_grid(s.imbalance_duration, s.dt)
    for c in _IMBALANCES:
        amp_text = (f"Us = {wheel.static_imbalance * 1e5:.3g} g cm" if c == "static"
                    else f"Ud = {wheel.dynamic_imbalance * 1e7:.3g} g cm^2")
        u = {k: (v * np.exp(1j * W * t)).real for k, v in phasors[c].items()}
        out[c] = ControlledResponse(
            name=c, description=f"{c} imbalance {amp_text} at {to_rpm(W):.0f} rpm",
            t=t, speed=W, input=u,
            open_loop=harmonic_signals(red_open, t, W, phasors[c]),
            closed_loop=harmonic_signals(red_closed, t, W, phasors[c]),
        )
    om5 = 2 * np.pi * axial_hz
    th = time_grid(s.harmonic_duration, s.dt)
    fz = {"Fz": -1j * s.harmonic_amplitude}  # F sin(w t) = Re(-i F e^{i w t})
    out["axial_harmonic"] = ControlledResponse(
        name="axial_harmonic",
        description=(f"axial force Fz = {s.harmonic_amplitude:g} sin(2 pi {axial_hz:.3f} t) N "
                     f"at {to_rpm(W):.0f} rpm"),
        t=th, speed=W, input={"Fz": s.harmonic_amplitude * np.sin(om5 * th)},
        open_loop=harmonic_signals(red_open, th, om5, fz),
        closed_loop=harmonic_signals(red_closed, th, om5, fz),
    )
    return out


def _impulse_responses(red: SecondOrderSystem, red_loops: FeedbackLoops, law: ControlLaw,
                       s: ActiveControlSettings) -> dict[str, ControlledResponse]:
    """Rectangular impulses in x and z at node 1 with their spectra (Figs. 14-15)."""
    Wi = s.impulse_speed
    red_open = law.with_gain(0.0).close(red, red_loops, Wi)
    red_closed = law.close(red, red_loops, Wi)
    ti = time_grid(s.impulse_duration, s.impulse_dt)
    pulse = np.asarray(s.impulse_amplitude * (ti < s.impulse_width - 0.5 * s.impulse_dt),
                       dtype=float)
    forces = tuple(c.name for c in TRANSMITTED_OUTPUTS if c.quantity == "force")
    out: dict[str, ControlledResponse] = {}
    for axis in ("x", "z"):
        key, u = f"impulse_{axis}", {f"F{axis}": pulse}
        ol = pulse_signals(red_open, ti, u)
        cl = pulse_signals(red_closed, ti, u)
        freq, sp_o = amplitude_spectra(ti, ol, forces)
        _, sp_c = amplitude_spectra(ti, cl, forces)
        out[key] = ControlledResponse(
            name=key,
            description=(f"F{axis} = {s.impulse_amplitude:g} N for "
                         f"{s.impulse_width * 1e3:g} ms at the wheel centre of mass, "
                         f"{to_rpm(Wi):.0f} rpm"),
            t=ti, speed=Wi, input=u, open_loop=ol, closed_loop=cl,
            frequencies_hz=freq, spectra_open=sp_o, spectra_closed=sp_c,
        )
    return out


def _axial_frequency_hz(table: Sequence[DampingRow]) -> float:
    """Damped frequency of the axial translation before control (``w5``) [Hz]."""
    w5 = next((r for r in table if r.mode_type == "axial_translation"), table[4])
    return float(w5.eigenvalue_before_hz.imag)


# ---------------------------------------------------------------------------- the study
def active_control_study(
    fe_system: SecondOrderSystem,
    wheel: Wheel,
    settings: ActiveControlSettings | None = None,
    *,
    law: ControlLaw | None = None,
    progress: ProgressLike = None,
) -> ActiveControlResult:
    """Run the active-control study of Zhou & Li (2012) section 4.3.

    Parameters
    ----------
    fe_system : SecondOrderSystem
        :func:`wheeliso.fe.model.wheel_on_platform` (with beam mass) of the platform
        without piezo layers, built with ``settings.rayleigh``.
    wheel : Wheel
        Supplies the static and dynamic imbalance ``Us``, ``Ud`` and their phases.
    settings : ActiveControlSettings, optional
        Defaults reproduce the paper's set-up.
    law : ControlLaw, optional
        The control law (:mod:`wheeliso.control.laws.law`); default the paper's
        ``VelocityFeedback(settings.gain, groups=settings.loops)``. The gain study
        varies ``law.with_gain(g)`` over ``settings.gains``; ``with_gain(0)`` is the
        uncontrolled reference.
    progress : wheeliso.progress.Progress, tqdm bar or callable, optional
        Told of each stage as it starts (``"active control: piezo platform"``, ... in
        the order of :data:`STUDY_STAGES`, the keys of ``ActiveControlResult.timings``)
        and of one unit as each ends, :func:`control_study_size` in all; a plain
        callable gets the units only. The stages also go to the ``wheeliso.control``
        log, with their durations.

    Returns
    -------
    ActiveControlResult

    Raises
    ------
    InputError
        Bad settings (naming the parameter), a gain that destabilises the loop (naming
        ``gain`` or ``gains``), or no critical speed within the search range.
    """
    explicit = law is not None
    s, law = _checked(fe_system, settings, law)
    lap = _Laps(progress)
    pp = _platform(fe_system, s)
    system, loops = pp.system, pp.loops
    lap("piezo_platform")

    crit0 = forward_critical_speed(fe_system, s, "platform without piezo layers")
    crit1, red, red_loops = critical_and_basis(system, loops, s, "piezo platform")
    W = crit1.speed if s.speed is None else float(s.speed)
    if s.law_design is not None and not explicit:  # [control] law: designed at W
        law = s.law_design.design(red, red_loops, W)
    lap("critical_speeds")

    stab, closed, table, ctrb = _closed_at(system, loops, law, s, W)
    lap("damping_table_controllability")

    phasors: _Phasors = {c: input_amplitudes(system, imbalance_phasor(wheel, W, case=c)[0])
                         for c in _IMBALANCES}
    steady, study = _steady_and_gain_study(pp, law, s, W, phasors, closed)
    lap("steady_and_gain_study")

    _stability(red, red_loops, law, [float(g) for g in s.gains], W, "gains")
    f5 = _axial_frequency_hz(table)
    responses = _harmonic_responses(red, red_loops, law, s, wheel, W, phasors, f5)
    lap("harmonic_time_responses")
    responses.update(_impulse_responses(red, red_loops, law, s))
    lap("impulse_responses")
    closed_loop = law.close(red, red_loops, W)
    lap("state_space")
    result = ActiveControlResult(
        settings=s, law=law, platform=pp, modal_system=red, modal_loops=red_loops,
        critical_passive=crit0, critical_piezo=crit1, speed=W, damping=table,
        controllability=ctrb, stability=stab, steady=steady, responses=responses,
        gain_study=study, closed_loop=closed_loop, axial_frequency_hz=f5, timings=lap.timings,
    )
    return result if s.detuning_hz is None else _detuned(result, wheel, s.detuning_hz, lap)


def _detuned(result: ActiveControlResult, wheel: Wheel, detuning_hz: float,
             lap: _Laps) -> ActiveControlResult:
    """``result`` with its detuned case (:func:`detuned_case` builds on the result)."""
    t0 = time.perf_counter()  # no units: the pipeline counts fixed stages
    lap.stages.stage(_label("detuned_case"))
    detuned = detuned_case(result, wheel, detuning_hz)
    lap.stages.done()
    return replace(result, detuned=detuned,
                   timings={**lap.timings, "detuned": time.perf_counter() - t0})
