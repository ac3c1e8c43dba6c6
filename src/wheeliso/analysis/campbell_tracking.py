"""Mode tracking of the Campbell diagram (:func:`wheeliso.analysis.campbell.campbell`).

Modes are followed from one speed to the next by eigenvector similarity (a kinetic-
energy-weighted modal assurance criterion solved as an assignment problem), not by sorting
frequencies, so branches keep their identity where their curves cross (:func:`track`).
Where a match between neighbouring speeds is unclear (MAC below :data:`MAC_CLEAR`), or a
wide step (over :data:`RESOLUTION` of the span) has two modes change order, the modes are
followed over that step bisected (:func:`finer_path`, :func:`path_matches`), as a fine grid
would follow them; :mod:`wheeliso.analysis.critical_refine` refines critical speeds on the
same path. A realisation's modes between grid speeds are its physical modes continued from
the nearest speed solved (:func:`wheeliso.analysis.nonlinear_modes.physical_rows`), and
its weighted rows are at unit norm (its physical shapes' kinetic energy is under one).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.modal import RowSolver
from wheeliso.analysis.mode_filters import degenerate

__all__ = ["MAC_CLEAR", "MAC_SURE", "MAX_SOLVES", "RESOLUTION", "UNIQUE_MARGIN", "PathPoint",
           "finer_path", "match_macs", "path_matches", "path_orders", "track", "unsure"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


#: Smallest margin by which each row's best match must beat its second best for the
#: row-wise best matches to be taken as the assignment without solving it (below it, or
#: where two rows pick one column, :func:`~scipy.optimize.linear_sum_assignment` decides).
UNIQUE_MARGIN = 1e-9


def _assign(cost: FloatArray) -> NDArray[np.intp]:
    """The optimal assignment ``(k, n)`` of each of ``k`` cost matrices ``(k, n, n)``: the
    row-wise best matches where each beats its second best by :data:`UNIQUE_MARGIN` and
    no two rows pick one column (then they are the unique optimum), else
    :func:`~scipy.optimize.linear_sum_assignment`."""
    k, n = cost.shape[:2]
    cols = np.argmin(cost, axis=2)
    if n > 1:
        two = np.partition(cost, 1, axis=2)[:, :, :2]
        clear = np.all(two[:, :, 1] - two[:, :, 0] > UNIQUE_MARGIN, axis=1)
    else:
        clear = np.ones(k, dtype=bool)
    clear &= np.all(np.sort(cols, axis=1) == np.arange(n), axis=1)
    for i in np.flatnonzero(~clear):
        from scipy.optimize import linear_sum_assignment  # only where the matches clash

        cols[i] = linear_sum_assignment(cost[i])[1]
    return cols


def _kept(cost: FloatArray) -> NDArray[np.bool_]:
    """Per cost matrix ``(k, n, n)``, whether each row's own column beats every other by
    :data:`UNIQUE_MARGIN`: then the order is the unique optimal assignment (what
    :func:`_assign` returns, without solving), as between most neighbouring speeds."""
    k, n = cost.shape[:2]
    own = np.diagonal(cost, axis1=1, axis2=2)
    keep = np.greater(cost - own[:, :, None], UNIQUE_MARGIN)
    keep |= np.eye(n, dtype=bool)
    return np.asarray(keep.reshape(k, -1).all(axis=1))


#: A step between neighbouring speeds is resolved when every mode's match has a MAC of at
#: least :data:`MAC_CLEAR`, and no two modes change order over it (they cross, or veer:
#: exchange their shapes, within the step) where the step is wider than the grid's span
#: over :data:`RESOLUTION` or one of the two matches less than :data:`MAC_SURE` (a veering
#: narrower than that width, straddled crosswise: the example bus's at 311 rpm matched
#: with MACs 0.93 and 0.90; two crossing modes that keep their shapes need no finer path).
#: Else the modes are followed over the step bisected (:func:`finer_path`), as on a fine
#: grid. On 1000 speeds of the examples every step but the one from rest (degenerate)
#: matches above 0.9999 and none is wide: nothing is solved between grid speeds.
MAC_CLEAR = 0.9
MAC_SURE = 0.99
RESOLUTION = 512
#: Most speeds solved inside one grid step (its bisections; beyond them a match is kept).
MAX_SOLVES = 64


def _cost(lam_a: ComplexArray, wt_a: ComplexArray, lam_b: ComplexArray,
          wt_b: ComplexArray) -> tuple[ComplexArray, FloatArray, FloatArray]:
    """Inner products ``(k, n, n)`` of the energy-weighted modes at ``k`` speeds with those
    at the next, their MAC, the cost ``-MAC + 1e-3 |f_a - f_b| / f_a`` (ties: frequency)."""
    inner = np.conj(wt_a) @ np.swapaxes(wt_b, 1, 2)
    fa, fb = np.abs(lam_a.imag), np.abs(lam_b.imag)
    scale = np.maximum(fa[:, :, None], 1e-12)
    cost = np.abs(fa[:, :, None] - fb[:, None, :])
    cost *= 1e-3 / scale
    mac = np.abs(inner)
    mac *= mac
    cost -= mac  # in place (arrays of N n^2)
    return inner, mac, cost


#: A mode at a speed of a refined path: (speed, eigenvalues, rows, energy-weighted rows).
PathPoint = tuple[float, ComplexArray, ComplexArray, ComplexArray]


def unsure(own: FloatArray, step: FloatArray | float, width: float) -> NDArray[np.bool_]:
    """Per grid step, whether it may need a finer path: one of its matches' MACs ``own``
    ``(..., modes)`` below :data:`MAC_SURE`, or the step (its width ``step``) wider than
    ``width``. The first test of :func:`_unresolved`, so no step outside it is ever
    bisected: :func:`track` and the critical speeds' refinement
    (:func:`wheeliso.analysis.critical_refine.unresolved_step`) look for a finer path only
    where it holds, one rule on the same matches."""
    return np.asarray(np.any(own < MAC_SURE, axis=-1) | (np.asarray(step) > width))


def match_macs(p0: PathPoint, p1: PathPoint) -> FloatArray:
    """The MACs ``(modes,)`` of the step from ``p0`` to ``p1``'s match (the assignment
    :func:`track` makes between neighbouring speeds), each mode's with its match."""
    _, mac, cost = _cost(p0[1][None], p0[3][None], p1[1][None], p1[3][None])
    cols = _assign(cost)[0]
    return np.asarray(mac[0, np.arange(cols.size), cols])


def _unresolved(p0: PathPoint, p1: PathPoint, width: float) -> bool:
    """Whether a match from ``p0`` to ``p1`` (:data:`MAC_CLEAR`) of the modes a finer path
    can follow is unclear, or changes order over more than ``width`` or where one of the
    two matches less than :data:`MAC_SURE`. Left out, as modes and as partners in a
    change of order: modes degenerate at either end
    (:func:`~wheeliso.analysis.mode_filters.degenerate`: no finer path tells them apart)
    and modes with no counterpart at the other end (their MACs with all its modes sum to
    less than ``1 - MAC_CLEAR``: one leaving the kept modes as another enters, which no
    finer path matches either)."""
    _, mac, cost = _cost(p0[1][None], p0[3][None], p1[1][None], p1[3][None])
    return bool(_unresolved_steps(p0[1][None], p1[1][None], mac, _assign(cost),
                                  np.array([p1[0] - p0[0]]), width)[0])


def _unresolved_steps(lam0: ComplexArray, lam1: ComplexArray, mac: FloatArray,
                      cols: NDArray[np.intp], steps: FloatArray, width: float
                      ) -> NDArray[np.bool_]:
    """:func:`_unresolved`'s rule for ``k`` steps at once (the one place it is written),
    from the matches made: the eigenvalues ``lam0`` and ``lam1`` ``(k, n)`` at each step's
    ends, the MACs ``mac`` ``(k, n, n)``, the assignment ``cols`` ``(k, n)`` and the widths
    ``steps`` ``(k,)``. Only a step where it holds needs :func:`finer_path`; any other
    keeps its match (the one :func:`finer_path`'s two-point path would give)."""
    own = np.take_along_axis(mac, cols[:, :, None], axis=2)[:, :, 0]
    looked = unsure(own, steps, width)
    if not np.any(looked):  # every match sure, every step narrow
        return looked
    alone = 1.0 - MAC_CLEAR
    follow = ~degenerate(lam0) & (mac.sum(axis=2) >= alone)
    follow &= np.take_along_axis(~degenerate(lam1) & (mac.sum(axis=1) >= alone), cols,
                                 axis=1)
    wide = steps > width
    shaky = own < MAC_SURE
    low = own < MAC_CLEAR
    swapped = wide | np.any(shaky & follow, axis=1)
    if np.any(swapped):
        f0 = np.abs(lam0.imag)
        f1 = np.take_along_axis(np.abs(lam1.imag), cols, axis=1)
        swap = (f0[:, :, None] - f0[:, None, :]) * (f1[:, :, None] - f1[:, None, :]) < 0
        swap &= (wide[:, None, None] | shaky[:, :, None] | shaky[:, None, :])
        low |= swapped[:, None] & np.any(swap & follow[:, None, :], axis=2)
    return np.asarray(looked & np.any(low & follow, axis=1))


def finer_path(solve: RowSolver, n: int, start: PathPoint, end: PathPoint,
               width: float) -> list[PathPoint]:
    """The path of the step from ``start`` to ``end``: its ends and, where unresolved
    (:func:`_unresolved`), its midpoint and each half's own while unresolved, in order (at
    most :data:`MAX_SOLVES`; none further where the midpoint loses a mode, overdamped)."""
    budget = [MAX_SOLVES]

    def inside(p0: PathPoint, p1: PathPoint) -> list[PathPoint]:
        mid = 0.5 * (p0[0] + p1[0])
        if budget[0] <= 0 or not p0[0] < mid < p1[0] or not _unresolved(p0, p1, width):
            return []
        budget[0] -= 1
        lam, vt, wt, count = solve([mid])
        if count[0] < n:
            return []
        m = (mid, lam[0, :n], vt[0, :n], wt[0, :n])
        return [*inside(p0, m), m, *inside(m, p1)]

    return [start, *inside(start, end), end]


def path_matches(path: list[PathPoint]) -> list[NDArray[np.intp]]:
    """The match of each step of ``path`` (mode ``r`` at one speed is ``cols[r]`` at
    the next), by :func:`_assign`."""
    lam, wt = (np.stack([p[j] for p in path]) for j in (1, 3))
    return list(_assign(_cost(lam[:-1], wt[:-1], lam[1:], wt[1:])[2]))


def path_orders(path: list[PathPoint]) -> list[NDArray[np.intp]]:
    """Per point of ``path``, the raw mode each branch (the order at its first point) is
    there: the matches of :func:`path_matches` composed step after step."""
    order = [np.arange(path[0][1].size)]
    for c in path_matches(path):
        order.append(c[order[-1]])
    return order


def _through(solve: RowSolver, n: int, start: PathPoint, end: PathPoint,
             width: float) -> NDArray[np.intp]:
    """The match of the step from ``start`` to ``end``, over its :func:`finer_path` path."""
    return path_orders(finer_path(solve, n, start, end, width))[-1]


def track(lam: ComplexArray, wt: ComplexArray, w: FloatArray | None = None,
           solve: RowSolver | None = None) -> tuple[NDArray[np.intp], FloatArray]:
    """Permutation ``perm (N, n)`` (branch b at speed i is raw mode ``perm[i, b]``) and
    the phase step ``(N-1, n)`` of each branch from one speed to the next, from the
    energy-weighted modes ``wt (N, n, n_dofs)`` (rows ``(U v)^T``, unit norm).

    The similarity of every pair of neighbouring speeds is one batched product. Where
    each mode's own column beats every other by :data:`UNIQUE_MARGIN` the order is kept
    (the unique optimum: each row at its minimum); only the other speeds go to
    :func:`_assign`. With the grid ``w`` and the modes' ``solve``, an unresolved step
    (:func:`_unresolved`; a step is looked at where :func:`unsure`: a match below
    :data:`MAC_SURE` or a wide step) is followed over a finer path (:func:`_through`);
    the steps looked at are judged together (:func:`_unresolved_steps`, on the matches
    already made), as on 501 speeds, where every step is wider than ``width``.
    """
    n_speeds, n = lam.shape
    inner, mac, cost = _cost(lam[:-1], wt[:-1], lam[1:], wt[1:])  # raw order
    cols = np.broadcast_to(np.arange(n), (n_speeds - 1, n)).copy()
    other = np.flatnonzero(~_kept(cost))
    cols[other] = _assign(cost[other])
    if solve is not None and w is not None:
        width = (w[-1] - w[0]) / RESOLUTION
        low = unsure(mac[np.arange(n_speeds - 1)[:, None], np.arange(n), cols], np.diff(w),
                     width)
        look = np.flatnonzero(low)
        steps = np.diff(w)[look]
        opened = _unresolved_steps(lam[look], lam[look + 1], mac[look], cols[look], steps,
                                   width)
        for i in look[opened]:
            cols[i] = _through(solve, n, (float(w[i]), lam[i], wt[i], wt[i]),
                               (float(w[i + 1]), lam[i + 1], wt[i + 1], wt[i + 1]), width)
        other = np.union1d(other, np.flatnonzero(low))
    perm = np.empty((n_speeds, n), dtype=np.intp)
    current, start = np.arange(n), 0
    for i in other[np.any(cols[other] != np.arange(n), axis=1)]:  # where modes swap
        perm[start:i + 1] = current
        current, start = cols[i][current], int(i) + 1
    perm[start:] = current
    rows = np.arange(n_speeds - 1)[:, None]
    return perm, np.angle(inner[rows, perm[:-1], perm[1:]])
