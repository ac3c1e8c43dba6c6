"""Campbell diagram: natural frequencies versus spin speed, with modes tracked.

Modes are followed from one speed to the next by eigenvector similarity (a kinetic-
energy-weighted modal assurance criterion solved as an assignment problem), not by
sorting frequencies, so branches keep their identity where their curves cross. Where a
match between neighbouring speeds is unclear (on a coarse grid, two branches exchanging
their shapes within one step), the modes are followed over that step bisected until every
match is clear, as a fine grid would follow them (:mod:`wheeliso.analysis.campbell_tracking`);
on a realisation, with its physical modes (:mod:`wheeliso.analysis.nonlinear_modes`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.campbell_tracking import track
from wheeliso.analysis.modal import (
    MODE_TYPE_ARRAY,
    MODE_TYPES,
    RowSolver,
    damping_ratio,
    energy_factor,
    row_solver,
    type_codes,
)
from wheeliso.analysis.nonlinear_modes import (
    Pencil,
    pencil,
    physical_modes_stack,
    physical_rows,
    physical_view,
)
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


def _phases(step: FloatArray) -> ComplexArray:
    """``exp(-i phi)`` ``(N, n)`` with ``phi`` each branch's ``step`` summed so far: the
    rotation that makes a branch's shape vary smoothly."""
    total = np.empty((step.shape[0] + 1, step.shape[1]))
    total[0] = 0.0
    np.cumsum(step, axis=0, out=total[1:])
    return np.asarray(np.exp(-1j * total))


def _modes(system: SecondOrderSystem, w: FloatArray,
           progress: Callable[[int], None] | None, solve: RowSolver | Pencil
           ) -> tuple[ComplexArray, ComplexArray, ComplexArray | None, NDArray[np.intp]]:
    """The modes over the grid with each mode's displacements a row, ``(N, n, n_dofs)``
    (``solve``, :func:`~wheeliso.analysis.modal.row_solver`'s, in batches of
    :data:`CHUNK` speeds, with the energy-weighted rows); with a realisation's
    :func:`~wheeliso.analysis.nonlinear_modes.pencil` instead, its physical modes
    followed over the whole grid at once (no weighted rows: None)."""
    if isinstance(solve, Pencil):
        lam, vec, count = physical_modes_stack(system, w, solve)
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
    p = pencil(system) if system.internal_dofs else None
    if p is None:
        solve = row_solver(system)
        lam, vt, wt, count = _modes(system, w, progress, solve)
    else:  # a realisation: its physical coordinates; between grid speeds, continued from them
        lam, vt, wt, count = _modes(system, w, progress, p)
        solve = physical_rows(system, p, w, lam, np.swapaxes(vt, 1, 2))
        system = physical_view(system)
    # branches: the modes that vibrate at every speed (overdamped ones have no frequency)
    n_keep = int(count.min())
    if n_keep == 0:
        raise InputError(f"{system.name}: no oscillatory mode at some speed (all overdamped)")
    lam, vt = lam[:, :n_keep], vt[:, :n_keep]
    if wt is None:  # a realisation: matched on unit rows, its physical shapes' MAC (their
        # kinetic energy is under one, some in the internal coordinates); phases as before
        wt = vt @ energy_factor(system).T
        perm, _ = track(lam, wt / np.linalg.norm(wt, axis=2, keepdims=True), w, solve)
        inner = np.conj(wt[:-1]) @ np.swapaxes(wt[1:], 1, 2)
        step = np.angle(inner[np.arange(w.size - 1)[:, None], perm[:-1], perm[1:]])
    else:
        perm, step = track(lam, wt[:, :n_keep], w, solve)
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
