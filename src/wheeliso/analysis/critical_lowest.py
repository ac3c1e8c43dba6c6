"""The lowest critical speed of a kind on a speed grid, without the whole Campbell diagram.

:func:`lowest_critical_speed` returns the first crossing that a test accepts among
``critical_speeds(system, campbell(system, speeds))`` (the control study's: the
forward-whirl, imbalance-excited one) for a fraction of the work. The grid is scanned from
its first speed by eigenvalues alone (no eigenvectors, tracking or types); only the runs
of grid steps where a branch may meet the line ``omega = k abs(Omega)`` get a Campbell
diagram and the critical speeds of :mod:`wheeliso.analysis.critical`: the same functions
on the same grid speeds, tracked, refined to :data:`~wheeliso.analysis.critical.XTOL` and
typed by the mode at the root as there. The scan stops at the first run with an accepted
crossing.

A step from ``Wa`` to ``Wb`` is looked at (:func:`candidate_steps`) when

* the number of oscillatory frequencies below the line differs at its two ends: a net
  crossing; or
* the number of oscillatory frequencies differs at its two ends: a mode turns
  oscillatory or overdamped there, where no bound holds on a branch's slope (a reviewer
  measured 7.3 ``rho`` beside such a mode); or
* ``d(Wa) + d(Wb) <= L (Wb - Wa)``, with ``d`` the distance from the line to the nearest
  oscillatory frequency and ``L`` a bound on the slope of a branch less the line's: a
  branch on the line at a speed ``s`` of the step is within ``L (s - Wa)`` of it at ``Wa``
  and ``L (Wb - s)`` at ``Wb``. This also finds a step where one branch crosses down and
  another up (no net change of the count), which the tracked diagram finds.

Why the first suffices without damping, and what the second is for: an undamped
gyroscopic branch (``M > 0``, ``K >= 0``) has ``d omega / d Omega = omega^2 g / (omega^2 m
+ kappa)``, ``m, g, kappa`` = ``x^H (M, i G1, K) x`` of its mode, and ``omega Omega g =
omega^2 m - kappa``, so at ``Omega > 0`` its slope is ``(omega / Omega) (omega^2 - r) /
(omega^2 + r)`` (``r = kappa / m >= 0``), at most ``omega / Omega``: a branch below the
line ``k Omega`` is less steep than the line and stays below. Every crossing at
``Omega > 0`` is then downward, and the count rises by one at each; damping bends this by
O(zeta), which the distance test covers. The slope is also at most ``rho``, the spectral
radius of ``M^-1 G1`` (``abs(g) <= rho m``; a flywheel's ``Ip / It``, below 2): ``L = k +
SLOPE_MARGIN rho``, the margin for damping.

The distance test's margin is an assumption for damped systems, not a proof: ``L`` bounds
the undamped slopes and :data:`SLOPE_MARGIN` covers light damping (a reviewer's fuzz of
about 550 damped, weakly gyroscopic and negative-stiffness rotors found no crossing the
whole path has and the scan misses).

What differs from the whole diagram (a refined root moves by less than ``XTOL`` at most):
a run's diagram keeps the oscillatory modes of its own speeds (the whole diagram keeps at
every speed as many as the grid's speed with the fewest has, so where modes turn
overdamped along the grid the scan may find a crossing the whole diagram drops, never
one fewer on the examples or that fuzz); its tracking may bisect a
step where two modes change order more finely (the width of
:data:`~wheeliso.analysis.campbell_tracking.RESOLUTION` is of its own, shorter span); and
a crossing's ``branch`` is its index in the run's diagram (by frequency at the run's first
speed). A realisation (internal coordinates) gets the whole diagram.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.campbell import campbell
from wheeliso.analysis.critical import CriticalSpeed, critical_speeds
from wheeliso.analysis.modal import state_line
from wheeliso.errors import InputError
from wheeliso.models.damped import oscillatory
from wheeliso.models.system import SecondOrderSystem

__all__ = ["SCAN_CHUNK", "SLOPE_MARGIN", "candidate_steps", "lowest_critical_speed",
           "slope_bound"]

#: Grid speeds whose eigenvalues are solved per batch of the scan (it stops at the first
#: accepted crossing: at most this many solved beyond the run that has it).
SCAN_CHUNK = 16

#: Factor on the undamped gyroscopic slope bound ``rho`` in :func:`slope_bound` (damping
#: moves the slopes of the lightly damped branches that meet the line by O(zeta)).
SLOPE_MARGIN = 2.0


def slope_bound(system: SecondOrderSystem) -> float:
    """``SLOPE_MARGIN * rho``: a bound on ``abs(d omega / d Omega)`` of the branches of
    ``system`` (module docstring; ``rho`` the spectral radius of ``M^-1 G1``, whose
    eigenvalues are the ``i mu``)."""
    dense = system.dense()
    G1 = np.asarray(dense.G1, dtype=float)
    if not np.any(G1):
        return 0.0
    mu = np.linalg.eigvals(np.linalg.solve(np.asarray(dense.M, dtype=float), G1))
    return SLOPE_MARGIN * float(np.max(np.abs(mu)))


def candidate_steps(lam: NDArray[np.complex128], speeds: NDArray[np.float64], order: float,
                    slope: float) -> NDArray[np.bool_]:
    """Per step of the grid ``speeds`` [rad/s], whether a branch may meet the line
    ``omega = order abs(W)`` there (module docstring): ``lam`` ``(N, 2 n)`` the first-order
    eigenvalues at the grid speeds, ``slope`` the bound ``L`` [-] on a branch's slope less
    the line's."""
    line = order * np.abs(speeds)
    f = np.where(oscillatory(lam), np.abs(lam.imag), np.nan)
    below = np.sum(f < line[:, None], axis=1)
    kept = np.sum(~np.isnan(f), axis=1)  # a mode turning (non-)oscillatory: no bound there
    gap = np.abs(f - line[:, None])
    d = np.min(np.where(np.isnan(gap), np.inf, gap), axis=1)
    near = d[:-1] + d[1:] <= slope * np.diff(speeds)
    return np.asarray((below[:-1] != below[1:]) | (kept[:-1] != kept[1:]) | near)


def _runs(flags: NDArray[np.bool_]) -> Iterator[tuple[int, int]]:
    """The runs ``(first, last)`` of consecutive true ``flags``, in order."""
    edges = np.diff(np.concatenate(([0], flags.astype(np.int8), [0])))
    yield from zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1, strict=True)


def lowest_critical_speed(system: SecondOrderSystem, speeds: NDArray[np.float64],
                          accept: Callable[[CriticalSpeed], bool], *, order: float = 1.0
                          ) -> CriticalSpeed | None:
    """The crossing of lowest speed with ``omega = order abs(Omega)`` that ``accept`` takes,
    among those :func:`~wheeliso.analysis.critical.critical_speeds` finds on
    ``campbell(system, speeds)`` (``speeds`` [rad/s], increasing), or ``None``; found by
    the scan of the module docstring."""
    if isinstance(order, bool) or not np.isfinite(order) or order <= 0:
        raise InputError(f"orders must be finite numbers > 0, got {(order,)!r}")
    k = float(order)
    w = np.asarray(speeds, dtype=float)
    plain = (w.ndim == 1 and w.size >= 2 and bool(np.all(np.isfinite(w)))
             and bool(np.all(np.diff(w) > 0)))
    if system.internal_dofs or not plain:  # a realisation, or campbell's refusal
        return _accepted(system, w, k, accept)
    L = k + slope_bound(system)
    A0, dA = state_line(system.dense())  # the first-order form of row_solver
    lam = np.empty((w.size, A0.shape[0]), dtype=complex)
    done, start = 0, 0  # speeds solved; first step not in a run looked at
    while done < w.size:
        stop = min(done + SCAN_CHUNK, w.size)
        lam[done:stop] = np.linalg.eigvals(A0 + w[done:stop, None, None] * dA)
        done = stop
        flags = candidate_steps(lam[start:done], w[start:done], k, L)
        after = done - 1  # the first step of the next batch's look
        for a, b in _runs(flags):
            if b == flags.size - 1 and done < w.size:
                after = start + a  # the run may go on into the next batch
                break
            got = _accepted(system, w[start + a:start + b + 2], k, accept)
            if got is not None:
                return got
        start = after
    return None


def _accepted(system: SecondOrderSystem, speeds: NDArray[np.float64], k: float,
              accept: Callable[[CriticalSpeed], bool]) -> CriticalSpeed | None:
    """The first crossing ``accept`` takes among ``critical_speeds`` of ``campbell(system,
    speeds)`` at order ``k``, or ``None``."""
    return next((c for c in critical_speeds(system, campbell(system, speeds), orders=(k,))
                 if accept(c)), None)
