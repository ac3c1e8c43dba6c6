"""The main job: :func:`analyze_design` runs a design, or any one system, to every result
the reports need (the stages of a platform given by its geometry are in
:mod:`wheeliso.pipeline.platform`)."""

from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from wheeliso.analysis.campbell import campbell
from wheeliso.analysis.critical import critical_speeds, mark_excited
from wheeliso.analysis.harmonic_peaks import harmonic_peaks
from wheeliso.analysis.modal import modal
from wheeliso.analysis.output_peaks import output_peaks
from wheeliso.analysis.response import (
    DisturbanceResponse,
    disturbance_response,
    rigid_mount_response,
)
from wheeliso.analysis.run_up import run_up, run_up_disturbances
from wheeliso.analysis.spectra import design_spectra, hard_mount_transfer
from wheeliso.analysis.speed_average import UndampedResonance
from wheeliso.analysis.wheel_modes import wheel_mode_study
from wheeliso.design.criteria import (
    DesignVerdict,
    check_criteria,
    design_verdict,
    model_criteria,
)
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import (
    Disturbance,
    Harmonic,
    HarmonicTable,
    check_disturbances,
)
from wheeliso.errors import InputError
from wheeliso.models.outputs import OUTPUT_NAMES
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers import reference
from wheeliso.pipeline.platform import (
    analyze_platform,
)
from wheeliso.pipeline.results import DesignAnalysis
from wheeliso.pipeline.stages import (
    Stages,
    damping_keys,
    design_model,
    run_size,
    speed_grid,
)
from wheeliso.progress import ProgressLike
from wheeliso.spec import Design
from wheeliso.units import speeds_from_design

__all__ = ["analyze_design", "critical_orders"]

log = logging.getLogger("wheeliso.pipeline")


@speeds_from_design
def analyze_design(
    design: Design,
    settings: AnalysisSettings | None = None,
    *,
    system: SecondOrderSystem | None = None,
    progress: ProgressLike = None,
    speed: float | None = None,
) -> DesignAnalysis:
    """Run the full passive analysis of ``design``.

    Parameters
    ----------
    design : Design
        Wheel, support and criteria.
    settings : AnalysisSettings, optional
        Sweep settings; defaults to :class:`AnalysisSettings()`.
    system : SecondOrderSystem, optional
        Model to analyse; defaults to the reduced 6-DOF model of the design.
    progress : wheeliso.progress.Progress, tqdm bar or callable, optional
        Told of each stage and of the units done (:mod:`wheeliso.progress`); a plain
        callable gets the units only, a tqdm bar without a total gets :func:`run_size`.
        The units add up to :func:`run_size` exactly (without ``system``).
    speed : float, optional
        A spin speed of interest [rad/s]: the modes there are reported, and the
        active-control study (if the design has one) is evaluated there instead of at
        the controlled platform's critical speed.
    """
    settings = settings or AnalysisSettings()
    ref = None if design.reference is None or system is not None else reference(
        design.reference, key="Design.reference")
    speeds = speed_grid(design, settings)
    disturbances = check_disturbances(design.disturbances)  # refused before any solve
    stages = Stages.of(progress, total=None if system is not None else run_size(design, settings),
                       logger=log)
    if system is None and design.platform is not None:
        result = analyze_platform(design, settings, speeds, stages, speed,
                                  analyze_design)
    else:
        result = _analyze_system(design, settings, speeds, stages, speed, system,
                                 disturbances)
    if ref is not None:  # the outermost call only: the report's paper numbers
        stages.stage(f"paper studies and comparison ({ref.title})")
        support = result.platform.support if result.platform is not None else design.support
        assert support is not None
        studies = ref.studies(design, support, result)
        result = replace(result, reference=ref.compare(result, studies))
    result = replace(result, verdict=_verdict(design, result))
    if stages is not progress:
        stages.done()
    return result


def _analyze_system(
    design: Design,
    settings: AnalysisSettings,
    speeds: np.ndarray,
    stages: Stages,
    speed: float | None,
    system: SecondOrderSystem | None,
    disturbances: tuple[Disturbance, ...],
) -> DesignAnalysis:
    """The passive analysis of ``system`` (default: the reduced model of the design)
    under ``disturbances`` (``design.disturbances``, checked by the caller)."""
    sys = system if system is not None else design_model(design)
    stages.stage(f"modes at rest ({sys.name})")
    at_rest = modal(sys, 0.0)
    if at_rest.eigenvalues.size == 0:
        raise InputError(f"every mode of the {sys.name} is overdamped at rest: nothing "
                         f"vibrates to analyse; lower {damping_keys(design)}")
    stages.stage(f"Campbell diagram, {speeds.size} speeds ({sys.name})")
    try:
        diagram = campbell(sys, speeds, progress=stages.advance)
    except InputError as exc:
        raise InputError(f"{exc}; lower {damping_keys(design)}") from None
    plain = sys.without_gyroscopics()
    stages.stage(f"Campbell diagram without gyroscopic term ({sys.name})")
    diagram0 = campbell(plain, speeds, progress=stages.advance)
    orders = critical_orders(settings.harmonic_orders, disturbances, design, speeds)
    stages.stage(f"critical speeds ({sys.name})")
    crit = mark_excited(critical_speeds(sys, diagram, orders=orders), disturbances,
                        design.wheel)
    crit0 = mark_excited(critical_speeds(plain, diagram0, orders=orders), disturbances,
                         design.wheel)
    # resolve resonance peaks: add the critical speeds some disturbance excites to the grid
    peaks = [c.speed for c in crit if c.excitations]
    resp_speeds = np.union1d(speeds, np.asarray(peaks, dtype=float))
    responses: dict[str, DisturbanceResponse] = {}
    for dist in disturbances:
        stages.stage(f"{dist.description} response ({sys.name})")
        responses[dist.name] = disturbance_response(sys, design.wheel, dist, resp_speeds)
        stages.advance(speeds.size)  # the added peak speeds are not counted
    rigid: dict[str, DisturbanceResponse] = {}
    if all(n in OUTPUT_NAMES for n in sys.outputs):  # the loads at O: a rigid mount beside
        hard = hard_mount_transfer(sys, _com_height(design, sys))
        rigid = {k: rigid_mount_response(r, hard) for k, r in responses.items()}
    table_peaks = {d.name: harmonic_peaks(responses[d.name], design.wheel.abs_speed_range)
                   for d in disturbances if isinstance(d, HarmonicTable)}
    transient = None
    if design.run_up is not None:
        ru = design.run_up
        stages.stage(f"run-up transient ({sys.name})")
        transient = run_up(sys, design.wheel, run_up_disturbances(disturbances), ru.profile,
                           samples_per_period=ru.samples_per_period, initial=ru.initial,
                           critical=crit)
        stages.advance(speeds.size)
    stages.stage(f"design criteria ({sys.name})")
    criteria = check_criteria(design.wheel, at_rest, crit, design.criteria)
    wheel_modes = None
    if design.wheel.bearing is not None and sys.wheel_map is not None:
        stages.stage(f"the wheel's own modes ({sys.name})")
        wheel_modes = wheel_mode_study(sys, design.wheel, at_rest=at_rest, criticals=crit)
    spectra = None
    if design.spectrum is not None:
        stages.stage(f"spectra at O ({sys.name})")
        try:
            spectra = design_spectra(sys, design.wheel, disturbances, design.spectrum,
                                     com_height=_com_height(design, sys), campbell=diagram)
        except UndampedResonance as exc:
            raise InputError(f"{exc}: {damping_keys(design)}") from None
    return DesignAnalysis(
        design=design, settings=settings, system=sys, at_rest=at_rest, campbell=diagram,
        campbell_no_gyro=diagram0, critical=crit, critical_no_gyro=crit0,
        responses=responses, criteria=criteria,
        verdict=design_verdict((model_criteria(sys, criteria),)),
        peaks_in_range=output_peaks(responses, design.wheel.abs_speed_range),
        peaks_over_sweep=output_peaks(responses, None),
        at_speed=None if speed is None else modal(sys, speed),
        critical_orders=orders, harmonic_peaks=table_peaks, spectra=spectra,
        run_up=transient,
        wheel_modes=wheel_modes, rigid_mount=rigid,
    )


def _verdict(design: Design, result: DesignAnalysis) -> DesignVerdict:
    """The design's verdict: the criteria of the system analysed, of the reduced model
    beside an FE platform and of the paper's studies, as ``criteria.apply_to`` selects."""
    models = [model_criteria(result.system, result.criteria)]
    if result.platform is not None:
        red = result.platform.reduced
        models.append(model_criteria(red.system, red.criteria))
    if result.reference is not None:
        models += result.reference.criteria
    return design_verdict(models, design.criteria.apply_to)


def _com_height(design: Design, system: SecondOrderSystem) -> float:
    """The wheel CoM above O [m]: the lever arm of the hard mount (``h_AF + h_AO``)."""
    if system.fe is not None:
        return system.fe.h_AF + system.fe.h_AO
    if design.support is not None:
        return design.support.h_AF + design.support.h_AO
    assert design.platform is not None  # a design has a support or a platform
    return design.platform.h_AF + design.platform.h_AO


def critical_orders(requested: tuple[float, ...], disturbances: tuple[Disturbance, ...],
                     design: Design, speeds: np.ndarray) -> tuple[float, ...]:
    """Orders ``k`` of the lines ``omega = k |Omega|`` searched for critical speeds (and
    drawn in the Campbell diagram), ascending: those of the settings and every distinct
    ``|h|`` (whole or fractional) of the disturbances' harmonics that load some input at
    some speed of the sweep (a table row of zero coefficients draws no line)."""
    found = {abs(h.order) for d in disturbances for h in d.harmonics(design.wheel, speeds)
             if _loads(h)}
    return tuple(sorted({float(k) for k in requested} | found))


def _loads(h: Harmonic) -> bool:
    """Whether harmonic ``h`` has a non-zero phasor at some input and speed."""
    return any(bool(np.any(v != 0)) for v in h.phasors.values())


