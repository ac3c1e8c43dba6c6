"""Models that produce the spine :class:`SecondOrderSystem`."""

from wheeliso.models.reduced import OUTPUT_NAMES, reduced_model
from wheeliso.models.reduction import modal_convergence, modal_reduction, select_basis
from wheeliso.models.support import ElasticSupport
from wheeliso.models.system import ROTOR_DOF_NAMES, SecondOrderSystem

__all__ = ["ElasticSupport", "OUTPUT_NAMES", "ROTOR_DOF_NAMES", "SecondOrderSystem",
           "modal_convergence", "modal_reduction", "reduced_model", "select_basis"]
