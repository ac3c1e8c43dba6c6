"""Campbell diagram: natural frequencies versus spin speed, with modes tracked.

Modes are followed from one speed to the next by eigenvector similarity (a kinetic-
energy-weighted modal assurance criterion solved as an assignment problem), not by
sorting frequencies, so branches keep their identity where their curves cross. Where a
match between neighbouring speeds is unclear (MAC below :data:`MAC_CLEAR`: on a coarse
grid, two branches exchanging their shapes within one step), the modes are followed over
that step bisected until every match is clear, as a fine grid would follow them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.modal import (
    MODE_TYPE_ARRAY,
    MODE_TYPES,
    RowSolver,
    damping_ratio,
    energy_factor,
    row_solver,
    type_codes,
)
from wheeliso.analysis.mode_filters import degenerate
from wheeliso.analysis.nonlinear_modes import pencil, physical_modes_stack, physical_view
from wheeliso.as_data import AsData
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import spin_speeds, to_rpm

__all__ = ["CampbellResult", "campbell", "mac_matrix"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Number of speeds solved per batched eigen-call (bounds memory; drives progress). Not
#: more: a batch's temporaries (2 MB for 6 dofs) are reused batch to batch; one batch of
#: 1000 speeds frees 5 MB, which the allocator may return and fault in again (4 ms of 30).
CHUNK = 500


def mac_matrix(U: FloatArray, va: ComplexArray, vb: ComplexArray) -> FloatArray:
    """Kinetic-energy MAC ``|(U va)^H (U vb)|^2`` between unit-norm mode sets.

    ``va`` and ``vb`` are ``(..., n_dofs, n_modes)``; the result is
    ``(..., n_modes_a, n_modes_b)`` with entries in [0, 1].
    """
    wa, wb = U @ va, U @ vb
    return np.asarray(np.abs(np.conj(np.swapaxes(wa, -1, -2)) @ wb) ** 2)


@dataclass(frozen=True, repr=False)
class CampbellResult(AsData):
    """Tracked modal branches over a speed grid.

    Attributes
    ----------
    speeds : ndarray, shape (N,)
        Spin speeds [rad/s], increasing.
    eigenvalues : ndarray of complex, shape (N, n_branches)
        ``eigenvalues[i, b]`` is branch ``b`` at ``speeds[i]``.
    shapes : ndarray of complex, shape ``(N, n_dofs, n_branches)``
        Displacement eigenvectors, unit kinetic-energy norm, phase-aligned along
        each branch.
    types : ndarray of str, shape (N, n_branches)
        Mode type per speed (see :mod:`wheeliso.analysis.modal`).
    labels : tuple of str
        One type per branch: the most common type over the spinning speeds.
    system_name : str
        Name of the analysed system.
    """

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "speeds": ("speed",), "eigenvalues": ("speed", "branch"),
        "shapes": ("speed", "dof", "branch"), "types": ("speed", "branch")}
    _units: ClassVar[Mapping[str, str]] = {"speeds": "rad/s", "eigenvalues": "rad/s"}
    _coords: ClassVar[Mapping[str, str]] = {"speed": "speeds"}

    def _table(self) -> dict[str, Any]:
        """The columns of ``campbell.csv``, long form: ``speed_rpm, branch, label,
        mode_type, frequency_hz, damping_ratio``."""
        n, b = self.eigenvalues.shape
        return {"speed_rpm": np.repeat(np.asarray(to_rpm(self.speeds), dtype=float), b),
                "branch": np.tile(np.arange(b), n),
                "label": np.tile(np.asarray(self.labels, dtype=str), n),
                "mode_type": self.types.reshape(-1),
                "frequency_hz": self.frequencies_hz.reshape(-1),
                "damping_ratio": self.damping_ratios.reshape(-1)}

    speeds: FloatArray
    eigenvalues: ComplexArray
    shapes: ComplexArray
    types: NDArray[np.str_]
    labels: tuple[str, ...]
    system_name: str = ""

    @property
    def frequencies_hz(self) -> FloatArray:
        """Damped natural frequencies ``(N, n_branches)`` [Hz]."""
        return np.abs(self.eigenvalues.imag) / (2 * np.pi)

    @property
    def damping_ratios(self) -> FloatArray:
        """Damping ratios ``(N, n_branches)``."""
        return damping_ratio(self.eigenvalues)

    @property
    def n_branches(self) -> int:
        """Number of tracked branches."""
        return int(self.eigenvalues.shape[1])

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the diagram with :func:`wheeliso.plot.plot_campbell`; returns the axes."""
        from wheeliso.plot import plot_campbell

        return plot_campbell(self, ax=ax, **kwargs)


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
#: least this, and, if wider than the grid's span over :data:`RESOLUTION`, no two modes
#: change order over it (they cross, or veer: exchange their shapes, within the step).
#: Else the modes are followed over the step bisected (:func:`_finer`), as on a fine grid.
#: On 1000 speeds of the examples every step but the one from rest (degenerate) matches
#: above 0.9999 and none is wide: nothing is solved between grid speeds.
MAC_CLEAR = 0.9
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


def _unresolved(p0: PathPoint, p1: PathPoint, width: float) -> bool:
    """Whether a match from ``p0`` to ``p1`` (:data:`MAC_CLEAR`) of modes that are not
    degenerate at either end (:func:`~wheeliso.analysis.mode_filters.degenerate`: no
    finer path tells them apart) is unclear, or, over more than ``width``, changes order."""
    _, mac, cost = _cost(p0[1][None], p0[3][None], p1[1][None], p1[3][None])
    cols = _assign(cost)[0]
    low = mac[0, np.arange(cols.size), cols] < MAC_CLEAR
    if p1[0] - p0[0] > width:
        f0, f1 = np.abs(p0[1].imag), np.abs(p1[1].imag)[cols]
        low |= np.any(np.subtract.outer(f0, f0) * np.subtract.outer(f1, f1) < 0, axis=1)
    return bool(np.any(low & ~degenerate(p0[1]) & ~degenerate(p1[1])[cols]))


def _finer(solve: RowSolver, n: int, start: PathPoint, end: PathPoint,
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


def _path_cols(path: list[PathPoint]) -> list[NDArray[np.intp]]:
    """The match of each step of ``path`` (mode ``r`` at one speed is ``cols[r]`` at
    the next), by :func:`_assign`."""
    lam, wt = (np.stack([p[j] for p in path]) for j in (1, 3))
    return list(_assign(_cost(lam[:-1], wt[:-1], lam[1:], wt[1:])[2]))


def _through(solve: RowSolver, n: int, start: PathPoint, end: PathPoint,
             width: float) -> NDArray[np.intp]:
    """The match of the step from ``start`` to ``end``, over its :func:`_finer` path."""
    through = np.arange(n)
    for c in _path_cols(_finer(solve, n, start, end, width)):
        through = c[through]
    return through


def _track(lam: ComplexArray, wt: ComplexArray, w: FloatArray | None = None,
           solve: RowSolver | None = None) -> tuple[NDArray[np.intp], FloatArray]:
    """Permutation ``perm (N, n)`` (branch b at speed i is raw mode ``perm[i, b]``) and
    the phase step ``(N-1, n)`` of each branch from one speed to the next, from the
    energy-weighted modes ``wt (N, n, n_dofs)`` (rows ``(U v)^T``, unit norm).

    The similarity of every pair of neighbouring speeds is one batched product. Where
    each mode's own column beats every other by :data:`UNIQUE_MARGIN` the order is kept
    (the unique optimum: each row at its minimum); only the other speeds go to
    :func:`_assign`. With the grid ``w`` and the modes' ``solve``, an unresolved step
    (:data:`MAC_CLEAR`) is followed over a finer path (:func:`_through`).
    """
    n_speeds, n = lam.shape
    inner, mac, cost = _cost(lam[:-1], wt[:-1], lam[1:], wt[1:])  # raw order
    cols = np.broadcast_to(np.arange(n), (n_speeds - 1, n)).copy()
    other = np.flatnonzero(~_kept(cost))
    cols[other] = _assign(cost[other])
    if solve is not None and w is not None:
        width = (w[-1] - w[0]) / RESOLUTION
        low = np.any(mac[np.arange(n_speeds - 1)[:, None], np.arange(n), cols] < MAC_CLEAR,
                     axis=1) | (np.diff(w) > width)
        for i in np.flatnonzero(low):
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


def _phases(step: FloatArray) -> ComplexArray:
    """``exp(-i phi)`` ``(N, n)`` with ``phi`` each branch's ``step`` summed so far: the
    rotation that makes a branch's shape vary smoothly."""
    total = np.empty((step.shape[0] + 1, step.shape[1]))
    total[0] = 0.0
    np.cumsum(step, axis=0, out=total[1:])
    return np.asarray(np.exp(-1j * total))


def _modes(system: SecondOrderSystem, w: FloatArray,
           progress: Callable[[int], None] | None, solve: RowSolver | None
           ) -> tuple[ComplexArray, ComplexArray, ComplexArray | None, NDArray[np.intp]]:
    """The modes over the grid with each mode's displacements a row, ``(N, n, n_dofs)``
    (``solve``, :func:`~wheeliso.analysis.modal.row_solver`'s, in batches of
    :data:`CHUNK` speeds, with the energy-weighted rows); without it, a realisation's
    physical modes followed over the whole grid at once (no weighted rows: None)."""
    if solve is None:
        p = pencil(system)
        assert p is not None
        lam, vec, count = physical_modes_stack(system, w, p)
        if progress is not None:
            progress(w.size)
        return lam, np.swapaxes(vec, 1, 2), None, count
    n = system.n_dofs
    if w.size <= CHUNK:  # one batch: its arrays are the result
        out = solve(w)
        if progress is not None:
            progress(w.size)
        return out
    lam = np.empty((w.size, n), dtype=complex)
    vt = np.empty((w.size, n, n), dtype=complex)
    wt = np.empty((w.size, n, n), dtype=complex)
    count = np.empty(w.size, dtype=np.intp)
    for start in range(0, w.size, CHUNK):
        stop = min(start + CHUNK, w.size)
        lam[start:stop], vt[start:stop], wt[start:stop], count[start:stop] = solve(
            w[start:stop])
        if progress is not None:
            progress(stop - start)
    return lam, vt, wt, count


def _labels(codes: NDArray[np.intp], w: FloatArray) -> tuple[str, ...]:
    """One type per branch from the type codes ``(N, n)`` (indices into
    :data:`~wheeliso.analysis.modal.MODE_TYPES`): the most common over the spinning speeds
    (all speeds if none spins); of equally common ones, the first met along the grid."""
    spinning = codes[w != 0.0] if np.any(w != 0.0) else codes
    n_types = len(MODE_TYPES)
    n = spinning.shape[1]
    counts = np.bincount((spinning + n_types * np.arange(n)).ravel(),
                         minlength=n * n_types).reshape(n, n_types)
    best = np.argmax(counts, axis=1)
    for b in np.flatnonzero(np.sum(counts == counts[np.arange(n), best][:, None], axis=1) > 1):
        tied = np.flatnonzero(counts[b] == counts[b].max())
        col = spinning[:, b]
        best[b] = tied[int(np.argmin([np.argmax(col == c) for c in tied]))]  # first met
    return tuple(MODE_TYPES[int(c)] for c in best)


def campbell(
    system: SecondOrderSystem,
    speeds: ArrayLike | None = None,
    *,
    speeds_rpm: ArrayLike | None = None,
    progress: Callable[[int], None] | None = None,
) -> CampbellResult:
    """Campbell diagram of ``system`` over ``speeds`` [rad/s] (or ``speeds_rpm`` [rpm])
    with tracked modes.

    Parameters
    ----------
    system : SecondOrderSystem
        Any model; for large FE models pass a modal reduction.
    speeds : array_like, shape (N,)
        Strictly increasing spin speeds [rad/s]; may include negative values (a
        reaction wheel spinning backwards). Tracking is reliable when the grid is fine
        enough that modes change little between neighbouring speeds.
    speeds_rpm : array_like, shape (N,)
        The same in rpm, instead of ``speeds`` (exactly one of the two).
    progress : callable, optional
        Called with the number of speeds finished after each batch (for progress bars).

    Examples
    --------
    >>> import numpy as np
    >>> from wheeliso import campbell, reduced_model, rpm, zhou_li_2012
    >>> d = zhou_li_2012()
    >>> res = campbell(reduced_model(d.wheel, d.support), rpm(np.linspace(0, 6000, 601)))
    >>> res.labels
    ('backward', 'forward', 'axial_rotation', 'axial_translation', 'backward', 'forward')
    """
    speeds = spin_speeds(speeds, speeds_rpm, where="campbell")
    w = np.atleast_1d(np.asarray(speeds, dtype=float))
    if w.ndim != 1 or w.size < 2:
        raise InputError(f"speeds must be a 1-D grid of at least 2 values, got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(np.diff(w) <= 0):
        raise InputError("speeds must be finite and strictly increasing")
    solve = None if system.internal_dofs and pencil(system) is not None else row_solver(system)
    lam, vt, wt, count = _modes(system, w, progress, solve)
    if vt.shape[2] != system.n_dofs:  # a realisation: its physical coordinates
        system = physical_view(system)
    # branches: the modes that vibrate at every speed (overdamped ones have no frequency)
    n_keep = int(count.min())
    if n_keep == 0:
        raise InputError(f"{system.name}: no oscillatory mode at some speed (all overdamped)")
    lam, vt = lam[:, :n_keep], vt[:, :n_keep]
    wt = vt @ energy_factor(system).T if wt is None else wt[:, :n_keep]
    perm, step = _track(lam, wt, w, solve)
    # branches in order of frequency at the first speed; of a degenerate pair
    # (x/y at rest) the one lower at the last speed (backward whirl) first
    f = np.abs(np.take_along_axis(lam[[0, -1]], perm[[0, -1]], axis=1).imag)
    order = np.lexsort((f[-1], np.round(f[0], 9)))
    perm, step = perm[:, order], step[:, order]  # one gather of the shapes below
    rows = np.arange(w.size)[:, None]
    lam = lam[rows, perm]
    vt = vt[rows, perm]
    vt *= _phases(step)[:, :, None]
    vec = np.swapaxes(vt, 1, 2)
    codes = type_codes(system, w, vec)
    return CampbellResult(
        speeds=w, eigenvalues=lam, shapes=vec, types=MODE_TYPE_ARRAY[codes],
        labels=_labels(codes, w), system_name=system.name,
    )
