"""The main job: :func:`analyze_design` runs a design, or any one system, to every result
the reports need. The one place the stages are called, in order; the stages themselves
are plain functions in :mod:`wheeliso.pipeline.stages` and (a platform given by its
geometry) :mod:`wheeliso.pipeline.platform`."""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import replace
from typing import Any

import numpy as np

from wheeliso.design.criteria import (
    DesignVerdict,
    ModelCriteria,
    design_verdict,
    model_criteria,
)
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import Disturbance, check_disturbances
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers import reference
from wheeliso.pipeline.results import DesignAnalysis, PlatformAnalysis, SystemAnalysis
from wheeliso.pipeline.stages import (
    Stages,
    analyze_system,
    beam_mass,
    design_model,
    reduced_beside,
    run_size,
    speed_grid,
)
from wheeliso.progress import ProgressLike
from wheeliso.spec import Design
from wheeliso.units import speeds_from_design

__all__ = ["analyze_design"]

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
        result = _platform_analysis(design, settings, speeds, stages, speed, disturbances)
    else:
        model = system if system is not None else design_model(design)
        result = _design_analysis(design, settings, analyze_system(
            design, settings, speeds, stages, speed, model, disturbances))
    if system is None and design.structure is not None:  # the wheel on the spacecraft
        from wheeliso.pipeline.coupled import coupled_eigen_stage, coupled_los_stage

        orders = result.critical_orders
        los = coupled_los_stage(design, speeds, stages, disturbances, orders)
        result = replace(result, coupled=coupled_eigen_stage(los, speeds, stages, orders))
    if ref is not None:  # the report's paper numbers (none for a system given)
        stages.stage(f"paper studies and comparison ({ref.title})")
        support = (result.platform.reduced.support if result.platform is not None
                   else design.support)
        assert support is not None
        studies = ref.studies(design, support, result)
        result = replace(result, reference=ref.compare(result, studies))
    result = replace(result, verdict=_verdict(design, result))
    if stages is not progress:
        stages.done()
    return result


def _platform_analysis(design: Design, settings: AnalysisSettings, speeds: np.ndarray,
                       stages: Stages, speed: float | None,
                       disturbances: tuple[Disturbance, ...]) -> DesignAnalysis:
    """A platform given by its geometry, stage by stage (:mod:`wheeliso.pipeline.platform`):
    FE model (with ``[control]``: the active-control study first, then its laminated
    platform, open loop) -> modal basis chosen by its convergence check -> the passive
    analysis on it, with the reduced model beside it -> mode shapes -> the control laws,
    the actuator limits and the layer placement."""
    from wheeliso.pipeline.platform import (  # the FE stages: platform designs only
        control_extras,
        control_laws,
        control_study,
        fe_model,
        platform_modes,
        select_basis_stage,
    )

    pd = design.platform
    assert pd is not None
    bare = fe_model(design, stages, settings.n_speeds)
    control = control_study(design, bare, stages, speed, settings.n_speeds)
    # the design as specified: with [control], the platform carries its layers
    full = bare if control is None else control.platform.system
    basis = select_basis_stage(design, full, speeds, stages)
    fe = analyze_system(design, settings, speeds, stages, speed, basis.system, disturbances,
                        swept=basis.swept)  # the check's sweep of that basis: read, not redone
    effective, reduced = reduced_beside(design, settings, speeds, stages, disturbances)
    modes, bare_platform = platform_modes(full, bare, control, stages)
    platform = PlatformAnalysis(
        effective=effective, n_dofs_full=full.n_dofs, n_modes=basis.n_modes,
        convergence=basis.convergence, response_check=basis.response, reduced=reduced,
        modes=modes, fe_system=full, beam_mass=beam_mass(pd), bare=bare_platform)
    laws = control_laws(design, control, bare, speeds, stages)
    limits, placement = control_extras(design, bare, control)
    return _design_analysis(design, settings, fe, platform=platform, control=control,
                            actuator_limits=limits, placement=placement, control_laws=laws)


def _design_analysis(design: Design, settings: AnalysisSettings, analysis: SystemAnalysis,
                     **extra: Any) -> DesignAnalysis:
    """``analysis`` with its design and settings, and the design-level ``extra`` fields;
    its verdict is its system's (:func:`analyze_design` gives the design's, over every
    model, after the paper's studies)."""
    fields = {f.name: getattr(analysis, f.name) for f in dataclasses.fields(analysis)}
    verdict = design_verdict((model_criteria(analysis.system, analysis.criteria),))
    return DesignAnalysis(design=design, settings=settings, verdict=verdict, **fields, **extra)


def _verdict(design: Design, result: DesignAnalysis) -> DesignVerdict:
    """The design's verdict: the criteria of the system analysed, of the reduced model
    beside an FE platform and of the paper's studies, as ``criteria.apply_to`` selects."""
    models = [model_criteria(result.system, result.criteria)]
    if result.platform is not None:
        red = result.platform.reduced.analysis
        models.append(model_criteria(red.system, red.criteria))
    if result.reference is not None:
        models += result.reference.criteria
    if result.coupled is not None and result.coupled.criteria:  # the pointing budget
        head = models[0]
        models.append(ModelCriteria(head.platform_model, head.wheel_model,
                                    result.coupled.criteria,
                                    source=f"on {result.coupled.mounting.source}"))
    return design_verdict(models, design.criteria.apply_to)


