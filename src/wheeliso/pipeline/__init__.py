"""The main job: from a design to every result the reports need.

``analyze_design`` builds the model, sweeps the Campbell diagram with and without
gyroscopic coupling, finds the critical speeds and marks those each of the design's
disturbances excites, sweeps the steady response to each disturbance (by default the
static, dynamic and combined imbalance) and checks the design criteria; for a design
that names a reproduced paper (``reference``) it runs the paper's studies and its
comparison. Every number the report prints is computed here: :mod:`wheeliso.io` only
formats and writes, :mod:`wheeliso.plot` only draws. A platform design's equivalent
support is derived here, once. A platform design with ``[control]`` is analysed as
specified: on the platform with its piezo layers (open loop), the bare platform beside it
as a comparison (:class:`BarePlatform`).

The package: :mod:`~wheeliso.pipeline.run` runs a design (:func:`analyze_design`) or
any one system;
:mod:`~wheeliso.pipeline.platform` holds the stages of a platform given by its geometry
(FE model, modal basis, the reduced model beside it, the control studies),
:mod:`~wheeliso.pipeline.results` the result types and :mod:`~wheeliso.pipeline.stages`
the sweep speeds, the model and the progress reporting. Everything public is imported here.
"""

from wheeliso.disturbance import IMBALANCE_CASES
from wheeliso.pipeline.platform import (
    BASIS_CANDIDATES,
    BASIS_COMPARE,
    ChosenBasis,
    basis_size,
    choose_basis,
    design_plant_export,
)
from wheeliso.pipeline.results import BarePlatform, DesignAnalysis, PlatformAnalysis
from wheeliso.pipeline.run import analyze_design, critical_orders
from wheeliso.pipeline.stages import (
    BASIS_UNITS,
    CONTROL_STAGES,
    CONTROL_UNITS,
    FE_BUILD_UNITS,
    Progress,
    design_model,
    run_size,
    speed_grid,
)

__all__ = ["BarePlatform", "DesignAnalysis", "PlatformAnalysis", "Progress", "analyze_design",
           "design_model", "speed_grid", "run_size", "IMBALANCE_CASES", "basis_size",
           "ChosenBasis", "choose_basis",
           "design_plant_export", "BASIS_CANDIDATES", "BASIS_COMPARE", "BASIS_UNITS",
           "CONTROL_STAGES", "CONTROL_UNITS", "FE_BUILD_UNITS", "critical_orders"]
