"""Finite element model of the folded-beam platform (3-D Euler-Bernoulli frames)."""

from wheeliso.fe.beam import ElementProperties
from wheeliso.fe.material import STEEL, Material
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.platform import LAYOUTS, FoldedBeamPlatform, Layout
from wheeliso.fe.section import RectangularSection
from wheeliso.fe.stiffness import EffectiveStiffness, effective_stiffness

__all__ = [
    "Material",
    "STEEL",
    "RectangularSection",
    "ElementProperties",
    "FrameMesh",
    "FoldedBeamPlatform",
    "Layout",
    "LAYOUTS",
    "EffectiveStiffness",
    "effective_stiffness",
]
