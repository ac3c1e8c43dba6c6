"""Export a design's model for other tools: the spine's matrices as a MATLAB ``.mat`` file.

``wheeliso export DESIGN --mat model.mat`` writes the model the analysis starts from (the
reduced 6-DOF model of a ``[support]`` design, the full FE model of a ``[platform]``
design) as it is: no reduction, no state-space conversion, so a MATLAB user can form
either. Variables (SI units; the names of rows and columns beside them):

========================  ===========================================================
``M``, ``C``, ``K``       mass, damping, stiffness, ``n x n`` (sparse for a full FE model)
``G1``                    gyroscopic matrix per unit spin speed [kg m^2], ``n x n``
``B``                     input map, ``n x m``
``Cd``, ``Cv``, ``Ca``    output maps on ``q``, ``q'``, ``q''``, ``p x n``
``dofs``, ``dof_units``   names and units of ``q`` (cell arrays of char)
``inputs``,               names and units of ``u`` (forces [N] and torques [N m] at the
``input_units``           wheel CoM)
``outputs``,              names and units of ``y`` (force and moment at O)
``output_units``
``equations``             ``M q'' + (C + Omega G1) q' + K q = B u``,
                          ``y = Cd q + Cv q' + Ca q''``
``speed_range_rpm``       the wheel's working range
``name``, ``wheeliso``    the model's name and the wheeliso version
========================  ===========================================================

Writing the file solves nothing: it stores the matrices the model builder made.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso._version import __version__
from wheeliso.models.outputs import output_unit
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.models.system import SecondOrderSystem
    from wheeliso.wheel import Wheel

__all__ = ["EQUATIONS", "mat_variables", "write_mat"]

EQUATIONS = "M q'' + (C + Omega G1) q' + K q = B u;  y = Cd q + Cv q' + Ca q''"

_TRANSLATIONS = {"x", "y", "z", "ux", "uy", "uz"}
_ROTATIONS = {"alpha", "beta", "gamma", "rx", "ry", "rz", "thx", "thy", "thz"}


def dof_unit(name: str) -> str:
    """The unit of a coordinate from its name: ``m`` for translations (``x``, ``n7_uz``),
    ``rad`` for rotations (``beta``, ``n7_rx``), ``1`` otherwise (modal coordinates)."""
    parts = set(re.split(r"[_\W]+", name))
    if parts & _TRANSLATIONS:
        return "m"
    if parts & _ROTATIONS:
        return "rad"
    return "1"


def _cells(values: tuple[str, ...] | list[str]) -> np.ndarray:
    """A column cell array of char for ``savemat``."""
    out = np.empty((len(values), 1), dtype=object)
    for i, v in enumerate(values):
        out[i, 0] = str(v)
    return out


def mat_variables(system: SecondOrderSystem, wheel: Wheel) -> dict[str, Any]:
    """The variables of the ``.mat`` file of ``system`` (table in the module docstring)."""
    return {
        "M": system.M, "C": system.C, "K": system.K, "G1": system.G1, "B": system.B,
        "Cd": system.Cd, "Cv": system.Cv, "Ca": system.Ca,
        "dofs": _cells(system.dofs),
        "dof_units": _cells([dof_unit(d) for d in system.dofs]),
        "inputs": _cells(system.inputs),
        "input_units": _cells(["N" if i.startswith("F") else "N m" for i in system.inputs]),
        "outputs": _cells(system.outputs),
        "output_units": _cells([output_unit(o) for o in system.outputs]),
        "equations": EQUATIONS,
        # 15 digits drop the round-off of rpm -> rad/s -> rpm (6000.000000000001)
        "speed_range_rpm": np.array([float(f"{float(to_rpm(v)):.15g}")
                                     for v in wheel.speed_range]),
        "name": system.name,
        "wheeliso": __version__,
    }


def write_mat(system: SecondOrderSystem, wheel: Wheel, path: Path) -> None:
    """Write the ``.mat`` file (MATLAB 5 format, readable by MATLAB, Octave and scipy)."""
    from scipy.io import savemat

    savemat(str(path), mat_variables(system, wheel), do_compression=True, oned_as="column")
