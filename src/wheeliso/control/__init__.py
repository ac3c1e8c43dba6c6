"""Active control of the platform (Zhou & Li 2012, section 4).

Piezo materials and the piezo-laminated beam element (Eqs. 9-23), velocity feedback of
collocated sensor/actuator pairs on a :class:`~wheeliso.models.system.SecondOrderSystem`
as the first :class:`ControlLaw` (``closed_loop(system, loops, law, speed=...)``) with a
named ``python-control`` state space (Eqs. 24-29), controllability of the first
modes (Eqs. 30-33) and exact LTI time responses.

Four sub-packages by concept, their imports pointing one way (an import-linter contract):
:mod:`~wheeliso.control.limits` (actuator limits, placement) over
:mod:`~wheeliso.control.study` (the active-control study) over
:mod:`~wheeliso.control.laws` (the control laws, the closed loop) over
:mod:`~wheeliso.control.piezo` (the laminate, its elements and loops).

The names below are re-exported lazily (:func:`wheeliso._lazy.lazy_exports`): importing
one module of a sub-package imports neither the others nor this list's (issue 28).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from wheeliso._lazy import lazy_exports

if TYPE_CHECKING:  # the names for type checkers; at run time __getattr__ imports them
    from wheeliso.control.laws.closed_loop import (
        ModalDamping,
        StabilityResult,
        check_stability,
        closed_loop,
        closed_loop_state_space,
        damping_ratios,
    )
    from wheeliso.control.laws.h2 import H2Design
    from wheeliso.control.laws.law import (
        ClosedLoop,
        ControlLaw,
        LoopPlant,
        VelocityFeedback,
        plant_state_space,
    )
    from wheeliso.control.laws.lqg import LQGDesign
    from wheeliso.control.laws.output_feedback import OutputFeedback
    from wheeliso.control.laws.ppf import PPFDesign
    from wheeliso.control.laws.time_response import (
        TimeResponse,
        discretise,
        harmonic_steady_state,
        input_array,
        lti_response,
    )
    from wheeliso.control.piezo.beam import (
        ELEMENT_DOFS,
        InPlaneMatrices,
        PiezoBeamElement,
        embed_in_frame,
        frame_dofs,
        in_plane_matrices,
    )
    from wheeliso.control.piezo.layers import VERTICAL_SEGMENTS, PiezoPlatform, piezo_platform
    from wheeliso.control.piezo.loops import (
        FeedbackLoops,
        gain_matrix,
        loop_from_element,
        with_rayleigh_damping,
    )
    from wheeliso.control.piezo.materials import (
        DEFAULT_MATERIAL,
        PVDF,
        PZT_5A,
        PZT_5H,
        ZHOU_LI_2012,
        PiezoMaterial,
        get_material,
    )
    from wheeliso.control.piezo.section import (
        LaminatedSection,
        PiezoLayer,
        bimorph_section,
        intelligent_section,
    )
    from wheeliso.control.study.compare import (
        LawComparison,
        LawDesign,
        LawResult,
        VelocityDesign,
        compare_laws,
        peak_actuator_voltage,
    )
    from wheeliso.control.study.controllability import (
        ControllabilityReport,
        ModalModel,
        ModeControllability,
        controllability,
        controllability_rank,
        modal_model,
    )
    from wheeliso.control.study.results import (
        ActiveControlResult,
        ControlledResponse,
        DampingRow,
        GainStudy,
        SteadyAmplitudes,
    )
    from wheeliso.control.study.run import active_control_study, control_basis, project_loops
    from wheeliso.control.study.settings import ActiveControlSettings

__all__ = [
    "ActiveControlResult", "ActiveControlSettings", "active_control_study", "control_basis",
    "project_loops", "ControlledResponse", "DampingRow", "GainStudy", "SteadyAmplitudes",
    # control laws
    "ClosedLoop", "ControlLaw", "LoopPlant", "VelocityFeedback", "plant_state_space",
    "OutputFeedback", "PPFDesign", "LQGDesign", "H2Design", "VelocityDesign", "LawDesign",
    "LawComparison", "LawResult", "compare_laws", "peak_actuator_voltage",
    # materials
    "DEFAULT_MATERIAL", "PVDF", "PZT_5A", "PZT_5H", "ZHOU_LI_2012", "PiezoMaterial",
    "get_material",
    # element
    "ELEMENT_DOFS", "InPlaneMatrices", "LaminatedSection", "PiezoBeamElement", "PiezoLayer",
    "bimorph_section", "embed_in_frame", "frame_dofs", "in_plane_matrices",
    "intelligent_section",
    # closed loop
    "FeedbackLoops", "ModalDamping", "StabilityResult", "check_stability", "closed_loop",
    "closed_loop_state_space", "damping_ratios", "gain_matrix", "loop_from_element",
    "with_rayleigh_damping",
    # controllability
    "ControllabilityReport", "ModalModel", "ModeControllability", "controllability",
    "controllability_rank", "modal_model",
    # platform
    "VERTICAL_SEGMENTS", "PiezoPlatform", "piezo_platform",
    # time response
    "TimeResponse", "discretise", "harmonic_steady_state", "input_array", "lti_response",
]

#: The module of each public name, imported on first use (PEP 562): importing
#: ``wheeliso.control`` (or one of its modules) imports none of the others.
_MODULES: dict[str, tuple[str, ...]] = {
    "wheeliso.control.laws.closed_loop": ("ModalDamping", "StabilityResult",
                                          "check_stability", "closed_loop",
                                          "closed_loop_state_space", "damping_ratios"),
    "wheeliso.control.laws.h2": ("H2Design",),
    "wheeliso.control.laws.law": ("ClosedLoop", "ControlLaw", "LoopPlant",
                                  "VelocityFeedback", "plant_state_space"),
    "wheeliso.control.laws.lqg": ("LQGDesign",),
    "wheeliso.control.laws.output_feedback": ("OutputFeedback",),
    "wheeliso.control.laws.ppf": ("PPFDesign",),
    "wheeliso.control.laws.time_response": ("TimeResponse", "discretise",
                                            "harmonic_steady_state", "input_array",
                                            "lti_response"),
    "wheeliso.control.piezo.beam": ("ELEMENT_DOFS", "InPlaneMatrices", "PiezoBeamElement",
                                    "embed_in_frame", "frame_dofs", "in_plane_matrices"),
    "wheeliso.control.piezo.layers": ("VERTICAL_SEGMENTS", "PiezoPlatform", "piezo_platform"),
    "wheeliso.control.piezo.loops": ("FeedbackLoops", "gain_matrix", "loop_from_element",
                                     "with_rayleigh_damping"),
    "wheeliso.control.piezo.materials": ("DEFAULT_MATERIAL", "PVDF", "PZT_5A", "PZT_5H",
                                         "ZHOU_LI_2012", "PiezoMaterial", "get_material"),
    "wheeliso.control.piezo.section": ("LaminatedSection", "PiezoLayer", "bimorph_section",
                                       "intelligent_section"),
    "wheeliso.control.study.compare": ("LawComparison", "LawDesign", "LawResult",
                                       "VelocityDesign", "compare_laws",
                                       "peak_actuator_voltage"),
    "wheeliso.control.study.controllability": ("ControllabilityReport", "ModalModel",
                                               "ModeControllability", "controllability",
                                               "controllability_rank", "modal_model"),
    "wheeliso.control.study.results": ("ActiveControlResult", "ControlledResponse",
                                       "DampingRow", "GainStudy", "SteadyAmplitudes"),
    "wheeliso.control.study.run": ("active_control_study", "control_basis", "project_loops"),
    "wheeliso.control.study.settings": ("ActiveControlSettings",),
}
_LAZY, __getattr__, __dir__ = lazy_exports(__name__, _MODULES, globals(), __all__)
