"""``wheeliso export DESIGN --mat FILE --speed RPM``: state-space models at one speed.

With ``--speed`` the ``.mat`` file holds first-order models at that spin speed instead of
the second-order matrices of :mod:`wheeliso.io.exports.mat` (without ``--speed`` the file is
unchanged). Variables (SI; names and units of every signal beside them):

=================================  ======================================================
``A``, ``B``, ``C``, ``D``         the closed loop of the design's control law (a
                                   ``[control]`` design: on the control Ritz basis) or
                                   the passive model (without: the design's model)
``states``, ``inputs``,            names of ``X``, ``u``, ``y`` (cell arrays of char)
``outputs``
``input_units``, ``output_units``  ``N``, ``N m``, ``V``
``A_open`` .. ``D_open``           (``[control]`` only) the open-loop plant: inputs
                                   ``Fx..Tz`` and ``Va_<loop>``, outputs ``Fx_out..`` and
                                   ``Vs_<loop>``
``states_open``, ``inputs_open``,  its names and units
``outputs_open``, ...
``speed_rpm``, ``speed_rad_s``     the spin speed
``law``, ``model``                 ``law.describe()`` and the reduced model's name
``equations``                      ``X' = A X + B u, y = C X + D u``
``wheeliso``                       the version
=================================  ======================================================

This module only formats: the models come from :mod:`wheeliso.control.study.plant_export`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso._version import __version__
from wheeliso.control.study.plant_export import signal_unit
from wheeliso.io.exports.mat import _cells
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    import control

    from wheeliso.control.study.plant_export import PlantExport

__all__ = ["STATE_EQUATIONS", "state_space_variables", "plant_mat_variables", "write_plant_mat"]

STATE_EQUATIONS = "X' = A X + B u;  y = C X + D u"


def state_space_variables(ss: control.StateSpace, suffix: str = "") -> dict[str, Any]:
    """``A, B, C, D`` and the signal names and units of ``ss`` (names end with ``suffix``)."""
    ins, outs = list(ss.input_labels), list(ss.output_labels)
    return {
        f"A{suffix}": np.asarray(ss.A), f"B{suffix}": np.asarray(ss.B),
        f"C{suffix}": np.asarray(ss.C), f"D{suffix}": np.asarray(ss.D),
        f"states{suffix}": _cells(list(ss.state_labels)),
        f"inputs{suffix}": _cells(ins), f"outputs{suffix}": _cells(outs),
        f"input_units{suffix}": _cells([signal_unit(s) for s in ins]),
        f"output_units{suffix}": _cells([signal_unit(s) for s in outs]),
    }


def plant_mat_variables(export: PlantExport) -> dict[str, Any]:
    """The variables of the ``.mat`` file (table in the module docstring)."""
    return {
        **state_space_variables(export.closed_loop),
        **({} if export.open_loop is None
           else state_space_variables(export.open_loop, "_open")),
        "speed_rpm": float(f"{float(to_rpm(export.speed)):.15g}"),
        "speed_rad_s": float(export.speed),
        "law": export.law, "model": export.model,
        "equations": STATE_EQUATIONS, "wheeliso": __version__,
    }


def write_plant_mat(variables: dict[str, Any], path: Path) -> None:
    """Write the variables as a MATLAB 5 ``.mat`` file (MATLAB, Octave, scipy)."""
    from scipy.io import savemat

    savemat(str(path), variables, do_compression=True, oned_as="column")
