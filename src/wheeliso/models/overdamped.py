"""Nearly overdamped modes far above a mode set among its lowest damped frequencies.

With a stiffness-proportional (Rayleigh) damping ``C = aa M + bb K`` a mode's damping
ratio ``zeta = aa / 2 omega + bb omega / 2`` nears 1 as ``omega`` nears ``2 / bb``, so its
damped frequency ``omega (1 - zeta^2)^1/2`` falls back towards 0 there: on a platform of
many equal long beams a mode near ``2 / bb`` (3183 Hz at ``bb = 1e-4 s``) can be among
the seven lowest damped frequencies, far above the modes of any candidate basis
(docs/fe.md, "Nearly overdamped modes among the lowest"). :func:`beyond_the_modes` counts
them from the eigenvalues, by Sylvester's law of inertia, without solving for them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import qdldl
import scipy.sparse as sp
from scipy.optimize import brentq

from wheeliso.models.system import SecondOrderSystem

__all__ = ["OVERDAMPED", "Beyond", "beyond_the_modes", "modes_below"]


@dataclass(frozen=True)
class Beyond:
    """Modes above a mode set whose damped frequencies at rest are among the ``n`` lowest
    (:func:`beyond_the_modes`): ``count`` of them, between ``lo_hz`` and ``hi_hz``
    undamped (``hi_hz``: where the damping ratio reaches 0.999), each below ``top_hz``,
    the ``n``-th lowest damped frequency of the set's own modes; ``needed``: the modes
    below ``hi_hz``, every one of which a basis carrying them holds."""

    count: int
    needed: int
    lo_hz: float
    hi_hz: float
    top_hz: float


#: Damping ratio from which a mode counts as overdamped
#: (:func:`~wheeliso.models.modal_basis.oscillatory`'s default).
OVERDAMPED = 0.999


def beyond_the_modes(system: SecondOrderSystem, w2: np.ndarray, n: int,
                     rayleigh: tuple[float, float]) -> Beyond | None:
    """Nearly overdamped modes above the mode set (``w2``: its ``omega^2``) of a sparse
    ``system`` damped as ``rayleigh = (aa, bb)`` says (``C = aa M + bb K`` to round-off,
    checked: ``aa`` cannot be read back from the modes of a fine mesh, where it is below
    the round-off of ``phi^T C phi``) whose damped frequencies at rest,
    ``omega (1 - zeta^2)^1/2`` with ``zeta = aa / 2 omega + bb omega / 2`` exactly, fall
    below the ``n``-th lowest of the set's own. ``zeta`` nears 1 as ``omega`` nears
    ``2 / bb``, so the damped frequency falls back to 0 there, and a mode far above the
    set can be among the ``n`` lowest, which no basis of the set's modes carries. Counted
    by Sylvester's law of inertia (the negative pivots of ``L D L^T`` of ``K - x M``,
    QDLDL: at most two factorisations, none where the set reaches ``2 / bb``). None where
    there is none, or the damping is not ``rayleigh``'s."""
    w = np.sqrt(w2)
    if not system.is_sparse or w.size == 0:
        return None
    aa, bb = (float(v) for v in rayleigh)
    z = OVERDAMPED
    if not (bb > 0 and z * z > aa * bb):
        return None
    hi = (z + math.sqrt(z * z - aa * bb)) / bb  # zeta(omega) = 0.999, the upper root
    zeta = aa / (2 * w) + bb * w / 2
    osc = np.sort(w[zeta < z] * np.sqrt(1 - zeta[zeta < z] ** 2))
    if osc.size < n or w[-1] >= hi or abs(
            system.C - aa * system.M - bb * system.K).sum() > 1e-10 * abs(system.C).sum():
        return None
    top = float(osc[n - 1])

    def damped(v: float) -> float:
        return v * math.sqrt(max(1 - (aa / (2 * v) + bb * v / 2) ** 2, 0.0))

    peak = math.sqrt(2 / bb**2 - aa / bb)  # where the damped frequency is largest
    if damped(hi) >= top:
        return None
    lo = peak if damped(peak) <= top else float(brentq(lambda v: damped(v) - top, peak, hi))
    below_hi = modes_below(system, hi * hi)
    below_lo = w.size if lo <= w[-1] else modes_below(system, lo * lo)
    if below_hi is None or below_lo is None or below_hi <= below_lo:
        return None
    return Beyond(below_hi - below_lo, below_hi, max(lo, float(w[-1])) / (2 * math.pi),
                  hi / (2 * math.pi), top / (2 * math.pi))


def modes_below(system: SecondOrderSystem, x: float) -> int | None:
    """How many ``omega^2`` of ``K phi = omega^2 M phi`` lie below ``x``: the negative
    pivots of QDLDL's ``L D L^T`` of ``S (K - x M) S`` (``S`` the Jacobi scaling of ``K``;
    Sylvester's law of inertia). None where QDLDL meets a zero pivot."""
    K = sp.csc_matrix(system.K)
    s = 1.0 / np.sqrt(K.diagonal())
    S = sp.diags(s)
    A = sp.csc_matrix(S @ (K - x * sp.csc_matrix(system.M)) @ S)
    A.sort_indices()
    try:
        d = qdldl.Solver(A).factors()[1]
    except ValueError:  # "Error in computing numerical factorization"
        return None
    return int(np.count_nonzero(np.asarray(d) < 0))
