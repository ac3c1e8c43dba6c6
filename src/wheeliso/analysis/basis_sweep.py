"""The reduced model's sweep of the basis check, kept for what follows it.

The response check (:mod:`wheeliso.analysis.basis_check`) sweeps the reduced model under
every harmonic of every disturbance over the whole grid to find the peaks it compares;
:class:`SweptResponses` keeps those output phasors with the system, the speeds and the
disturbances they are of, so that a later stage on the same reduced model (the batch's
peaks metric, :func:`wheeliso.study.peak_metric.peak_values`) reads them instead of solving
the same systems again. The equations are those of
:func:`~wheeliso.analysis.response_solve.harmonic_solve` with the same operations (the
same dynamic-stiffness stack and output products,
:func:`~wheeliso.analysis.response_solve.dense_outputs`), one LU per speed for every load.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.response_solve import _forcing, dense_outputs, harmonic_solve
from wheeliso.disturbance import Disturbance, Harmonic
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

__all__ = ["SweptResponses"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, eq=False)
class SweptResponses:
    """The output phasors of ``system`` swept at ``speeds`` [rad/s] under each harmonic
    order of each of ``disturbances``: ``items`` holds (index into ``disturbances``,
    order ``|h|``, input phasors (N, m), output phasors (N, p)), as
    :func:`~wheeliso.analysis.response.disturbance_response` gives them."""

    system: SecondOrderSystem
    speeds: FloatArray
    disturbances: tuple[Disturbance, ...]
    items: tuple[tuple[int, float, ComplexArray, ComplexArray], ...]

    def of(self, system: SecondOrderSystem, disturbance: Disturbance
           ) -> list[tuple[float, ComplexArray, ComplexArray]] | None:
        """(order, input, output phasors) of every harmonic order of ``disturbance`` on
        ``system`` (the same object), ascending, or None where this sweep has not them."""
        if system is not self.system:
            return None
        for i, d in enumerate(self.disturbances):
            if d == disturbance:
                return sorted(((k, F, Y) for j, k, F, Y in self.items if j == i),
                              key=lambda t: t[0])
        return None

    def only(self, disturbance: Disturbance) -> SweptResponses | None:
        """This sweep of ``disturbance`` alone (what a later stage keeps), or None where
        it has not that disturbance."""
        i = next((i for i, d in enumerate(self.disturbances) if d == disturbance), None)
        if i is None:
            return None
        return SweptResponses(self.system, self.speeds, (disturbance,),
                              tuple((0, k, F, Y) for j, k, F, Y in self.items if j == i))


def sweep(reduced: SecondOrderSystem, wheel: Wheel, disturbances: Sequence[Disturbance],
          speeds: FloatArray) -> SweptResponses:
    """Every harmonic of every disturbance on ``reduced`` at ``speeds`` (:class:`SweptResponses`);
    a dense system is solved once per order and speed for all of them."""
    items: list[tuple[int, float, ComplexArray]] = []
    for i, dist in enumerate(disturbances):
        groups: dict[float, list[Harmonic]] = {}
        for h in dist.harmonics(wheel, speeds):
            groups.setdefault(abs(h.order), []).append(h)
        items += [(i, k, _forcing(reduced, groups[k], speeds.size)) for k in sorted(groups)]
    out: list[tuple[int, float, ComplexArray, ComplexArray]] = []
    if reduced.is_sparse:
        out = [(i, k, F, harmonic_solve(reduced, speeds, k * speeds, F, None)[1])
               for i, k, F in items]
    else:
        for order in sorted({k for _, k, _ in items}):
            same = [(i, F) for i, k, F in items if k == order]
            ys = dense_outputs(reduced, speeds, order * speeds, [F for _, F in same])
            out += [(i, order, F, Y) for (i, F), Y in zip(same, ys, strict=True)]
    return SweptResponses(reduced, speeds, tuple(disturbances), tuple(out))

