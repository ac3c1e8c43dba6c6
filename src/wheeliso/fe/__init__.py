"""Finite element models of isolators (3-D Euler-Bernoulli frames and discrete elements).

Any :class:`~wheeliso.fe.isolator.Isolator` (the folded-beam template, a general
platform, a platform read from its mesh, or your own) meshes itself. Pipeline: material
and section -> element kinds (beam, bushing, strut: :mod:`wheeliso.fe.elements`) -> mesh
(``Isolator.mesh``) ->
assembly and constraints -> effective stiffness at A (Eq. 6) or the wheel-on-platform
:class:`~wheeliso.models.system.SecondOrderSystem` -> nodal mode shapes for drawing.
"""

from typing import TYPE_CHECKING

from wheeliso._lazy import lazy_exports

if TYPE_CHECKING:  # the names for type checkers; at run time __getattr__ imports them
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


#: The module of each public name, imported on first use (PEP 562): importing
#: ``wheeliso.fe`` (or one of its modules) imports none of the others.
_MODULES: dict[str, tuple[str, ...]] = {
    "wheeliso.fe.beam": ("ElementProperties",),
    "wheeliso.fe.elements": ("ELEMENT_KINDS", "Bushing", "Strut"),
    "wheeliso.fe.fold": ("Beam", "Fold", "GeneralPlatform", "Segment"),
    "wheeliso.fe.folded_beam": ("LAYOUTS", "FoldedBeamPlatform", "Layout"),
    "wheeliso.fe.isolator": ("Isolator", "Strips"),
    "wheeliso.fe.material": ("MATERIALS", "STEEL", "Material"),
    "wheeliso.fe.mesh": ("FrameMesh",),
    "wheeliso.fe.model": ("INPUTS", "WheelLike", "wheel_on_platform"),
    "wheeliso.fe.modes": ("NodalModes", "nodal_mode_shapes"),
    "wheeliso.fe.section": ("RectangularSection",),
    "wheeliso.fe.stiffness": ("KS_LABELS", "EffectiveStiffness", "effective_stiffness"),
}
_LAZY, __getattr__, __dir__ = lazy_exports(__name__, _MODULES, globals(), __all__)
