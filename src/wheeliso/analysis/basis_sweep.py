"""The reduced model's sweep of the basis check, kept for what follows it.

The response check (:mod:`wheeliso.analysis.basis_check`) sweeps the reduced model under
every harmonic of every disturbance over the whole grid to find the peaks it compares;
:class:`SweptResponses` keeps those output phasors with the system, the speeds and the
disturbances they are of, so that a later stage on the same reduced model (the batch's
peaks metric, :func:`wheeliso.study.peak_metric.peak_values`) reads them instead of solving
the same systems again, and the pipeline's responses on the chosen basis
(:func:`swept_response`: :func:`wheeliso.pipeline.analyze_design` solves only the critical
speeds off the grid). The equations are those of
:func:`~wheeliso.analysis.response_solve.harmonic_solve` with the same operations (the
same dynamic-stiffness stack and output products,
:func:`~wheeliso.analysis.response_solve.dense_solves`), one LU per speed for every load.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.response import DisturbanceResponse, HarmonicResponse, disturbance_response
from wheeliso.analysis.response_solve import _forcing, dense_solves, harmonic_solve
from wheeliso.disturbance import Disturbance, Harmonic
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

__all__ = ["SweptResponses", "swept_response", "sweep"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, eq=False)
class SweptResponses:
    """The output phasors of ``system`` swept at ``speeds`` [rad/s] under each harmonic
    order of each of ``disturbances``: ``items`` holds (index into ``disturbances``,
    order ``|h|``, input phasors (N, m), output phasors (N, p)), as
    :func:`~wheeliso.analysis.response.disturbance_response` gives them; ``dofs``: the dof
    phasors (N, n) of each item, where kept (empty otherwise)."""

    system: SecondOrderSystem
    speeds: FloatArray
    disturbances: tuple[Disturbance, ...]
    items: tuple[tuple[int, float, ComplexArray, ComplexArray], ...]
    dofs: tuple[ComplexArray, ...] = ()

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
        # the dof phasors are left out: what is kept is read for its outputs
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
    out: list[tuple[int, float, ComplexArray, ComplexArray, ComplexArray]] = []
    if reduced.is_sparse:
        out = [(i, k, F, *harmonic_solve(reduced, speeds, k * speeds, F, None))
               for i, k, F in items]
    else:
        for order in sorted({k for _, k, _ in items}):
            same = [(i, F) for i, k, F in items if k == order]
            xy = dense_solves(reduced, speeds, order * speeds, [F for _, F in same])
            out += [(i, order, F, X, Y) for (i, F), (X, Y) in zip(same, xy, strict=True)]
    return SweptResponses(reduced, speeds, tuple(disturbances),
                          tuple((i, k, F, Y) for i, k, F, _, Y in out),
                          tuple(X for *_, X, _ in out))


def swept_response(swept: SweptResponses | None, system: SecondOrderSystem, wheel: Wheel,
                   disturbance: Disturbance, speeds: FloatArray) -> DisturbanceResponse:
    """:func:`~wheeliso.analysis.response.disturbance_response` of ``system`` to
    ``disturbance`` at ``speeds`` [rad/s] (increasing), its rows at the speeds of
    ``swept``'s grid read from ``swept`` (inputs, dofs and outputs: the same solves), the
    other speeds solved; all of them solved where ``swept`` is not of ``system`` (the same
    object) and ``disturbance`` (the same object) over an increasing grid with its dof
    phasors, or is of a system whose responses :func:`sweep` solves otherwise than
    :func:`~wheeliso.analysis.response_solve.harmonic_solve` (a modal block)."""
    got = _read(swept, system, wheel, disturbance, speeds)
    return disturbance_response(system, wheel, disturbance, speeds) if got is None else got


def _read(swept: SweptResponses | None, system: SecondOrderSystem, wheel: Wheel,
          disturbance: Disturbance, speeds: FloatArray) -> DisturbanceResponse | None:
    if swept is None or swept.system is not system or system.modal_block is not None:
        return None
    i = next((i for i, d in enumerate(swept.disturbances) if d is disturbance), None)
    grid = swept.speeds
    if i is None or len(swept.dofs) != len(swept.items) or (
            grid.size > 1 and not np.all(np.diff(grid) > 0)):
        return None
    got = sorted(((k, F, X, Y) for (j, k, F, Y), X in zip(swept.items, swept.dofs, strict=True)
                  if j == i), key=lambda t: t[0])
    w = np.atleast_1d(np.asarray(speeds, dtype=float))
    at = np.minimum(np.searchsorted(grid, w), grid.size - 1)
    hit = grid[at] == w
    rest = None if hit.all() else _solved(system, wheel, disturbance, w[~hit])
    orders = tuple(k for k, *_ in got)
    if not got or (rest is not None and rest.orders != orders):
        return None
    harmonics = []
    for n, (k, F, X, Y) in enumerate(got):
        Fi, Xi, Yi = F[at], X[at], Y[at]
        if rest is not None:
            h = rest.harmonics[n]
            Fi[~hit], Xi[~hit], Yi[~hit] = h.inputs, h.dofs, h.outputs
        harmonics.append(HarmonicResponse(
            speeds=w, frequencies=float(k) * w, inputs=Fi, dofs=Xi, outputs=Yi,
            input_names=system.inputs, output_names=system.outputs))
    return DisturbanceResponse(name=disturbance.name, description=disturbance.description,
                               speeds=w, orders=orders, harmonics=tuple(harmonics),
                               input_names=system.inputs, output_names=system.outputs)



def _solved(system: SecondOrderSystem, wheel: Wheel, disturbance: Disturbance,
            speeds: FloatArray) -> DisturbanceResponse:
    """:func:`~wheeliso.analysis.response.disturbance_response` at ``speeds`` as a batch
    of at least two speeds: one speed alone would take BLAS's matrix-vector products
    (the dynamic stiffness, the loads, the outputs), whose rounding differs from the
    matrix-matrix products a batch of the grid takes; a lone speed is solved twice and
    read once."""
    if speeds.size != 1:
        return disturbance_response(system, wheel, disturbance, speeds)
    two = disturbance_response(system, wheel, disturbance, np.repeat(speeds, 2))
    return replace(two, speeds=speeds, harmonics=tuple(
        replace(h, speeds=h.speeds[:1], frequencies=h.frequencies[:1], inputs=h.inputs[:1],
                dofs=h.dofs[:1], outputs=h.outputs[:1]) for h in two.harmonics))
