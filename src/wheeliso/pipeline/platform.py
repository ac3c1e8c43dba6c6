"""The pipeline's stages of a platform given by its geometry (the FE model).

:func:`wheeliso.pipeline.analyze_design` runs them in this order: the FE model (with
``[control]``: the active-control study first, :func:`control_study`, then its laminated
platform, open loop) -> the modal basis its convergence check chooses
(:func:`select_basis_stage`) -> the passive analysis on that basis, with the reduced
model beside it (:mod:`wheeliso.pipeline.stages`) -> its mode shapes
(:func:`platform_modes`) -> with ``[control]``: the laws compared (:func:`control_laws`),
the actuator limits and the layer placement (:func:`control_extras`).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.analysis.basis_check import FullSolves, ResponseCheck, select_by_response
from wheeliso.analysis.basis_sweep import SweptResponses
from wheeliso.analysis.modal import RIGID_MODE_HZ, is_wheel_mode, modal
from wheeliso.disturbance import check_disturbances
from wheeliso.errors import InputError
from wheeliso.fe.modes import NodalModes, nodal_mode_shapes
from wheeliso.models.modal_basis import (
    ModalConvergence,
    ModeSet,
    Stiffness,
    modal_convergence,
    modal_reduction,
    mode_set,
    oscillatory,
    select_basis,
)
from wheeliso.models.overdamped import carrying
from wheeliso.models.system import SecondOrderSystem
from wheeliso.pipeline.results import BarePlatform
from wheeliso.pipeline.stages import (
    BASIS_UNITS,
    FE_BUILD_UNITS,
    Stages,
    basis_check_speeds,
    damping_keys,
    design_model,
)
from wheeliso.pipeline.time_domain import time_domain_view
from wheeliso.spec import Design

if TYPE_CHECKING:
    from wheeliso.control.limits.placement import PlacementRanking
    from wheeliso.control.limits.run import ActuatorLimits
    from wheeliso.control.study.compare import LawComparison
    from wheeliso.control.study.plant_export import PlantExport
    from wheeliso.control.study.run import ActiveControlResult

__all__ = ["BASIS_CANDIDATES", "BASIS_COMPARE", "ChosenBasis", "basis_size", "choose_basis",
           "control_extras", "control_laws", "control_study", "design_plant_export", "fe_model",
           "platform_modes", "select_basis_stage"]

log = logging.getLogger("wheeliso.pipeline")


#: Basis sizes tried for the FE model's modal reduction.
BASIS_CANDIDATES = (8, 10, 12, 16, 20, 24, 30, 40)
#: Frequencies compared in the basis convergence check: the six system modes and the
#: seventh (local) mode of the design criteria.
BASIS_COMPARE = 7


def fe_model(design: Design, stages: Stages, n_speeds: int) -> SecondOrderSystem:
    """The full FE model of the design's platform, without piezo layers."""
    stages.stage("FE model of the platform")
    bare = design_model(design)
    log.info("FE model: %d dofs", bare.n_dofs)
    stages.advance(FE_BUILD_UNITS * n_speeds)
    return bare


def control_extras(design: Design, bare: SecondOrderSystem,
                    control: ActiveControlResult | None,
                    ) -> tuple[ActuatorLimits | None, PlacementRanking | None]:
    """The actuator limits (always with ``[control]``) and the layer placement (with
    ``[control] placement = true``) of the study's law (docs/control.md)."""
    if control is None:
        return None, None
    from wheeliso.control.limits.run import actuator_limits, placement_study

    t0 = time.perf_counter()
    limits = actuator_limits(control, design.wheel, design.disturbances)
    log.info("actuator limits: %.2f s", time.perf_counter() - t0)
    placement = None
    if control.settings.placement:
        t0 = time.perf_counter()
        placement = placement_study(bare, design.wheel, control, design.disturbances)
        log.info("layer placement: %.2f s", time.perf_counter() - t0)
    return limits, placement


def basis_size(design: Design, full: SecondOrderSystem, speeds: np.ndarray
               ) -> tuple[int, ModalConvergence]:
    """The smallest modal basis of ``full`` (the FE system of ``design``) whose lowest
    frequencies agree with the full model's within ``platform.modal_basis_tolerance``
    at rest, mid-sweep and at the top of ``speeds`` [rad/s], and whose responses at O agree
    with the full model's direct solves within it too: the check :func:`analyze_design`
    runs, for studies that reuse it without the whole analysis."""
    basis = choose_basis(design, full, speeds)
    return basis.n_modes, basis.convergence


def choose_basis(design: Design, full: SecondOrderSystem, speeds: np.ndarray, *,
                 solves: FullSolves | None = None, stiffness: Stiffness | None = None
                 ) -> ChosenBasis:
    """:func:`basis_size` with the reduced system it chose and both checks; ``solves``,
    ``stiffness``: the full model's direct solves and the factorisation of its ``K``
    already made (a batch's per-design check, :mod:`wheeliso.study.fe_basis`), reused."""
    return select_basis_stage(design, full, speeds, Stages(None), solves=solves,
                              stiffness=stiffness)


@dataclass(frozen=True, eq=False)
class ChosenBasis:
    """The modal basis the pipeline analyses an FE design on, and its two checks;
    ``swept``: the response check's sweep of ``system`` (for later stages on it)."""

    n_modes: int
    system: SecondOrderSystem
    convergence: ModalConvergence
    response: ResponseCheck
    swept: SweptResponses | None = None


def select_basis_stage(design: Design, full: SecondOrderSystem, speeds: np.ndarray,
                       stages: Stages, *, solves: FullSolves | None = None,
                       stiffness: Stiffness | None = None) -> ChosenBasis:
    """The smallest basis of ``full`` (the system analysed), modes and their residual
    vectors, within the design's tolerance by its frequencies and by its responses at O
    (``solves``, ``stiffness``: as :func:`choose_basis` takes them)."""
    pd = design.platform
    assert pd is not None
    stages.stage("modal basis: convergence check")
    # a model smaller than the smallest basis (a rigid plate on massless struts: six
    # dofs) is analysed on all its modes, which is the full model exactly
    candidates: tuple[int, ...] = (BASIS_CANDIDATES if full.n_dofs >= BASIS_CANDIDATES[0]
                                   else (full.n_dofs,))
    check = basis_check_speeds(speeds)
    # one factorisation and eigen-solution for every candidate
    modes = _mode_set(full, stiffness)
    solves = FullSolves(full) if solves is None or solves.system is not full else solves
    # compare the seven lowest frequencies, or fewer if strong damping leaves fewer
    # vibration modes (counted on the largest candidate basis)
    n_vibrating, wheel = _vibration_modes_at_rest(modes)
    if n_vibrating == 0:
        raise InputError(f"every mode of the FE model is overdamped at rest: nothing "
                         f"vibrates to analyse; lower {damping_keys(design)}")
    # a two-body wheel: every frequency up to its highest own mode (docs/wheel.md)
    n_compare = min(max(BASIS_COMPARE, wheel[-1] + 1 if wheel else 0), n_vibrating)
    # nearly overdamped modes above the mode set among the lowest damped frequencies:
    # the mode set grows to carry them, the only candidate that can (counted once: the
    # checks below are handed what was carried, for the same count and pair)
    carried = carrying(modes, n_compare, pd.rayleigh, candidates)
    modes, candidates = carried.modes, carried.candidates
    try:
        # candidates tried smallest first, none after the first within tolerance
        n_freq, conv = select_basis(full, tol=pd.modal_tolerance, speeds=check,
                                    n_compare=n_compare, candidates=candidates,
                                    modes=carried, every=False, rayleigh=pd.rayleigh)
        sizes = [c for c in candidates if n_freq <= c <= full.n_dofs]
        n_modes, response = select_by_response(
            ((c, modes.reduction(c)) for c in sizes), full, design.wheel,
            check_disturbances(design.disturbances), speeds, design.wheel.abs_speed_range,
            pd.modal_tolerance, solves)
        if n_modes not in conv.n_modes:  # the responses needed more: their frequencies too
            conv = modal_convergence(full, [c for c in candidates if n_compare <= c <= n_modes],
                                     check, n_compare=n_compare, modes=carried,
                                     rayleigh=pd.rayleigh)
    except InputError as exc:
        raise InputError(f"platform.modal_basis_tolerance: {exc}") from None
    log.info("modal basis: %d modes (frequencies: %d; responses at O: error %.2g%s, %d "
             "direct solves)", n_modes, n_freq, response.error,
             " against the full model solved accurately" if response.accurate else "",
             response.n_solves)
    stages.advance(BASIS_UNITS * speeds.size)
    chosen = modes.reduction(n_modes)
    swept = solves.swept if solves.swept is not None and solves.swept.system is chosen else None
    return ChosenBasis(n_modes, chosen, conv, response, swept)


def _vibration_modes_at_rest(modes: ModeSet) -> tuple[int, list[int]]:
    """How many vibration modes at rest the largest basis of ``modes`` has (all its modes
    and their residual vectors), and which of them are the wheel's own (a two-body wheel):
    :func:`~wheeliso.analysis.modal.modal` on that reduction, the count and the types.
    Without a two-body wheel only the count is needed: the eigenvalues of the same
    first-order matrix, made from the projected ``K``, ``C`` (``M = I``) alone
    (:meth:`~wheeliso.models.modal_basis.ModeSet.frequency_model`: the same numbers) by
    LAPACK without the eigenvectors (the same eigenvalues, to the bit on the examples; a
    count differs only for one on the threshold of ``oscillatory``), with no maps or types,
    unless an eigenvalue is small enough to be a rigid-body motion
    (:func:`~wheeliso.analysis.modal.rigid_body` reads the eigenvectors)."""
    n = modes.phi.shape[1]
    if modes.system.wheel_map is None and not modes.system.internal_dofs:
        lam = np.linalg.eigvals(modes.frequency_model(n).state_matrices(0.0)[0])
        if not np.any(np.abs(lam) < 2 * np.pi * RIGID_MODE_HZ):
            # modal() counts at most the basis's modes (not its residual vectors)
            return min(int(np.count_nonzero(oscillatory(lam))), n), []
    probe = modal(modes.reduction(n), 0.0)
    return probe.eigenvalues.size, [i for i, t in enumerate(probe.types) if is_wheel_mode(t)]


def _mode_set(full: SecondOrderSystem, stiffness: Stiffness | None = None) -> ModeSet:
    """The modes of the largest candidate basis (or every dof of a small system)."""
    return mode_set(full, min(BASIS_CANDIDATES[-1], full.n_dofs), stiffness=stiffness)


def control_laws(design: Design, control: ActiveControlResult | None,
                  bare: SecondOrderSystem, speeds: np.ndarray, stages: Stages
                  ) -> LawComparison | None:
    """``[[control.compare]]``: the laws side by side over the sweep (control/study/compare.py)."""
    if control is None or not control.settings.compare:
        return None
    from wheeliso.control.study.compare import compare_laws

    stages.stage(f"control laws compared, {speeds.size} speeds")
    passive = modal_reduction(bare, min(control.settings.n_modes, bare.n_dofs))
    return compare_laws(control, control.settings.compare, speeds, design.wheel,
                        passive=passive, progress=stages.scaled(speeds.size))


def control_study(design: Design, bare: SecondOrderSystem, stages: Stages,
                   speed: float | None, n: int) -> ActiveControlResult | None:
    """The active-control study of a design with ``[control]`` (None without): it lays
    the piezo layers on ``bare`` and its platform is the system the pipeline analyses."""
    if design.control is None:
        return None
    if bare.is_viscoelastic:  # the study lays its layers on the full model, dense
        names = ", ".join(t.modulus.name for t in bare.moduli)
        raise InputError(
            f"[control] on an isolator of a viscoelastic material ({names}) is not "
            "supported yet: the active-control study integrates the full FE model, which "
            "would need its realisation with internal coordinates; remove [control] or "
            "give the isolator an elastic (or viscous) model")
    from wheeliso.control.study.run import active_control_study
    from wheeliso.models.sparse_linalg import MAX_DENSE_DOFS

    if bare.n_dofs > MAX_DENSE_DOFS:  # the study solves the full laminated model densely
        pd = design.platform
        assert pd is not None
        raise InputError(
            f"platform.elements_per_segment = "
            f"{getattr(pd.platform, 'elements_per_segment', None)} gives "
            f"{bare.n_dofs} dofs; with [control] at most MAX_DENSE_DOFS = {MAX_DENSE_DOFS} "
            "(the active-control study solves the full model densely)")

    cs = design.control if speed is None else replace(design.control, speed=speed)
    stages.stage("active-control study")
    # n units per stage of the study; its stages show on the bar and go to the log
    return active_control_study(bare, design.wheel, cs, progress=stages.scaled(n))


def platform_modes(full: SecondOrderSystem, bare: SecondOrderSystem,
                   control: ActiveControlResult | None, stages: Stages
                   ) -> tuple[NodalModes, BarePlatform | None]:
    """The lowest modes at rest at every node of ``full`` (the platform analysed), and
    with ``[control]`` the bare platform beside it: its modes and its critical speed."""
    stages.stage("FE mode shapes")
    n_shapes = min(7, full.n_dofs)
    modes = nodal_mode_shapes(full, n_modes=n_shapes)
    if control is None:
        return modes, None
    return modes, BarePlatform(fe_system=bare, modes=nodal_mode_shapes(bare, n_modes=n_shapes),
                               critical=control.critical_passive)


def design_plant_export(design: Design, speed: float) -> PlantExport:
    """The state-space models of ``export --mat --speed``: with ``[control]`` the open-loop
    plant and the closed loop on the control Ritz basis (nothing else of the study runs),
    without it the design's model at ``speed`` [rad/s]."""
    from wheeliso.control.study.plant_export import (
        PlantExport,
        design_plant,
        passive_state_space,
        plant_export,
    )

    system = design_model(design)
    if design.control is None:
        # a state-space model is a time-domain one: a viscoelastic model's realisation
        system, _ = time_domain_view(system, np.array([float(speed), design.wheel.max_abs_speed]),
                                     (1.0,), run_up=True)
        return PlantExport(speed=float(speed), open_loop=None,
                           closed_loop=passive_state_space(system, speed),
                           law="none (passive)", model=system.name)
    red, loops, law = design_plant(system, design.control)
    return plant_export(red, loops, law, speed)
