"""Plain words for the names of a system's coordinates, for reports and labels.

The spine names its coordinates tersely (:class:`~wheeliso.models.system.SecondOrderSystem`
``dofs``): the reduced model's ``x .. gamma`` of the wheel, a two-body wheel's flywheel
``x_f .. beta_f`` and the FE model's ``n<node>_<ux|uy|uz|rx|ry|rz>``, node 1 being the
plate centre that carries the wheel (:func:`wheeliso.fe.model.wheel_on_platform`). A
report names them in words: ``n1_rz`` is "plate centre, rotation about z".

The wheel's motions along and about its spin axis z have one name everywhere, the
paper's: :data:`AXIAL_TRANSLATION` and :data:`AXIAL_ROTATION`. They name the wheel's
coordinates ``z`` and ``gamma`` here, and the mode types ``axial_translation`` and
``axial_rotation`` (:data:`wheeliso.analysis.modal.MODE_TYPE_NAMES`) in reports, figures
and the API. A node of the FE platform keeps the global axes' words: its ``uz`` is along
the spin axis but not the wheel's, and "axial" would read as along its beam.
"""

from __future__ import annotations

import re

__all__ = ["AXIAL_ROTATION", "AXIAL_TRANSLATION", "dof_words"]

#: The wheel's translation along its spin axis z (the paper's word).
AXIAL_TRANSLATION = "axial translation"
#: The wheel's rotation about its spin axis z (the paper's word; the API's "torsional"
#: up to wheeliso 0.1.0).
AXIAL_ROTATION = "axial rotation"

_MOTION = {"x": "x translation", "y": "y translation", "z": f"{AXIAL_TRANSLATION} along z",
           "alpha": "tilt about x", "beta": "tilt about y",
           "gamma": f"{AXIAL_ROTATION} about z"}
_NODAL = {"ux": "x translation", "uy": "y translation", "uz": "z translation",
          "rx": "tilt about x", "ry": "tilt about y", "rz": "rotation about z"}
_FE = re.compile(r"n(\d+)_(ux|uy|uz|rx|ry|rz)")


def dof_words(name: str) -> str:
    """``name`` of a coordinate in plain words; a name of no known pattern unchanged."""
    if name in _MOTION:
        return f"wheel, {_MOTION[name]}"
    if name.endswith("_f") and name[:-2] in _MOTION:
        return f"flywheel on its bearing, {_MOTION[name[:-2]]}"
    m = _FE.fullmatch(name)
    if m is None:
        return name
    node, motion = int(m.group(1)), _NODAL[m.group(2)]
    return f"plate centre, {motion}" if node == 1 else f"node {node}, {motion}"
