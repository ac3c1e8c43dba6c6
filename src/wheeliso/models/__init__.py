"""Models that produce the spine :class:`SecondOrderSystem`."""

from wheeliso.models.reduced import OUTPUT_NAMES, reduced_model
from wheeliso.models.support import ElasticSupport
from wheeliso.models.system import ROTOR_DOF_NAMES, SecondOrderSystem

__all__ = ["ElasticSupport", "OUTPUT_NAMES", "ROTOR_DOF_NAMES", "SecondOrderSystem",
           "reduced_model"]
