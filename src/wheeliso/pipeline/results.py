"""What :func:`wheeliso.pipeline.analyze_design` returns: the typed results of one design."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.campbell import CampbellResult
from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.harmonic_peaks import HarmonicPeaks
from wheeliso.analysis.modal import ModalResult
from wheeliso.analysis.output_peaks import SweepPeak
from wheeliso.analysis.response import DisturbanceResponse, transmissibility
from wheeliso.analysis.run_up import RunUpResult
from wheeliso.analysis.spectra import Spectra
from wheeliso.analysis.wheel_modes import WheelModes
from wheeliso.as_data import AsData
from wheeliso.design.criteria import Criterion, DesignVerdict
from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import ModalConvergence
from wheeliso.models.realisation import RealisationReport
from wheeliso.models.support import ElasticSupport
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers import PaperComparison
from wheeliso.spec import Design
from wheeliso.units import to_rpm

FloatArray = NDArray[np.float64]

if TYPE_CHECKING:  # the FE, coupled and control paths' types: imported where they run
    from wheeliso.analysis.basis_check import ResponseCheck
    from wheeliso.control.limits.placement import PlacementRanking
    from wheeliso.control.limits.run import ActuatorLimits
    from wheeliso.control.study.compare import LawComparison
    from wheeliso.control.study.run import ActiveControlResult
    from wheeliso.fe.modes import NodalModes
    from wheeliso.fe.stiffness import EffectiveStiffness
    from wheeliso.pipeline.coupled import CoupledAnalysis

__all__ = ["BarePlatform", "DesignAnalysis", "PlatformAnalysis", "ReducedBeside",
           "SystemAnalysis"]


@dataclass(frozen=True, repr=False)
class BarePlatform(AsData):
    """The platform without its piezo layers, shown beside the laminated one analysed.

    A design with ``[control]`` specifies the laminated platform; the headline analyses
    run on it, and this is the comparison.

    Attributes
    ----------
    fe_system : SecondOrderSystem
        The full FE model without the layers.
    modes : NodalModes
        Its lowest modes at rest at every node (undamped).
    critical : CriticalSpeed
        Its forward-whirl, imbalance-excited critical speed (the control study's search).
    """

    fe_system: SecondOrderSystem
    modes: NodalModes
    critical: CriticalSpeed

    @property
    def critical_rpm(self) -> float:
        """The forward-whirl critical speed [rpm]."""
        return float(to_rpm(self.critical.speed))


@dataclass(frozen=True, repr=False)
class SystemAnalysis(AsData):
    """The passive analysis of one system: what :func:`wheeliso.pipeline.stages.
    analyze_system` returns, and the fields of the same names in :class:`DesignAnalysis`
    (documented there), which adds the design, its settings and its verdict."""

    system: SecondOrderSystem
    at_rest: ModalResult
    campbell: CampbellResult
    campbell_no_gyro: CampbellResult
    critical: list[CriticalSpeed]
    critical_no_gyro: list[CriticalSpeed]
    responses: dict[str, DisturbanceResponse]
    criteria: list[Criterion]
    peaks_in_range: dict[str, dict[str, SweepPeak]]
    peaks_over_sweep: dict[str, dict[str, SweepPeak]]
    at_speed: ModalResult | None = None
    critical_orders: tuple[float, ...] = ()
    harmonic_peaks: dict[str, HarmonicPeaks] = field(default_factory=dict)
    spectra: Spectra | None = None
    run_up: RunUpResult | None = None
    wheel_modes: WheelModes | None = None
    rigid_mount: dict[str, DisturbanceResponse] = field(default_factory=dict)
    realisation: RealisationReport | None = None


@dataclass(frozen=True, repr=False)
class ReducedBeside(AsData):
    """The reduced 6-DOF model beside an FE platform, and its passive analysis.

    Attributes
    ----------
    support : ElasticSupport
        Its support at S: the design's ``support``, or the equivalent support derived
        from the platform's effective stiffness (without piezo layers, as in the paper).
    analysis : SystemAnalysis
        The passive analysis of the 6-DOF model on ``support`` (no run-up, no modes at a
        speed of interest).
    """

    support: ElasticSupport
    analysis: SystemAnalysis


@dataclass(frozen=True, repr=False)
class PlatformAnalysis(AsData):
    """The FE platform's own results, beside the reduced model derived from it.

    Attributes
    ----------
    effective : EffectiveStiffness
        ``K_A``, ``Ks``, ``h_AS`` and the residual of the diagonal fit (Eq. 6).
    n_dofs_full : int
        Size of the full FE model.
    n_modes : int
        Size of the modal basis used for the sweeps.
    convergence : ModalConvergence
        Errors of the candidate bases against the full eigen-solution at a few speeds;
        the chosen one is the first within the design's tolerance.
    reduced : ReducedBeside
        The 6-DOF model built from ``Ks`` and ``h_AS`` (or the design's ``support``):
        its support and its passive analysis.
    modes : NodalModes
        The lowest modes at rest at every node of ``fe_system``, for drawing.
    fe_system : SecondOrderSystem
        The full FE model analysed (the sweeps use its modal basis): with ``[control]``
        the platform with its piezo layers' stiffness and mass, open loop.
    beam_mass : float
        Mass of the platform's beams ``sum rho A L`` [kg] (without piezo layers).
    bare : BarePlatform, optional
        With ``[control]``: the platform without the layers, for comparison.
    response_check : ResponseCheck, optional
        The basis checked by its responses at O against direct solves of the full model
        at the peak speeds (:mod:`wheeliso.analysis.basis_check`); the chosen size is the
        first within the tolerance by both checks.
    """

    effective: EffectiveStiffness
    n_dofs_full: int
    n_modes: int
    convergence: ModalConvergence
    reduced: ReducedBeside
    modes: NodalModes
    fe_system: SecondOrderSystem
    beam_mass: float
    bare: BarePlatform | None = None
    response_check: ResponseCheck | None = None

    @property
    def support(self) -> ElasticSupport:
        """The support at S of the reduced model beside (``reduced.support``)."""
        return self.reduced.support


@dataclass(frozen=True, repr=False)
class DesignAnalysis(AsData):
    """Everything ``wheeliso analyze`` reports for one design.

    For a design given by its platform geometry, the analyses run on the FE model's modal
    basis and ``platform`` holds the FE-specific results. ``responses`` holds the steady
    response to each of ``design.disturbances`` under its name (by default ``"static"``,
    ``"dynamic"``, ``"combined"``); each critical speed carries the names of the
    disturbances that excite it (``excitations``). ``critical_orders`` are the orders
    ``k`` of the lines ``omega = k |Omega|`` searched for them (and drawn in the Campbell
    diagram): the settings' ``harmonic_orders`` and every ``|h|`` of the disturbances with
    a non-zero load. ``harmonic_peaks`` holds, for each harmonic table of the design
    (under its name), the peak of each output at O over the working speed range and the
    harmonic causing it.
    ``reference`` holds the named paper's printed values beside these results and its
    studies' typed results. ``spectra`` holds the spectra at O when the design asks for
    them (``design.spectrum``). ``run_up`` holds the run-up transient of ``design.run_up``
    (on the system analysed; for a platform design not repeated on the reduced model).
    ``wheel_modes`` (a wheel with a bearing): the wheel's own modes on a rigid mount and
    on the isolator, at rest and at the top speed.
    ``control_laws`` (``[[control.compare]]``): the laws side by side over the sweep
    speeds (:func:`wheeliso.control.compare.compare_laws`).
    ``criteria`` are those of ``system``; ``verdict`` is the design's top-level verdict
    over every model the run evaluated them on (this system, the reduced model beside an
    FE platform, a paper study's two-body wheel) that ``criteria.apply_to`` selects.
    ``peaks_in_range`` and ``peaks_over_sweep`` hold, per response, the peak of each output
    at O and of the radial resultants over the working speed range and over the sweep
    (:func:`~wheeliso.analysis.output_peaks.output_peaks`).
    ``rigid_mount`` holds, under the same names as ``responses``, the same loads on a
    rigid mount (the wheel bolted at O:
    :func:`~wheeliso.analysis.response.rigid_mount_response`), the reference of
    :meth:`transmissibility` (empty for a model with outputs other than the loads at O).
    ``realisation`` (a viscoelastic system): how its materials were realised with internal
    coordinates for the Campbell diagrams, critical speeds, modes and run-up (band, size,
    largest error; :mod:`wheeliso.pipeline.time_domain`); ``None`` for an elastic one.
    ``coupled`` (a design with ``[structure]``): the wheel on its isolator on the
    spacecraft structure, with the line of sight and the pointing budget's verdicts
    (:mod:`wheeliso.pipeline.coupled`); the fields above stay the rigid mount's.
    """

    design: Design
    settings: AnalysisSettings
    system: SecondOrderSystem
    at_rest: ModalResult
    campbell: CampbellResult
    campbell_no_gyro: CampbellResult
    critical: list[CriticalSpeed]
    critical_no_gyro: list[CriticalSpeed]
    responses: dict[str, DisturbanceResponse]
    criteria: list[Criterion]
    verdict: DesignVerdict
    peaks_in_range: dict[str, dict[str, SweepPeak]]
    peaks_over_sweep: dict[str, dict[str, SweepPeak]]
    platform: PlatformAnalysis | None = None
    at_speed: ModalResult | None = None
    control: ActiveControlResult | None = None
    reference: PaperComparison | None = None
    critical_orders: tuple[float, ...] = ()
    harmonic_peaks: dict[str, HarmonicPeaks] = field(default_factory=dict)
    spectra: Spectra | None = None
    run_up: RunUpResult | None = None
    wheel_modes: WheelModes | None = None
    actuator_limits: ActuatorLimits | None = None
    placement: PlacementRanking | None = None
    control_laws: LawComparison | None = None
    rigid_mount: dict[str, DisturbanceResponse] = field(default_factory=dict)
    realisation: RealisationReport | None = None
    coupled: CoupledAnalysis | None = None

    @property
    def speed_range(self) -> tuple[float, float]:
        """Working range of ``|Omega|`` [rad/s]."""
        return self.design.wheel.abs_speed_range

    def transmissibility(self, disturbance: str, output: str) -> FloatArray:
        """Peak amplitude of ``output`` at O over that of the same load on a rigid mount,
        per response speed (:func:`~wheeliso.analysis.response.transmissibility`)."""
        if disturbance not in self.rigid_mount:
            raise InputError(f"disturbance = {disturbance!r} has no rigid-mount reference; "
                             f"available: {', '.join(self.rigid_mount) or 'none'}")
        return transmissibility(self.responses[disturbance], self.rigid_mount[disturbance],
                                output)

    def _summary(self) -> list[tuple[str, str]]:
        """The short ``repr``: design, model, speed range, lowest modes, critical speeds
        in the range and the design's verdict over every model it counts."""
        lo, hi = (float(to_rpm(w)) for w in self.speed_range)
        f = self.at_rest.frequencies_hz
        lowest = ", ".join(f"{x:.2f}" for x in f[:6]) + (" ..." if f.size > 6 else "")
        inside = [c for c in self.critical if lo <= abs(float(to_rpm(c.speed))) <= hi]
        # the design's top-level verdict (every counted model), as summary.md opens with
        v = self.verdict
        n_models = sum(v.counted)
        verdict = ("fail: " + "; ".join(f"{f.criterion.key} on the {f.model}"
                                        for f in v.failures)
                   if not v.passes else
                   f"pass ({n_models} model{'s' if n_models != 1 else ''} counted)")
        return [
            ("design", self.design.name),
            ("model", f"{self.system.name} ({self.system.n_dofs} dofs)"),
            ("speed range", f"{lo:g} to {hi:g} rpm"),
            ("lowest modes at rest", f"{lowest} Hz"),
            ("critical speeds in range",
             ", ".join(f"{to_rpm(c.speed):.1f} rpm ({c.mode_type})" for c in inside)
             or "none"),
            ("responses", ", ".join(self.responses)),
            ("verdict", verdict),
        ]

    def _table(self) -> dict[str, Any]:
        """Every response's table (:meth:`DisturbanceResponse.columns`) in long form, its
        disturbance in the first column."""
        cols: dict[str, list[Any]] = {"disturbance": []}
        for name, resp in self.responses.items():
            table = resp.columns()
            n = table["speed_rpm"].size
            done = len(cols["disturbance"])
            cols["disturbance"] += [name] * n
            for k, v in table.items():
                cols.setdefault(k, [float("nan")] * done).extend(v.tolist())
            for column in cols.values():
                column.extend([float("nan")] * (done + n - len(column)))
        return cols
