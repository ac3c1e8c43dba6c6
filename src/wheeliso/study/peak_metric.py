"""The batch's ``peaks`` metric: the peak of each output at O over the working range.

:func:`peak_values` solves the combined imbalance's steady response of the design's model
on the grid's speeds inside the working range (and the critical speeds the imbalance
excites there), or, for an FE design, reads it from the basis check's sweep of the same
reduced model over the same grid (:class:`~wheeliso.analysis.basis_sweep.SweptResponses`:
the same systems, speeds and loads, solved by the same operations) and solves only the
critical speeds off the grid.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from wheeliso.analysis.basis_sweep import SweptResponses
from wheeliso.analysis.critical import CriticalSpeed, mark_excited
from wheeliso.analysis.response import (
    DisturbanceResponse,
    HarmonicResponse,
    disturbance_response,
)
from wheeliso.disturbance import Imbalance
from wheeliso.models.outputs import output_channel
from wheeliso.models.system import SecondOrderSystem
from wheeliso.spec import Design
from wheeliso.study.metrics import METRICS, RADIAL_RESULTANTS

__all__ = ["PEAK_LOAD", "RANGE_SLACK", "peak_values"]

#: Speeds within this of the working range's ends [rad/s] count as inside it (as the
#: summary's peak table does).
RANGE_SLACK = 1e-9

#: The load whose peaks the metric reports.
PEAK_LOAD = Imbalance("combined")


def peak_values(design: Design, sys: SecondOrderSystem, speeds: np.ndarray,
                crit: Sequence[CriticalSpeed], swept: SweptResponses | None = None
                ) -> dict[str, float]:
    """Peak of each output at O over the working range under the combined imbalance, on
    the pipeline's grid: the sweep plus the critical speeds the imbalance excites. Only
    the grid's speeds inside the working range are solved (each speed's steady response
    is its own solve, so the peaks are those of the whole grid's response); ``swept``:
    the basis check's sweep of ``sys`` over ``speeds``, whose rows are read where it has
    the combined imbalance (the same solves), only the critical speeds off the grid then
    solved."""
    dist = PEAK_LOAD
    excited = [c.speed for c in mark_excited(crit, (dist,), design.wheel) if c.excitations]
    grid = np.union1d(speeds, np.asarray(excited, dtype=float))
    lo, hi = design.wheel.abs_speed_range
    w = np.abs(grid)
    inside = grid[(w >= lo - RANGE_SLACK) & (w <= hi + RANGE_SLACK)]
    out: dict[str, float] = {}
    for column in METRICS["peaks"].columns:
        out[column] = math.nan
    if inside.size == 0:
        return out
    resp = _read_swept(design, sys, speeds, inside, swept, dist)
    if resp is None:
        resp = disturbance_response(sys, design.wheel, dist, inside)
    for name in sys.outputs:
        key = f"peak_{output_channel(name).key}"
        if key in out:
            out[key] = float(resp.amplitude(name).max())
    for label, xn, yn, unit in RADIAL_RESULTANTS:
        out[f"peak_{label}_{unit}"] = float(resp.resultant(xn, yn).max())
    return out


def _read_swept(design: Design, sys: SecondOrderSystem, speeds: np.ndarray,
                inside: np.ndarray, swept: SweptResponses | None, dist: Imbalance
                ) -> DisturbanceResponse | None:
    """The response to ``dist`` at ``inside`` (increasing speeds [rad/s]) from ``swept``
    (its rows at the speeds of ``speeds``, the other speeds solved), or None where
    ``swept`` is not of ``sys`` and ``dist`` over ``speeds`` (increasing)."""
    got = None if swept is None else swept.of(sys, dist)
    if not got or not np.array_equal(swept.speeds, speeds) or (  # type: ignore[union-attr]
            speeds.size > 1 and not np.all(np.diff(speeds) > 0)):
        return None
    at = np.minimum(np.searchsorted(speeds, inside), speeds.size - 1)
    hit = speeds[at] == inside
    rest = None if hit.all() else disturbance_response(sys, design.wheel, dist, inside[~hit])
    if rest is not None and rest.orders != tuple(k for k, _, _ in got):
        return None
    harmonics = []
    for i, (k, F, Y) in enumerate(got):
        Fi, Yi = F[at].copy(), Y[at].copy()
        if rest is not None:
            Fi[~hit], Yi[~hit] = rest.harmonics[i].inputs, rest.harmonics[i].outputs
        harmonics.append(HarmonicResponse(
            speeds=inside, frequencies=k * inside, inputs=Fi,
            dofs=np.zeros((inside.size, 0), dtype=complex), outputs=Yi,
            input_names=sys.inputs, output_names=sys.outputs))
    return DisturbanceResponse(name=dist.name, description=dist.description, speeds=inside,
                               orders=tuple(k for k, _, _ in got),
                               harmonics=tuple(harmonics), input_names=sys.inputs,
                               output_names=sys.outputs)
