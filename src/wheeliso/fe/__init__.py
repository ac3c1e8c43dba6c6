"""Finite element models of isolators (3-D Euler-Bernoulli frames and discrete elements).

Any :class:`~wheeliso.fe.isolator.Isolator` (the folded-beam template, a general
platform, a platform read from its mesh, or your own) meshes itself. Pipeline: material
and section -> element kinds (beam, bushing, strut: :mod:`wheeliso.fe.elements`) -> mesh
(``Isolator.mesh``) ->
assembly and constraints -> effective stiffness at A (Eq. 6) or the wheel-on-platform
:class:`~wheeliso.models.system.SecondOrderSystem` -> nodal mode shapes for drawing.
"""

from wheeliso.fe.beam import ElementProperties
from wheeliso.fe.elements import ELEMENT_KINDS, Bushing, Strut
from wheeliso.fe.fold import Beam, Fold, GeneralPlatform, Segment
from wheeliso.fe.folded_beam import LAYOUTS, FoldedBeamPlatform, Layout
from wheeliso.fe.isolator import Isolator, Strips
from wheeliso.fe.material import MATERIALS, STEEL, Material
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.model import INPUTS, WheelLike, wheel_on_platform
from wheeliso.fe.modes import NodalModes, nodal_mode_shapes
from wheeliso.fe.section import RectangularSection
from wheeliso.fe.stiffness import KS_LABELS, EffectiveStiffness, effective_stiffness

__all__ = [
    "Isolator",
    "Strips",
    "Material",
    "STEEL",
    "MATERIALS",
    "RectangularSection",
    "ElementProperties",
    "FrameMesh",
    "Bushing",
    "Strut",
    "ELEMENT_KINDS",
    "FoldedBeamPlatform",
    "Layout",
    "LAYOUTS",
    "Segment",
    "Fold",
    "Beam",
    "GeneralPlatform",
    "EffectiveStiffness",
    "effective_stiffness",
    "KS_LABELS",
    "WheelLike",
    "wheel_on_platform",
    "INPUTS",
    "NodalModes",
    "nodal_mode_shapes",
]
