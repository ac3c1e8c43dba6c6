"""The pipeline's stages: plain functions with typed inputs and outputs.

:func:`wheeliso.pipeline.analyze_design` calls them in one place (:mod:`wheeliso.pipeline.
run`); a batch (:func:`wheeliso.study.evaluate.evaluate`) calls the same ones for what its
metrics need. Here: the sweep speeds, the model, the orders searched, the critical speeds
(on a Campbell diagram, or many systems stacked without one), the passive analysis of one
system, the equivalent support and the reduced model beside an FE platform, the beam
mass, and how the run reports its progress (stages, work units). The FE platform's own
stages (modal basis, control studies) are in :mod:`wheeliso.pipeline.platform`.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.analysis.basis_sweep import SweptResponses, swept_response
from wheeliso.analysis.campbell import CampbellResult, campbell
from wheeliso.analysis.critical import CriticalSpeed, critical_speeds, mark_excited
from wheeliso.analysis.harmonic_peaks import harmonic_peaks
from wheeliso.analysis.modal import modal
from wheeliso.analysis.output_peaks import output_peaks
from wheeliso.analysis.response import DisturbanceResponse, rigid_mount_response
from wheeliso.analysis.run_up import RunUpResult, run_up, run_up_disturbances, run_up_samples
from wheeliso.analysis.spectra import Spectra, design_spectra, hard_mount_transfer
from wheeliso.analysis.speed_average import UndampedResonance
from wheeliso.analysis.synchronous import imbalance_critical_speeds
from wheeliso.analysis.wheel_modes import wheel_mode_study
from wheeliso.design.criteria import check_criteria
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import Disturbance, Harmonic, HarmonicTable
from wheeliso.errors import InputError
from wheeliso.models.moduli import Modulus
from wheeliso.models.outputs import OUTPUT_NAMES
from wheeliso.models.six_dof import reduced_model
from wheeliso.models.support import ElasticSupport, SupportModulus, displacement_transfer
from wheeliso.models.system import SecondOrderSystem
from wheeliso.pipeline.results import ReducedBeside, SystemAnalysis
from wheeliso.pipeline.time_domain import (
    check_run_up,
    physical_campbell,
    physical_modes,
    time_domain_view,
)
from wheeliso.progress import Progress, Stages
from wheeliso.spec import Design, PlatformDesign
from wheeliso.units import rpm, to_rpm

if TYPE_CHECKING:  # the FE package is imported only for a platform design
    from wheeliso.fe.stiffness import EffectiveStiffness

__all__ = ["Progress", "Stages", "analyze_system", "basis_check_speeds", "beam_mass",
           "critical_orders", "critical_stage", "damping_keys", "design_model",
           "equivalent_support", "imbalance_critical_batch", "reduced_beside", "run_size",
           "speed_grid", "FE_BUILD_UNITS", "BASIS_UNITS", "CONTROL_STAGES", "CONTROL_UNITS",
           "STACK"]

log = logging.getLogger("wheeliso.pipeline")


def speed_grid(design: Design, settings: AnalysisSettings) -> np.ndarray:
    """Sweep speeds [rad/s]: ``n_speeds`` points from 0 to the sweep top."""
    top_rpm = settings.campbell_max_rpm
    top = rpm(top_rpm) if top_rpm is not None else 1.1 * design.wheel.max_abs_speed
    if top < design.wheel.max_abs_speed * (1.0 - 1e-12):
        raise InputError(
            f"analysis.campbell_max_rpm = {top_rpm:g} does not reach the top of the working "
            f"speed range ({to_rpm(design.wheel.max_abs_speed):g} rpm): the criteria and peak "
            "amplitudes need the whole range"
        )
    return np.linspace(0.0, float(top), settings.n_speeds)


#: Work units of the stages that are not speed sweeps, in multiples of ``n_speeds``
#: (rough shares of the run time on the default meshes; only the bar's pace depends on
#: them, the count always ends exactly at :func:`run_size`).
FE_BUILD_UNITS = 1
BASIS_UNITS = 2
#: the active-control study's stages (``control.study.STUDY_STAGES``, not imported here:
#: the control package loads only for a design with ``[control]``); it reports one unit
#: per stage, the pipeline counts ``n_speeds`` units for each
CONTROL_STAGES = ("piezo_platform", "critical_speeds", "damping_table_controllability",
                  "steady_and_gain_study", "harmonic_time_responses", "impulse_responses",
                  "state_space")
CONTROL_UNITS = len(CONTROL_STAGES)


def run_size(design: Design, settings: AnalysisSettings) -> int:
    """Units of work :func:`analyze_design` reports to its ``progress``, in total.

    One unit per speed of each sweep (two Campbell diagrams, one response per disturbance
    of the design: five by default; ``n_speeds`` units for a run-up); an FE design adds its
    build, its basis check, the reduced model beside it and, with ``[control]``, the
    active-control study and the control laws compared.
    """
    n = settings.n_speeds
    sweeps = n * (2 + len(design.disturbances))
    run_up_units = n if design.run_up is not None else 0  # on the headline system only
    if design.platform is None:
        return sweeps + run_up_units
    total = (FE_BUILD_UNITS + BASIS_UNITS) * n + 2 * sweeps + run_up_units
    if design.control is not None:
        total += CONTROL_UNITS * n
        if design.control.compare:  # n units per unit of compare_laws
            from wheeliso.control.study.compare import compare_size

            total += compare_size(design.control.compare) * n
    return total


def damping_keys(design: Design) -> str:
    """The design-file keys that set the damping of ``design``."""
    if design.platform is not None:
        return "platform.rayleigh_alpha_per_s / platform.rayleigh_beta_s"
    return ("support.damping_beta_s (or support.damping_N_s_per_m / "
            "rotational_damping_N_m_s_per_rad)")


def design_model(design: Design) -> SecondOrderSystem:
    """The model the analysis of ``design`` starts from: the full FE model of its
    ``platform`` (without piezo layers), else the reduced 6-DOF model on its ``support``."""
    pd = design.platform
    if pd is not None:
        from wheeliso.fe.model import wheel_on_platform
        return wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                                 rayleigh=pd.rayleigh, include_beam_mass=pd.include_beam_mass)
    if design.support is None:
        raise InputError("a design without [platform] needs a [support]")
    return reduced_model(design.wheel, design.support)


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


def critical_stage(system: SecondOrderSystem, diagram: CampbellResult,
                   orders: tuple[float, ...], disturbances: tuple[Disturbance, ...],
                   design: Design) -> list[CriticalSpeed]:
    """The critical speeds of ``system`` on its Campbell ``diagram`` at ``orders``, each
    marked with the ``disturbances`` that excite it (none marked for an empty tuple)."""
    return mark_excited(critical_speeds(system, diagram, orders=orders), disturbances,
                        design.wheel)


#: Most systems stacked in one batched eigen-call of :func:`imbalance_critical_batch`
#: (bounds the memory of a call).
STACK = 256


def imbalance_critical_batch(systems: Sequence[SecondOrderSystem], tops: Sequence[float]
                             ) -> list[list[CriticalSpeed] | None]:
    """The imbalance critical speeds (order 1) of many dense systems up to ``tops``
    [rad/s] without a Campbell sweep (:mod:`wheeliso.analysis.synchronous`): systems of
    one size stacked, :data:`STACK` at a time; a stack a system breaks (e.g. a singular
    ``K``) is solved one system at a time. ``None`` for a system it cannot solve: its
    critical speeds are then :func:`critical_stage`'s on its Campbell diagram."""
    out: list[list[CriticalSpeed] | None] = [None] * len(systems)
    by_size: dict[int, list[int]] = {}
    for i, s in enumerate(systems):
        by_size.setdefault(s.n_dofs, []).append(i)
    for group in by_size.values():
        for start in range(0, len(group), STACK):
            chunk = group[start:start + STACK]
            found = _stacked([systems[i] for i in chunk], [tops[i] for i in chunk])
            for i, f in zip(chunk, found, strict=True):
                out[i] = f
    return out


def _stacked(systems: list[SecondOrderSystem], tops: list[float]
             ) -> list[list[CriticalSpeed] | None]:
    try:
        return imbalance_critical_speeds(systems, tops)
    except np.linalg.LinAlgError:
        if len(systems) == 1:
            return [None]
        return [f for s, t in zip(systems, tops, strict=True) for f in _stacked([s], [t])]


def basis_check_speeds(speeds: np.ndarray) -> np.ndarray:
    """The speeds [rad/s] a modal basis is checked at: rest, mid-sweep, top of ``speeds``."""
    return np.array([0.0, speeds[speeds.size // 2], speeds[-1]])


def equivalent_support(platform: PlatformDesign,
                       effective: EffectiveStiffness | None = None) -> ElasticSupport:
    """The decoupled support at S of the effective-stiffness method (Eq. 6).

    Parameters
    ----------
    platform : PlatformDesign
        Geometry, heights and Rayleigh damping of the platform.
    effective : EffectiveStiffness, optional
        ``effective_stiffness(platform.platform)`` if already computed (one FE solve,
        :func:`wheeliso.fe.stiffness.effective_stiffness`); computed here otherwise.

    Returns
    -------
    ElasticSupport
        Diagonal ``Ks`` [N/m, N m/rad] at S, ``h_AS`` [m] from the effective stiffness,
        ``h_AF`` and ``h_AO`` [m] of the platform design, damping ``Cs = bb Ks`` (the
        stiffness-proportional part of the Rayleigh damping; the mass-proportional part
        has no counterpart at S). When every stiffness of the isolator follows one
        material (a mount set or a hexapod of three-parameter struts), the support does
        too (``moduli``: the whole of it, at A), so the reduced model beside carries the
        material's ``K(f)`` as the FE model does.
    """
    from wheeliso.fe.stiffness import effective_stiffness
    eff = effective if effective is not None else effective_stiffness(platform.platform)
    support = ElasticSupport.proportional(
        tuple(float(k) for k in eff.Ks),  # type: ignore[arg-type]
        h_AS=float(eff.h_AS), h_AF=platform.h_AF, h_AO=platform.h_AO,
        beta=platform.rayleigh[1],
    )
    modulus = _one_material(platform)
    if modulus is None:
        return support
    # every stiffness of the isolator follows one material: so does the support's, whole
    T = displacement_transfer(support.h_AS)
    return replace(support, moduli=(SupportModulus(T.T @ support.Ks @ T, modulus),))


def _one_material(platform: PlatformDesign) -> Modulus | None:
    """The material every stiffness of the isolator follows (no beams; each element with
    a stiffness has the same ``modulus``), else ``None``. The model's mesh (kept by
    :func:`~wheeliso.fe.model.isolator_mesh`): which elements have a stiffness does not
    depend on the height of the rigid master."""
    from wheeliso.fe.model import isolator_mesh
    mesh = isolator_mesh(platform.platform, platform.h_AF)
    if len(mesh.elements):
        return None
    found = {id(m): m for m in (getattr(e, "modulus", None) for e in mesh.discrete
                                if np.any(e.matrices(mesh.nodes).K))}
    if len(found) != 1:
        return None
    return next(iter(found.values()))


def beam_mass(platform: PlatformDesign) -> float:
    """Mass of the platform's beams ``sum rho A L`` [kg] (its mesh, no piezo layers: the
    model's, :func:`~wheeliso.fe.model.isolator_mesh`)."""
    from wheeliso.fe.model import isolator_mesh
    return isolator_mesh(platform.platform, platform.h_AF).total_beam_mass()


def reduced_beside(design: Design, settings: AnalysisSettings, speeds: np.ndarray,
                   stages: Stages, disturbances: tuple[Disturbance, ...]
                   ) -> tuple[EffectiveStiffness, ReducedBeside]:
    """The platform's effective stiffness, and the reduced model beside it: on the
    design's ``support`` or else the equivalent support, analysed without a run-up."""
    pd = design.platform
    assert pd is not None
    stages.stage("effective stiffness and equivalent support")
    from wheeliso.fe.stiffness import effective_stiffness
    effective = effective_stiffness(pd.platform)
    support = design.support if design.support is not None else equivalent_support(
        pd, effective)
    analysis = analyze_system(replace(design, support=support, run_up=None), settings,
                              speeds, stages, None, reduced_model(design.wheel, support),
                              disturbances)
    return effective, ReducedBeside(support=support, analysis=analysis)


def analyze_system(design: Design, settings: AnalysisSettings, speeds: np.ndarray,
                   stages: Stages, speed: float | None, sys: SecondOrderSystem,
                   disturbances: tuple[Disturbance, ...], *,
                   swept: SweptResponses | None = None) -> SystemAnalysis:
    """The passive analysis of ``sys`` (a model of ``design``) over ``speeds`` [rad/s]
    under ``disturbances`` (``design.disturbances``, checked by the caller); ``speed``
    [rad/s]: the modes there too. A viscoelastic ``sys``: the eigen and time-domain
    stages on its realisation (:mod:`wheeliso.pipeline.time_domain`), the
    frequency-domain ones on ``sys``. ``swept``: the basis check's sweep of ``sys`` over
    ``speeds``, read by the responses (:func:`~wheeliso.analysis.basis_sweep.swept_response`)."""
    orders = critical_orders(settings.harmonic_orders, disturbances, design, speeds)
    # eigen and time-domain stages on the realisation of a viscoelastic system
    if sys.is_viscoelastic:
        stages.stage(f"internal-variable realisation of the materials ({sys.name})")
    view, realisation = time_domain_view(sys, speeds, orders, run_up=design.run_up is not None)
    if design.run_up is not None:
        check_run_up(view, realisation, run_up_samples(
            design.run_up.profile, run_up_disturbances(disturbances), design.wheel,
            design.run_up.samples_per_period))
    stages.stage(f"modes at rest ({sys.name})")
    at_rest = modal(view, 0.0)
    if at_rest.eigenvalues.size == 0:
        raise InputError(f"every mode of the {sys.name} is overdamped at rest: nothing "
                         f"vibrates to analyse; lower {damping_keys(design)}")
    stages.stage(f"Campbell diagram, {speeds.size} speeds ({sys.name})")
    try:
        diagram = campbell(view, speeds, progress=stages.advance)
    except InputError as exc:
        raise InputError(f"{exc}; lower {damping_keys(design)}") from None
    plain = view.without_gyroscopics()
    stages.stage(f"Campbell diagram without gyroscopic term ({sys.name})")
    diagram0 = campbell(plain, speeds, progress=stages.advance)
    stages.stage(f"critical speeds ({sys.name})")
    crit = critical_stage(view, diagram, orders, disturbances, design)
    crit0 = critical_stage(plain, diagram0, orders, disturbances, design)
    n = sys.n_dofs
    diagram, diagram0 = physical_campbell(diagram, n), physical_campbell(diagram0, n)
    responses, rigid = _responses(design, sys, speeds, stages, crit, disturbances, swept)
    table_peaks = {d.name: harmonic_peaks(responses[d.name], design.wheel.abs_speed_range)
                   for d in disturbances if isinstance(d, HarmonicTable)}
    transient = _run_up(design, view, speeds, stages, crit, disturbances)
    stages.stage(f"design criteria ({sys.name})")
    criteria = check_criteria(design.wheel, at_rest, crit, design.criteria)
    wheel_modes = None
    if design.wheel.bearing is not None and sys.wheel_map is not None:
        stages.stage(f"the wheel's own modes ({sys.name})")
        wheel_modes = wheel_mode_study(view, design.wheel, at_rest=at_rest, criticals=crit)
    spectra = _spectra(design, sys, stages, diagram, disturbances)
    return SystemAnalysis(
        system=sys, at_rest=physical_modes(at_rest, n), campbell=diagram,
        campbell_no_gyro=diagram0,
        critical=crit, critical_no_gyro=crit0, responses=responses, criteria=criteria,
        peaks_in_range=output_peaks(responses, design.wheel.abs_speed_range),
        peaks_over_sweep=output_peaks(responses, None),
        at_speed=None if speed is None else physical_modes(modal(view, speed), n),
        critical_orders=orders,
        harmonic_peaks=table_peaks, spectra=spectra, run_up=transient,
        wheel_modes=wheel_modes, rigid_mount=rigid, realisation=realisation)


def _responses(design: Design, sys: SecondOrderSystem, speeds: np.ndarray, stages: Stages,
               crit: list[CriticalSpeed], disturbances: tuple[Disturbance, ...],
               swept: SweptResponses | None = None
               ) -> tuple[dict[str, DisturbanceResponse], dict[str, DisturbanceResponse]]:
    """The steady response to each disturbance (read from ``swept`` where it has it), and
    to the same loads on a rigid mount (for a model whose outputs are the loads at O)."""
    # resolve resonance peaks: add the critical speeds some disturbance excites to the grid
    peaks = [c.speed for c in crit if c.excitations]
    resp_speeds = np.union1d(speeds, np.asarray(peaks, dtype=float))
    responses: dict[str, DisturbanceResponse] = {}
    for dist in disturbances:
        stages.stage(f"{dist.description} response ({sys.name})")
        responses[dist.name] = swept_response(swept, sys, design.wheel, dist, resp_speeds)
        stages.advance(speeds.size)  # the added peak speeds are not counted
    rigid: dict[str, DisturbanceResponse] = {}
    if all(n in OUTPUT_NAMES for n in sys.outputs):  # the loads at O: a rigid mount beside
        hard = hard_mount_transfer(sys, _com_height(design, sys))
        rigid = {k: rigid_mount_response(r, hard) for k, r in responses.items()}
    return responses, rigid


def _run_up(design: Design, sys: SecondOrderSystem, speeds: np.ndarray, stages: Stages,
            crit: list[CriticalSpeed], disturbances: tuple[Disturbance, ...]
            ) -> RunUpResult | None:
    """The run-up transient of ``design.run_up`` on ``sys`` (None without one)."""
    if design.run_up is None:
        return None
    ru = design.run_up
    stages.stage(f"run-up transient ({sys.name})")
    transient = run_up(sys, design.wheel, run_up_disturbances(disturbances), ru.profile,
                       samples_per_period=ru.samples_per_period, initial=ru.initial,
                       critical=crit)
    stages.advance(speeds.size)
    return transient


def _spectra(design: Design, sys: SecondOrderSystem, stages: Stages,
             diagram: CampbellResult, disturbances: tuple[Disturbance, ...]
             ) -> Spectra | None:
    """The spectra at O of ``design.spectrum`` (None without one)."""
    if design.spectrum is None:
        return None
    stages.stage(f"spectra at O ({sys.name})")
    try:
        return design_spectra(sys, design.wheel, disturbances, design.spectrum,
                              com_height=_com_height(design, sys), campbell=diagram)
    except UndampedResonance as exc:
        raise InputError(f"{exc}: {damping_keys(design)}") from None


def _com_height(design: Design, system: SecondOrderSystem) -> float:
    """The wheel CoM above O [m]: the lever arm of the hard mount (``h_AF + h_AO``)."""
    if system.fe is not None:
        return system.fe.h_AF + system.fe.h_AO
    if design.support is not None:
        return design.support.h_AF + design.support.h_AO
    assert design.platform is not None  # a design has a support or a platform
    return design.platform.h_AF + design.platform.h_AO
