"""Active control of the platform: piezo sensing/actuation, velocity feedback, state space,
controllability and exact LTI time responses (Zhou & Li 2012, section 4)."""

from __future__ import annotations

from wheeliso.control.materials import (
    DEFAULT_MATERIAL,
    PVDF,
    PZT_5A,
    PZT_5H,
    ZHOU_LI_2012,
    PiezoMaterial,
    get_material,
)
from wheeliso.control.piezo_beam import (
    LaminatedSection,
    PiezoBeamElement,
    PiezoLayer,
    bimorph_section,
    embed_in_frame,
    in_plane_matrices,
    intelligent_section,
)

__all__ = [
    "DEFAULT_MATERIAL",
    "PVDF",
    "PZT_5A",
    "PZT_5H",
    "ZHOU_LI_2012",
    "PiezoMaterial",
    "get_material",
    "LaminatedSection",
    "PiezoBeamElement",
    "PiezoLayer",
    "bimorph_section",
    "embed_in_frame",
    "in_plane_matrices",
    "intelligent_section",
]
