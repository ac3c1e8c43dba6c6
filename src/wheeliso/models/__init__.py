"""Models that produce the spine :class:`SecondOrderSystem`."""

from typing import TYPE_CHECKING

from wheeliso._lazy import lazy_exports

if TYPE_CHECKING:  # the names for type checkers; at run time __getattr__ imports them
    from wheeliso.models.fe_data import FEData, MeshData, PlatformGeometry
    from wheeliso.models.modal_basis import modal_convergence, modal_reduction, select_basis
    from wheeliso.models.outputs import (
        OUTPUT_NAMES,
        TRANSMITTED_OUTPUTS,
        OutputChannel,
        output_channel,
        output_unit,
    )
    from wheeliso.models.six_dof import reduced_model
    from wheeliso.models.support import ElasticSupport
    from wheeliso.models.system import ROTOR_DOF_NAMES, ModalBasis, SecondOrderSystem

#: ``OUTPUT_NAMES``: the names of :data:`TRANSMITTED_OUTPUTS`, in order (derived from the
#: table in :mod:`wheeliso.models.outputs`, not a list of its own).
__all__ = ["ElasticSupport", "FEData", "MeshData", "ModalBasis", "OUTPUT_NAMES",
           "OutputChannel", "PlatformGeometry", "ROTOR_DOF_NAMES", "SecondOrderSystem",
           "TRANSMITTED_OUTPUTS", "modal_convergence", "modal_reduction", "output_channel",
           "output_unit", "reduced_model", "select_basis"]


#: The module of each public name, imported on first use (PEP 562): importing
#: ``wheeliso.models`` (or one of its modules) imports none of the others.
_MODULES: dict[str, tuple[str, ...]] = {
    "wheeliso.models.fe_data": ("FEData", "MeshData", "PlatformGeometry"),
    "wheeliso.models.modal_basis": ("modal_convergence", "modal_reduction", "select_basis"),
    "wheeliso.models.outputs": ("OUTPUT_NAMES", "TRANSMITTED_OUTPUTS", "OutputChannel",
                                "output_channel", "output_unit"),
    "wheeliso.models.six_dof": ("reduced_model",),
    "wheeliso.models.support": ("ElasticSupport",),
    "wheeliso.models.system": ("ROTOR_DOF_NAMES", "ModalBasis", "SecondOrderSystem"),
}
_LAZY, __getattr__, __dir__ = lazy_exports(__name__, _MODULES, globals(), __all__)
