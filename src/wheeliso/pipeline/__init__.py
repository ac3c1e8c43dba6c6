"""The main job: from a design to every result the reports need.

``analyze_design`` builds the model, sweeps the Campbell diagram with and without
gyroscopic coupling, finds the critical speeds and marks those each of the design's
disturbances excites, sweeps the steady response to each disturbance (by default the
static, dynamic and combined imbalance) and checks the design criteria; for a design
that names a reproduced paper (``reference``) it runs the paper's studies and its
comparison. Every number the report prints is computed here: :mod:`wheeliso.io` only
formats and writes, :mod:`wheeliso.plot` only draws. A platform design's equivalent
support is derived here, once (:func:`equivalent_support`), and the reduced model on it
analysed beside the FE model (:class:`ReducedBeside`). A platform design with
``[control]`` is analysed as
specified: on the platform with its piezo layers (open loop), the bare platform beside it
as a comparison (:class:`BarePlatform`).

The package: :mod:`~wheeliso.pipeline.run` runs a design (:func:`analyze_design`) or
any one system, calling every stage in one place; the stages are plain functions with
typed inputs and outputs: :mod:`~wheeliso.pipeline.stages` (sweep speeds, model, critical
speeds, the analysis of one system, the equivalent support and the reduced model beside
an FE platform, beam mass, progress) and :mod:`~wheeliso.pipeline.platform` (the FE
platform's own: FE model, modal basis, mode shapes, the control studies);
:mod:`~wheeliso.pipeline.results` holds the result types. Batch evaluation
(:mod:`wheeliso.study.evaluate`) calls the same stages. Everything public is exported
here, each name imported on first use (a reduced design never imports the FE stages).
"""

from typing import TYPE_CHECKING

from wheeliso._lazy import lazy_exports

if TYPE_CHECKING:  # the names for type checkers; at run time __getattr__ imports them
    from wheeliso.disturbance import IMBALANCE_CASES
    from wheeliso.pipeline.platform import (
        BASIS_CANDIDATES,
        BASIS_COMPARE,
        ChosenBasis,
        basis_size,
        choose_basis,
        design_plant_export,
    )
    from wheeliso.pipeline.results import (
        BarePlatform,
        DesignAnalysis,
        PlatformAnalysis,
        ReducedBeside,
        SystemAnalysis,
    )
    from wheeliso.pipeline.run import analyze_design
    from wheeliso.pipeline.stages import (
        BASIS_UNITS,
        CONTROL_STAGES,
        CONTROL_UNITS,
        FE_BUILD_UNITS,
        Progress,
        analyze_system,
        basis_check_speeds,
        beam_mass,
        critical_orders,
        critical_stage,
        design_model,
        equivalent_support,
        imbalance_critical_batch,
        run_size,
        speed_grid,
    )

__all__ = ["BarePlatform", "DesignAnalysis", "PlatformAnalysis", "Progress", "ReducedBeside",
           "SystemAnalysis", "analyze_design", "analyze_system", "basis_check_speeds",
           "beam_mass", "critical_stage", "equivalent_support", "imbalance_critical_batch",
           "design_model", "speed_grid", "run_size", "IMBALANCE_CASES", "basis_size",
           "ChosenBasis", "choose_basis",
           "design_plant_export", "BASIS_CANDIDATES", "BASIS_COMPARE", "BASIS_UNITS",
           "CONTROL_STAGES", "CONTROL_UNITS", "FE_BUILD_UNITS", "critical_orders"]


#: The module of each public name, imported on first use (PEP 562): importing
#: ``wheeliso.pipeline`` (or one of its modules) imports none of the others.
_MODULES: dict[str, tuple[str, ...]] = {
    "wheeliso.disturbance": ("IMBALANCE_CASES",),
    "wheeliso.pipeline.platform": ("BASIS_CANDIDATES", "BASIS_COMPARE", "ChosenBasis",
                                   "basis_size", "choose_basis", "design_plant_export"),
    "wheeliso.pipeline.results": ("BarePlatform", "DesignAnalysis", "PlatformAnalysis",
                                  "ReducedBeside", "SystemAnalysis"),
    "wheeliso.pipeline.run": ("analyze_design",),
    "wheeliso.pipeline.stages": ("BASIS_UNITS", "CONTROL_STAGES", "CONTROL_UNITS",
                                 "FE_BUILD_UNITS", "Progress", "analyze_system",
                                 "basis_check_speeds", "beam_mass", "critical_orders",
                                 "critical_stage", "design_model", "equivalent_support",
                                 "imbalance_critical_batch", "run_size", "speed_grid"),
}
_LAZY, __getattr__, __dir__ = lazy_exports(__name__, _MODULES, globals(), __all__)
