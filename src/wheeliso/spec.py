"""Designs as data: a wheel on its support or platform, the criteria, the options.

Nothing here solves anything: a platform design holds its geometry, and its effective
stiffness and equivalent support at S are derived by the pipeline's stages
(:func:`wheeliso.pipeline.stages.equivalent_support`) when an analysis needs them. The
paper's built-in designs live in :mod:`wheeliso.papers.zhou_li_2012`. A platform design
holds its :class:`~wheeliso.fe.isolator.Isolator` as data (the paper's folded-beam
geometry by default, a value made at run time): spec sits above ``fe`` in the layers
(pyproject.toml's import-linter contract), so it imports ``fe`` at module level.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from wheeliso.analysis.pointing_settings import PointingSettings
from wheeliso.analysis.run_up import RunUpSettings
from wheeliso.analysis.spectrum_settings import SpectrumSettings
from wheeliso.disturbance import IMBALANCES, Disturbance
from wheeliso.errors import InputError, check_positive
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.isolator import Isolator
from wheeliso.models.support import ElasticSupport
from wheeliso.structure.mounting import StructureMounting
from wheeliso.wheel import Wheel

if TYPE_CHECKING:  # python-control is imported only when a control study runs
    from wheeliso.control.study.settings import ActiveControlSettings

__all__ = ["CRITERIA_MODELS", "PLATFORM_MODELS", "WHEEL_MODELS", "Design", "CriteriaSettings",
           "PlatformDesign"]


#: The models a design's criteria are evaluated on, by the names ``criteria.apply_to``
#: uses (docs/input.md): the platform's model, and the wheel's.
PLATFORM_MODELS: dict[str, str] = {"fe_platform": "FE platform",
                                   "reduced_model": "reduced model"}
WHEEL_MODELS: dict[str, str] = {"rigid_wheel": "rigid wheel",
                                "wheel_own_modes": "wheel with its own modes"}
CRITERIA_MODELS: dict[str, str] = {**PLATFORM_MODELS, **WHEEL_MODELS}


@dataclass(frozen=True)
class CriteriaSettings:
    """Thresholds of the design criteria (Zhou & Li 2012, section 3.1).

    Parameters
    ----------
    first_six_max_hz : float or None
        Upper limit for the first six natural frequencies [Hz]; ``None`` uses the
        paper's rule ``sqrt(2)/120 * R1`` with ``R1`` the lowest working ``|speed|`` in rpm.
    seventh_min_hz : float or None
        Lower limit for the seventh natural frequency [Hz]; ``None`` uses ``R2/60``.
    axial_rotation_min_hz : float
        Lower limit for the axial rotation frequency [Hz] so attitude
        control torques pass (paper: 8 Hz).
    apply_to : tuple of str
        The models whose criteria the design's verdict counts, names of
        :data:`CRITERIA_MODELS` (a platform model, a wheel model, or both); empty (the
        default): every model the run evaluated them on
        (:func:`wheeliso.design.criteria.design_verdict`).
    """

    first_six_max_hz: float | None = None
    seventh_min_hz: float | None = None
    axial_rotation_min_hz: float = 8.0
    apply_to: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        unknown = [m for m in self.apply_to if m not in CRITERIA_MODELS]
        if unknown or len(set(self.apply_to)) != len(self.apply_to):
            raise InputError(f"criteria.apply_to = {list(self.apply_to)!r}: each of "
                             f"{', '.join(repr(k) for k in CRITERIA_MODELS)} at most once")


@dataclass(frozen=True)
class PlatformDesign:
    """An isolator given by its geometry, analysed by finite elements.

    Parameters
    ----------
    platform : Isolator
        Any :class:`~wheeliso.fe.isolator.Isolator` (default: the paper's folded-beam
        template): the template's geometry, section, material, layout and mesh density;
        a platform given by its mesh (``[platform] bdf``: a Nastran deck,
        :mod:`wheeliso.fe.mesh_platform`); a general platform (any folds, beam angles,
        hub: :mod:`wheeliso.fe.fold`).
    h_AF : float
        Height of the wheel CoM above the plate centre A [m].
    h_AO : float
        Height of A above the mounting-plane centre O [m].
    rayleigh : (float, float)
        Rayleigh damping ``C = aa M + bb K`` [1/s, s] (paper 1e-4 each, section 4.3).
    include_beam_mass : bool
        Beam mass in the FE model (the effective-stiffness model always ignores it).
    modal_tolerance : float
        Largest relative error of the seven lowest damped frequencies of the modal basis
        against the full FE eigen-solution, checked at rest, mid-sweep and at the top of
        the sweep; the smallest basis meeting it is used for the sweeps.
    """

    platform: Isolator = field(default_factory=FoldedBeamPlatform)
    h_AF: float = 0.02
    h_AO: float = 0.055
    rayleigh: tuple[float, float] = (1e-4, 1e-4)
    include_beam_mass: bool = True
    modal_tolerance: float = 1e-4

    def __post_init__(self) -> None:
        check_positive("platform h_AO [m]", self.h_AO)
        check_positive("platform h_AF [m]", self.h_AF, allow_zero=True)
        if len(self.rayleigh) != 2:
            raise InputError(f"rayleigh must be (aa, bb), got {self.rayleigh!r}")
        check_positive("rayleigh aa [1/s]", self.rayleigh[0], allow_zero=True)
        check_positive("rayleigh bb [s]", self.rayleigh[1], allow_zero=True)
        tol = check_positive("modal_basis_tolerance", self.modal_tolerance)
        if tol >= 0.1:
            raise InputError(f"modal_basis_tolerance must be < 0.1, got {tol!r}")


@dataclass(frozen=True)
class Design:
    """A wheel on its elastic support, with the criteria it must meet.

    Give ``support`` (``Ks`` at S: the reduced model) or ``platform`` (the geometry: the
    finite element model, with the reduced model from its equivalent support beside it;
    ``support``, if also given, replaces that equivalent support). ``control`` (which
    needs ``platform``) adds the piezoelectric active-control study. ``reference`` names
    a reproduced paper (a key of :data:`wheeliso.papers.REFERENCES`) whose printed values
    the analysis puts beside its own.
    ``disturbances`` are what the wheel excites, each analysed for its steady response
    and its critical speeds (default: the static, dynamic and combined imbalance of
    ``wheel``). ``spectrum`` asks for the spectra at O (speed-averaged over a wheel-speed
    distribution, a broadband PSD; isolator vs hard-mounted); ``None``: none. ``run_up``
    (optional) adds a run-up or run-down transient driven by the disturbances
    (:func:`wheeliso.analysis.run_up.run_up_disturbances`). ``structure`` (optional)
    mounts the isolated wheel on a spacecraft structure, analysed coupled beside the
    rigid mount; ``pointing`` (which needs ``structure``) judges the line of sight by a
    pointing budget (docs/structure.md).
    """

    name: str
    wheel: Wheel
    support: ElasticSupport | None = None
    criteria: CriteriaSettings = field(default_factory=CriteriaSettings)
    reference: str | None = None
    platform: PlatformDesign | None = None
    control: ActiveControlSettings | None = None
    disturbances: tuple[Disturbance, ...] = IMBALANCES
    spectrum: SpectrumSettings | None = None
    run_up: RunUpSettings | None = None
    structure: StructureMounting | None = None
    pointing: PointingSettings | None = None

    def __post_init__(self) -> None:
        if self.pointing is not None and self.structure is None:
            raise InputError("[pointing] needs a [structure]: the line of sight is a "
                             "function of the payload's motion on the structure")
        if self.support is None and self.platform is None:
            raise InputError("a design needs a support ([support]: Ks at S) or a platform "
                             "given by its geometry ([platform]); got neither")
        if self.control is not None and self.platform is None:
            raise InputError("an active-control study needs a platform given by its "
                             "geometry ([platform]), not only Ks ([support])")
        if self.control is not None and self.wheel.bearing is not None:
            raise InputError("[control] with a two-body wheel ([wheel.bearing]) is not "
                             "supported yet: the piezo study's Rayleigh damping would replace "
                             "the bearing's; omit one of them")
        if self.platform is not None:  # what the isolator cannot serve (fe/isolator.py)
            for feature, wanted in (("reference", self.reference), ("control", self.control)):
                why = None if wanted is None else self.platform.platform.unsupported(feature)
                if why is not None:
                    raise InputError(why)
