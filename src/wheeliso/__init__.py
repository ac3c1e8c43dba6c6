"""wheeliso: micro-vibration isolation platforms for spacecraft reaction/momentum wheels.

The public API, in pipeline order (SI units inside; convert at the edges with
:mod:`wheeliso.units`):

- the wheel and its disturbances: :class:`Wheel`, :class:`RigidBody`, :class:`Bearing`
  (the flywheel on its bearing: the two-body wheel), the
  :class:`Disturbance` protocol (:class:`Harmonic` s) and its :class:`Imbalance`,
  :func:`imbalance_force`, :func:`imbalance_phasor`;
- the support and the models: :class:`ElasticSupport`, :func:`reduced_model`, the finite
  element platform :class:`FoldedBeamPlatform` with :func:`wheel_on_platform` and
  :func:`effective_stiffness`, :func:`modal_reduction`; all produce the spine
  :class:`SecondOrderSystem`;
- analyses of any such system: :func:`modal`, :func:`campbell`,
  :func:`critical_speeds`, :func:`disturbance_response`, :func:`imbalance_response`,
  :func:`harmonic_response`; spectra at O, on the isolator and hard-mounted
  (:class:`SpectrumSettings`, :class:`SpeedDistribution`, :class:`BroadbandPSD`,
  :func:`design_spectra` -> :class:`Spectra`); run-ups and run-downs at a varying speed
  (:class:`SpeedProfile`, :func:`run_up` -> :class:`RunUpResult`);
- the other isolator families: :class:`Hexapod` (struts), :class:`MountSet`
  (viscoelastic mounts), each an isolator of :func:`wheel_on_platform`;
- the spacecraft: :class:`ModalStructure` (:func:`load_structure`,
  :func:`save_structure`), :func:`couple` and :func:`couple_many` (the wheels on it);
- design: :class:`Design`, :class:`PlatformDesign`, :func:`zhou_li_2012`,
  :func:`zhou_li_2012_platform` (from :mod:`wheeliso.papers.zhou_li_2012`),
  :func:`equivalent_support`, :func:`check_criteria`, :func:`analyze_design`,
  :func:`compare` (designs side by side -> :class:`Comparison`), :func:`load_design`,
  :func:`save_design`;
- a wheel test to a disturbance model: :func:`read_test`, and
  :func:`wheeliso.identify.identify` -> :class:`Identification` (not a top-level name:
  ``wheeliso.identify`` is its package).

Importing wheeliso changes no global state and imports none of its subpackages: each
name below is imported on first use (PEP 562), so a command or a script pays only for
what it uses (matplotlib only to draw; scipy.optimize only where a crossing is refined
or an optimiser runs; the identification's scipy.signal and scipy.stats only for it).
"""

from typing import TYPE_CHECKING

from wheeliso._lazy import lazy_exports
from wheeliso._version import __version__
from wheeliso.errors import InputError

if TYPE_CHECKING:  # the names for type checkers; at run time __getattr__ imports them
    from wheeliso.analysis.campbell import CampbellResult, campbell
    from wheeliso.analysis.critical import CriticalSpeed, critical_speeds
    from wheeliso.analysis.modal import ModalResult, modal
    from wheeliso.analysis.response import (
        DisturbanceResponse,
        HarmonicResponse,
        disturbance_response,
        harmonic_response,
        imbalance_response,
    )
    from wheeliso.analysis.run_up import RunUpResult, run_up
    from wheeliso.analysis.spectra import Spectra, design_spectra
    from wheeliso.analysis.spectrum_settings import SpectrumSettings, SpeedDistribution
    from wheeliso.design.criteria import Criterion, check_criteria
    from wheeliso.design.settings import AnalysisSettings
    from wheeliso.disturbance import (
        BroadbandPSD,
        Disturbance,
        Harmonic,
        Imbalance,
        SpeedProfile,
        imbalance_force,
        imbalance_phasor,
    )
    from wheeliso.fe import FoldedBeamPlatform, effective_stiffness, wheel_on_platform
    from wheeliso.fe.hexapod import Hexapod
    from wheeliso.fe.mounts import MountSet
    from wheeliso.identify import Identification, read_test
    from wheeliso.io.designfile.config import load_design
    from wheeliso.io.designfile.writer import save_design
    from wheeliso.models.modal_basis import modal_reduction
    from wheeliso.models.six_dof import reduced_model
    from wheeliso.models.support import ElasticSupport
    from wheeliso.models.system import SecondOrderSystem
    from wheeliso.papers.zhou_li_2012 import zhou_li_2012, zhou_li_2012_platform
    from wheeliso.pipeline import DesignAnalysis, analyze_design, equivalent_support
    from wheeliso.pipeline.compare import Comparison, compare
    from wheeliso.spec import CriteriaSettings, Design, PlatformDesign
    from wheeliso.structure.coupling import couple, couple_many
    from wheeliso.structure.modal_file import load_structure, save_structure
    from wheeliso.structure.modal_model import ModalStructure
    from wheeliso.units import g_cm, g_cm2, hz, rpm, to_hz, to_rpm
    from wheeliso.wheel import Bearing, RigidBody, Wheel

__all__ = [
    "__version__",
    "AnalysisSettings", "Bearing", "CampbellResult", "CriteriaSettings", "Criterion",
    "CriticalSpeed",
    "Design", "DesignAnalysis", "Disturbance", "DisturbanceResponse", "ElasticSupport",
    "FoldedBeamPlatform", "Harmonic", "HarmonicResponse", "Imbalance", "InputError",
    "ModalResult", "PlatformDesign", "RigidBody", "SecondOrderSystem", "Wheel",
    "analyze_design", "campbell", "check_criteria", "critical_speeds", "disturbance_response",
    "effective_stiffness", "equivalent_support", "g_cm", "g_cm2", "harmonic_response", "hz",
    "imbalance_force", "imbalance_phasor", "imbalance_response", "load_design", "modal",
    "modal_reduction", "reduced_model", "rpm", "save_design", "to_hz", "to_rpm",
    "wheel_on_platform", "zhou_li_2012", "zhou_li_2012_platform",
    "BroadbandPSD", "Spectra", "SpectrumSettings", "SpeedDistribution", "design_spectra",
    "Hexapod", "MountSet", "ModalStructure", "couple", "couple_many", "load_structure",
    "save_structure", "Comparison", "compare", "Identification", "read_test",
]
__all__ += ["RunUpResult", "SpeedProfile", "run_up"]

#: The module of each public name, imported on first use (PEP 562): ``import wheeliso``
#: (and so ``import wheeliso.cli``) costs no numpy, scipy or subpackage; the names
#: above under ``TYPE_CHECKING`` are the same (tests/unit/test_top_level_names.py).
_MODULES: dict[str, tuple[str, ...]] = {
    "wheeliso.analysis.campbell": ("CampbellResult", "campbell"),
    "wheeliso.analysis.critical": ("CriticalSpeed", "critical_speeds"),
    "wheeliso.analysis.modal": ("ModalResult", "modal"),
    "wheeliso.analysis.response": ("DisturbanceResponse", "HarmonicResponse",
                                   "disturbance_response", "harmonic_response",
                                   "imbalance_response"),
    "wheeliso.analysis.run_up": ("RunUpResult", "run_up"),
    "wheeliso.analysis.spectra": ("Spectra", "design_spectra"),
    "wheeliso.analysis.spectrum_settings": ("SpectrumSettings", "SpeedDistribution"),
    "wheeliso.design.criteria": ("Criterion", "check_criteria"),
    "wheeliso.design.settings": ("AnalysisSettings",),
    "wheeliso.disturbance": ("BroadbandPSD", "Disturbance", "Harmonic", "Imbalance",
                             "SpeedProfile", "imbalance_force", "imbalance_phasor"),
    "wheeliso.fe": ("FoldedBeamPlatform", "effective_stiffness", "wheel_on_platform"),
    "wheeliso.fe.hexapod": ("Hexapod",),
    "wheeliso.fe.mounts": ("MountSet",),
    "wheeliso.io.designfile.config": ("load_design",),
    "wheeliso.io.designfile.writer": ("save_design",),
    "wheeliso.models.modal_basis": ("modal_reduction",),
    "wheeliso.models.six_dof": ("reduced_model",),
    "wheeliso.models.support": ("ElasticSupport",),
    "wheeliso.models.system": ("SecondOrderSystem",),
    "wheeliso.papers.zhou_li_2012": ("zhou_li_2012", "zhou_li_2012_platform"),
    "wheeliso.pipeline": ("DesignAnalysis", "analyze_design", "equivalent_support"),
    "wheeliso.pipeline.compare": ("Comparison", "compare"),
    "wheeliso.spec": ("CriteriaSettings", "Design", "PlatformDesign"),
    "wheeliso.structure.coupling": ("couple", "couple_many"),
    "wheeliso.structure.modal_file": ("load_structure", "save_structure"),
    "wheeliso.structure.modal_model": ("ModalStructure",),
    "wheeliso.units": ("g_cm", "g_cm2", "hz", "rpm", "to_hz", "to_rpm"),
    "wheeliso.wheel": ("Bearing", "RigidBody", "Wheel"),
    "wheeliso.identify": ("Identification", "read_test"),
}
_LAZY, __getattr__, __dir__ = lazy_exports(__name__, _MODULES, globals(), __all__)
