"""The wheel on the spacecraft: the two stages of a design with ``[structure]``.

:func:`coupled_los_stage` builds the isolated wheel with its base at O free (the reduced
model on its support: :func:`~wheeliso.models.six_dof.free_base_model`; an FE platform:
:func:`~wheeliso.fe.model.wheel_on_platform` with ``free_base=True``), ties it to the
structure's interface node (:func:`wheeliso.structure.coupling.couple`) and analyses the
coupled system beside the rigid mount: its modes at rest (the bus modes among them), the
steady response of every output (the payload nodes' among them) to each disturbance over
the sweep speeds, and with ``[pointing]`` the line of sight. :func:`coupled_eigen_stage`
adds its Campbell diagram and its critical speeds (every branch crossing a line of the
design's orders, in and out of the working range); a study, which reads the LOS only,
runs the first stage alone (:mod:`wheeliso.study.pointing_metric`). The line of sight:

* the **deterministic** LOS at each working speed: every harmonic of the imbalance
  (``combined``: static and dynamic in their phases) and of a harmonic table gives a
  sinusoid ``T Y_payload`` at ``|h r| W`` (``r`` its wheel's speed ratio, 1 for one
  wheel); lines of one frequency add as phasors
  (:func:`~wheeliso.analysis.pointing_spectrum.superpose`, coherent: their phases are
  the design's; a line at a negative ``h r W`` is written at ``|h r W|`` with its
  phasor conjugated);
* with a broadband PSD (``[disturbance] broadband_psd*``), the **random** LOS PSD
  ``T H S_u H^H T^T`` at the PSD's speed, taken as the random part at every speed;

and the budget's verdicts at the worst working speed (``n_sigma sigma + D``,
docs/pointing.md). Several wheels (``[[structure.wheel]]``) are the design's wheel on
its isolator at each place, wheel ``i`` at ``r_i`` times the sweep's speed ``W``
(``speed_ratio``; :func:`~wheeliso.structure.coupling.couple_many` scales its
gyroscopic term): each wheel's responses are under ``w1:<disturbance>`` ..., its
harmonics made at its own speed ``r_i W`` and exciting at ``|h| r_i W``
(:func:`~wheeliso.analysis.wheel_speeds.wheel_disturbance_response`); its broadband
loads are the PSD's (a table has no speed of its own: taken as each spinning wheel's at
its speed), uncorrelated with the others' (their PSDs add); its deterministic lines are
added to the others' in phase (the wheels' relative phases are unknown: the worst
case). A wheel at ratio 0 stands still: no disturbance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.campbell import CampbellResult, campbell
from wheeliso.analysis.modal import ModalResult, modal
from wheeliso.analysis.pointing_budget import PointingVerdicts, verdicts
from wheeliso.analysis.pointing_spectrum import (
    LosLines,
    LosSpectrum,
    LosSweep,
    add_spectra,
    superpose,
)
from wheeliso.analysis.response import DisturbanceResponse, HarmonicResponse
from wheeliso.analysis.spectrum_settings import SpeedDistribution
from wheeliso.analysis.wheel_speeds import (
    WheelsCritical,
    wheel_disturbance_response,
    wheels_critical_speeds,
)
from wheeliso.design.criteria import DISTRIBUTED, Criterion, pointing_criteria
from wheeliso.disturbance import Disturbance, Imbalance
from wheeliso.models.system import SecondOrderSystem
from wheeliso.pipeline.coupled_spectra import broadband_los, driven_by, speed_distributed_los
from wheeliso.pipeline.coupled_spectra import wheel_tag as _tag
from wheeliso.pipeline.time_domain import time_domain_view
from wheeliso.progress import Stages
from wheeliso.spec import Design
from wheeliso.structure.coupling import PAYLOAD_DISPLACEMENTS, Mount, couple, couple_many
from wheeliso.structure.mounting import StructureMounting
from wheeliso.structure.truncation import EigenViewCheck, eigen_band_hz, eigen_view

__all__ = ["CoupledAnalysis", "CoupledLos", "PointingResult", "coupled_eigen_stage",
           "coupled_los_stage", "free_base_isolated", "los_disturbances"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class PointingResult:
    """The line of sight of a coupled design, SI [rad, rad/s].

    ``speeds`` (S,): the working speeds it was evaluated at; ``lines``: the deterministic
    LOS sinusoids at each; ``line_peak`` (S, n_los): their peak bound ``sum |A|`` (the
    APE of the lines); ``line_ms`` (S, n_los): their mean square over time;
    ``broadband``: the random LOS PSD (``None`` without a broadband PSD) at
    ``broadband_speed``; ``verdicts``: the budget's, at the worst speed. With
    ``[spectrum]``: ``distributed``, the wheels' harmonics averaged over ``distribution``
    (the sweep's speed; :mod:`wheeliso.pipeline.coupled_spectra`), and
    ``distributed_verdicts``, the budget's with the random part ``distributed`` plus the
    broadband PSD and no lines (``None`` without ``[spectrum]``).
    """

    los_names: tuple[str, ...]
    speeds: FloatArray
    lines: tuple[LosLines, ...]
    line_peak: FloatArray
    line_ms: FloatArray
    broadband: LosSpectrum | None
    broadband_speed: float | None
    verdicts: PointingVerdicts
    distributed: LosSpectrum | None = None
    distribution: SpeedDistribution | None = None
    distributed_verdicts: PointingVerdicts | None = None

    def distributed_rms(self) -> FloatArray | None:
        """Per LOS, the RMS of the speed-distributed harmonics [rad] (``None`` without)."""
        return None if self.distributed is None else self.distributed.index_sigma()

    def worst(self) -> tuple[FloatArray, FloatArray]:
        """Per LOS, the largest peak of the lines over the speeds [rad] and its speed."""
        k = np.argmax(self.line_peak, axis=0)
        return self.line_peak[k, np.arange(k.size)], self.speeds[k]

    def speed_averaged_rms(self) -> FloatArray:
        """Per LOS, the RMS over time of the lines averaged over the working speeds (a
        uniform density, trapezoid weights: the mean squares average) [rad]."""
        w = _trapezoid(self.speeds)
        return np.asarray(np.sqrt(w @ self.line_ms / w.sum()))

    def broadband_rms(self) -> FloatArray | None:
        """Per LOS, the RMS of the random part [rad] (``None`` without one)."""
        return None if self.broadband is None else self.broadband.index_sigma()


@dataclass(frozen=True, eq=False)
class CoupledLos:
    """The wheel on its isolator on the structure, without the eigen analyses over the
    speeds (:func:`coupled_los_stage`): the coupled ``system``, the ``view`` the eigen
    analyses are solved on (``eigen_check``: how, :class:`CoupledAnalysis`), its modes
    ``at_rest``, the ``responses``, the LOS (``pointing``), its ``criteria`` verdicts and
    ``speed_range``; ``campbell``: the diagram when the speed-distributed LOS needed it
    (its grid's seeds), else ``None``."""

    mounting: StructureMounting
    system: SecondOrderSystem
    view: SecondOrderSystem
    at_rest: ModalResult
    responses: dict[str, DisturbanceResponse]
    pointing: PointingResult | None
    criteria: tuple[Criterion, ...]
    speed_range: tuple[float, float]
    eigen_check: EigenViewCheck | None = None
    campbell: CampbellResult | None = None


@dataclass(frozen=True, eq=False)
class CoupledAnalysis:
    """The wheel on its isolator on the structure: the coupled ``system``, its modes
    ``at_rest``, its ``campbell`` diagram, each disturbance's steady ``responses`` (every
    output: the loads at O, the payload nodes' motion) over the sweep speeds and the
    resonance crossings, the LOS (``pointing``) and its ``criteria`` verdicts;
    ``speed_range``: the working range of ``|Omega|`` [rad/s] (the sweep's speed);
    ``critical``: the coupled critical speeds over the whole sweep, each wheel's orders
    at its own speed (:func:`~wheeliso.analysis.wheel_speeds.wheels_critical_speeds`);
    ``eigen_check``: on a bus of many modes these three are solved on its modes in band
    with the others' residual flexibility, checked against ``system``
    (:func:`~wheeliso.structure.truncation.eigen_view`)."""

    mounting: StructureMounting
    system: SecondOrderSystem
    at_rest: ModalResult
    campbell: CampbellResult
    responses: dict[str, DisturbanceResponse]
    pointing: PointingResult | None
    criteria: tuple[Criterion, ...]
    speed_range: tuple[float, float]
    critical: tuple[WheelsCritical, ...] = ()
    eigen_check: EigenViewCheck | None = None  # how at_rest, campbell, critical were solved

    @property
    def speed_ratios(self) -> tuple[float, ...]:
        """Each wheel's speed over the sweep's (``speed_ratio``; 1 for one wheel)."""
        return tuple(w.speed_ratio for w in self.mounting.wheels)

    def payload_amplitude(self, name: str, disturbance: str = "combined") -> FloatArray:
        """The peak bound of output ``name`` under ``disturbance`` at the response
        speeds: for several wheels the sum over the wheels (in phase, the worst case)."""
        n = len(self.mounting.wheels)
        return np.asarray(sum(self.responses[f"{_tag(k, n)}{disturbance}"].amplitude(name)
                              for k in range(n)))

    @property
    def payload_outputs(self) -> tuple[str, ...]:
        """The payload displacement outputs ``<node>_ux .. <node>_rz``."""
        return tuple(f"{n}_{d}" for n in self.mounting.structure.output_nodes
                     for d in PAYLOAD_DISPLACEMENTS)


def free_base_isolated(design: Design) -> SecondOrderSystem:
    """The isolated wheel of ``design`` with its base at O free (massless): the FE
    platform's model with ``free_base=True``, else the reduced model on its support."""
    pd = design.platform
    if pd is not None:
        from wheeliso.fe.model import wheel_on_platform

        return wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                                 rayleigh=pd.rayleigh, include_beam_mass=pd.include_beam_mass,
                                 free_base=True)
    from wheeliso.models.six_dof import free_base_model

    assert design.support is not None
    return free_base_model(design.wheel, design.support)


def los_disturbances(disturbances: tuple[Disturbance, ...]) -> tuple[Disturbance, ...]:
    """The sources of the deterministic LOS: every disturbance but the static and dynamic
    parts of the imbalance (their sum, ``combined``, is among them)."""
    return tuple(d for d in disturbances
                 if not (isinstance(d, Imbalance) and d.case != "combined"))


def coupled_los_stage(design: Design, speeds: FloatArray, stages: Stages,
                      disturbances: tuple[Disturbance, ...], orders: tuple[float, ...]
                      ) -> CoupledLos | None:
    """The first part of the analysis on the structure of ``design.structure`` (``None``
    without one): the coupled system, its modes at rest, the responses and the LOS; what
    a study reads (:mod:`wheeliso.study.pointing_metric`)."""
    mounting = design.structure
    if mounting is None:
        return None
    stages.stage(f"coupling to the structure ({mounting.source})")
    system = _coupled(design, mounting)
    ratios = tuple(w.speed_ratio for w in mounting.wheels)
    eigen, check = eigen_view(  # the eigen analyses on the bus's modes in band (>200 modes)
        system, mounting.structure, lambda s: _coupled(design, replace(mounting, structure=s)),
        eigen_band_hz(system, speeds, orders, ratios), speed=float(max(speeds, key=abs)))
    view, _ = time_domain_view(eigen, speeds, orders, run_up=False)
    stages.stage(f"modes at rest on the structure ({view.n_dofs} dofs)")
    at_rest = modal(view, 0.0)
    grid = _response_speeds(design, speeds, at_rest, orders, ratios)
    stages.stage("responses at the payload")
    n = len(mounting.wheels)
    responses = {f"{_tag(k, n)}{d.name}": wheel_disturbance_response(
        driven_by(system, k, n), design.wheel, d, grid, ratios[k])
        for k in range(n) for d in disturbances}
    pointing, diagram = None, None
    if design.pointing is not None:
        stages.stage("line of sight and pointing budget")
        pointing = _pointing(design, system, responses, disturbances, n)
        if design.spectrum is not None:  # its speed grid is seeded at the crossings
            stages.stage(f"Campbell diagram on the structure ({view.n_dofs} dofs)")
            diagram = campbell(view, speeds)
            stages.stage("speed-distributed line of sight")
            pointing = _distributed(design, system, diagram, disturbances, pointing)
    crit = () if pointing is None else pointing_criteria(pointing.verdicts)
    if pointing is not None and pointing.distributed_verdicts is not None:
        crit += pointing_criteria(pointing.distributed_verdicts, model=DISTRIBUTED)
    return CoupledLos(mounting, system, view, at_rest, responses, pointing, crit,
                      design.wheel.abs_speed_range, check, diagram)


def coupled_eigen_stage(los: CoupledLos | None, speeds: FloatArray, stages: Stages,
                        orders: tuple[float, ...]) -> CoupledAnalysis | None:
    """The analysis on the structure: ``los`` (:func:`coupled_los_stage`) with the
    coupled Campbell diagram (``los``'s if it has one) and critical speeds, solved on its
    eigen view (``None`` without ``los``)."""
    if los is None:
        return None
    diagram = los.campbell
    if diagram is None:
        stages.stage(f"Campbell diagram on the structure ({los.view.n_dofs} dofs)")
        diagram = campbell(los.view, speeds)
    stages.stage("critical speeds on the structure")
    ratios = tuple(w.speed_ratio for w in los.mounting.wheels)
    critical = wheels_critical_speeds(los.view, diagram, orders, ratios)
    return CoupledAnalysis(los.mounting, los.system, los.at_rest, diagram, los.responses,
                           los.pointing, los.criteria, los.speed_range, critical,
                           los.eigen_check)


def _coupled(design: Design, mounting: StructureMounting) -> SecondOrderSystem:
    isolated = free_base_isolated(design)
    if len(mounting.wheels) == 1:
        w = mounting.wheel
        return couple(isolated, mounting.structure, at=w.at, position_m=w.position_m,
                      rotation=w.rotation, speed_ratio=w.speed_ratio)
    return couple_many([Mount(isolated, w.at, w.position_m, w.rotation, w.speed_ratio)
                        for w in mounting.wheels], mounting.structure)


def _response_speeds(design: Design, speeds: FloatArray, at_rest: ModalResult,
                     orders: tuple[float, ...], ratios: tuple[float, ...]) -> FloatArray:
    """The sweep speeds and, in the working range, the speeds where each wheel's order
    line (``|k r| W``) crosses a natural frequency at rest (the resonance peaks the grid
    could miss)."""
    lo, hi = design.wheel.abs_speed_range
    f = at_rest.frequencies_hz
    slopes = {abs(k * r) for k in orders for r in ratios if k > 0 and r != 0}
    cross = np.array([2 * math.pi * fk / k for fk in f[f > 0] for k in sorted(slopes)])
    cross = cross[(cross >= lo) & (cross <= hi)]
    inside = np.linspace(lo, hi, 21)  # the ends and a floor of points in the range
    return np.asarray(np.union1d(speeds, np.union1d(cross, inside)), dtype=float)


def _trapezoid(w: FloatArray) -> FloatArray:
    out = np.ones(w.size)
    if w.size > 1:
        d = np.diff(w) / 2
        out = np.concatenate([d, [0.0]]) + np.concatenate([[0.0], d])
    return out


def _pointing(design: Design, system: SecondOrderSystem,
              responses: dict[str, DisturbanceResponse],
              disturbances: tuple[Disturbance, ...], n: int) -> PointingResult:
    ps = design.pointing
    assert ps is not None and design.structure is not None
    payload = _payload_names(design)
    T = ps.los.matrix_for(payload)
    cols = [system.outputs.index(n) for n in payload]
    lo, hi = design.wheel.abs_speed_range
    first = next(iter(responses.values()))
    keep = np.flatnonzero((np.abs(first.speeds) >= lo) & (np.abs(first.speeds) <= hi))
    wheels = [[responses[f"{_tag(j, n)}{d.name}"] for d in los_disturbances(disturbances)]
              for j in range(n)]
    lines = []
    for k in keep:  # each wheel's harmonics in their phases, the wheels' in phase
        own = [superpose(each, coherent=True) for each in (
            [_line(T, hr, int(k), cols, ps.los.los_names) for r in sources
             for hr in r.harmonics]
            for sources in wheels) if each]
        lines.append(own[0] if len(own) == 1 else superpose(own, coherent=False))
    speeds = np.abs(first.speeds[keep])
    broadband, bb_speed = broadband_los(design, system, payload)
    n_los = ps.los.n_los
    random = broadband if broadband is not None else LosSpectrum.of(
        [0.0, 1.0], np.zeros((2, n_los)), ps.los.los_names)
    sweep = LosSweep.of(speeds, [random] * speeds.size)
    return PointingResult(
        ps.los.los_names, speeds, tuple(lines),
        np.array([np.abs(x.amplitudes).sum(axis=0) for x in lines]),
        np.array([x.mean_square for x in lines]), broadband, bb_speed,
        verdicts(ps.budget, sweep, lines))


def _distributed(design: Design, system: SecondOrderSystem, diagram: CampbellResult,
                 disturbances: tuple[Disturbance, ...], pointing: PointingResult
                 ) -> PointingResult:
    """``pointing`` with the speed-distributed LOS of ``design.spectrum`` and its
    verdicts (the random part: it plus the broadband PSD on one grid; no lines)."""
    s, ps = design.spectrum, design.pointing
    assert s is not None and ps is not None and design.structure is not None
    dist = s.distribution or SpeedDistribution.uniform(design.wheel.speed_range)
    payload = _payload_names(design)
    f_bb = None if pointing.broadband is None else pointing.broadband.frequencies_hz
    sd = speed_distributed_los(system, design.wheel, los_disturbances(disturbances),
                               tuple(w.speed_ratio for w in design.structure.wheels),
                               ps.los, payload, dist, s.n_frequencies, campbell=diagram,
                               extra_hz=f_bb)
    random = sd if sd is not None else pointing.broadband
    if sd is not None and pointing.broadband is not None:  # on sd's grid, which holds f_bb
        bb, _ = broadband_los(design, system, payload, sd.frequencies_hz)
        assert bb is not None
        random = add_spectra([sd, bb])
    if random is None:
        random = LosSpectrum.of([0.0, 1.0], np.zeros((2, ps.los.n_los)), ps.los.los_names)
    return replace(pointing, distributed=sd, distribution=dist,
                   distributed_verdicts=verdicts(ps.budget, random))


def _payload_names(design: Design) -> list[str]:
    assert design.structure is not None
    return [f"{n}_{d}" for n in design.structure.structure.output_nodes
            for d in PAYLOAD_DISPLACEMENTS]


def _line(T: FloatArray, hr: HarmonicResponse, k: int, cols: list[int],
          los_names: tuple[str, ...]) -> LosLines:
    """The LOS sinusoid of harmonic response ``hr`` at its speed ``k``: ``T Y`` at
    ``|w| / 2 pi``, conjugated where ``w < 0`` (``Re(Y e^{-i|w|t}) = Re(conj(Y)
    e^{i|w|t})``)."""
    w = float(hr.frequencies[k])
    y = T @ hr.outputs[k, cols]
    return LosLines.of([abs(w) / (2 * math.pi)], (np.conj(y) if w < 0 else y)[None, :],
                       los_names)
