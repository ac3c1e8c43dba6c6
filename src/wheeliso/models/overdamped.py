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

import logging
import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import qdldl
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from scipy.optimize import brentq

from wheeliso.errors import InputError
from wheeliso.models.damped import REFERENCE_BLOCKS, REFERENCE_MAX_VECTORS
from wheeliso.models.pencil import pattern_digest
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:
    from wheeliso.models.modal_basis import ModeSet

log = logging.getLogger("wheeliso.models.overdamped")

__all__ = ["ANALYSIS_ENTRIES", "KEEP_ANALYSES", "OVERDAMPED", "Beyond", "Carried", "Inertia",
           "beyond_the_modes", "carried_limit", "carrying", "modes_below", "rayleigh_of"]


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
    QDLDL, :class:`Inertia`: one symbolic analysis), the modes below ``hi`` (the 0.999
    point) and below ``lo`` (where the falling branch meets the ``n``-th frequency): none
    where the set reaches ``2 / bb``; one, at ``hi``, where ``lo`` is at or below the
    set's top mode (the set's ``m`` modes are the ``m`` lowest, so ``m`` lie below
    ``lo``) or where at most ``m`` lie below ``hi`` (then ``lo`` is above the top mode,
    all ``m`` lie below it, and none can lie between ``lo`` and ``hi``: the second count
    could only find what round-off at the set's top mode puts below ``lo``). None where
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
    inertia = Inertia(system.K, system.M)  # one symbolic analysis for both shifts
    below_hi = modes_below(system, hi * hi, inertia)
    if below_hi is None:
        return None
    if lo <= w[-1]:
        below_lo: int | None = w.size
    elif below_hi <= w.size:
        return None  # the set's w.size modes lie below lo: below_lo >= below_hi
    else:
        below_lo = modes_below(system, lo * lo, inertia)
    if below_lo is None or below_hi <= below_lo:
        return None
    return Beyond(below_hi - below_lo, below_hi, max(lo, float(w[-1])) / (2 * math.pi),
                  hi / (2 * math.pi), top / (2 * math.pi))


def modes_below(system: SecondOrderSystem, x: float, inertia: Inertia | None = None
                ) -> int | None:
    """How many ``omega^2`` of ``K phi = omega^2 M phi`` lie below ``x``: the negative
    pivots of QDLDL's ``L D L^T`` of ``S (K - x M) S`` (``S`` the Jacobi scaling of ``K``;
    Sylvester's law of inertia; :class:`Inertia`, ``inertia``: the system's, made
    already). None where QDLDL meets a zero pivot."""
    return (Inertia(system.K, system.M) if inertia is None else inertia).below(x)


#: Symbolic analyses :class:`Inertia` keeps (the most recent), by the digest of ``K``'s
#: and ``M``'s patterns, each only up to :data:`ANALYSIS_ENTRIES` entries of the upper
#: triangle (a mesh of about 3 10^4 dofs; its factor is a few MB).
KEEP_ANALYSES = 2
ANALYSIS_ENTRIES = 400_000
_ANALYSES: dict[bytes, _Analysis] = {}
_LOCK = threading.Lock()


@dataclass(eq=False)
class _Analysis:
    """The upper triangle of ``K`` and ``M``'s common pattern, CSC (``rows``, ``indptr``;
    ``cols`` each entry's column), where ``K``'s and ``M``'s upper entries go (``k_at``
    of ``k_from``, ``m_at`` of ``m_from``) and QDLDL's solver of the first factorisation
    made on it, whose ordering and elimination tree its :meth:`~qdldl.Solver.update`
    reuses (``lock``: one factorisation at a time)."""

    rows: NDArray[np.intp]
    indptr: NDArray[np.intp]
    cols: NDArray[np.intp]
    k_at: NDArray[np.intp]
    k_from: NDArray[np.intp]
    m_at: NDArray[np.intp]
    m_from: NDArray[np.intp]
    solver: Any = None
    lock: threading.Lock = field(default_factory=threading.Lock)


class Inertia:
    """Sylvester's inertia of ``K - x M`` at any shift ``x``: the negative pivots of
    QDLDL's ``L D L^T`` of ``S (K - x M) S`` (``S`` the Jacobi scaling of ``K``), its upper
    triangle made from ``K``'s and ``M``'s entries on their common pattern (the numbers
    of ``S @ (K - x M) @ S`` by scipy, entry by entry: ``(s_i (k_ij - x m_ij)) s_j``). The
    ordering (AMD) and elimination tree depend on the pattern alone: they are made at
    the first factorisation of a pattern and reused by every later one
    (``qdldl.Solver.update``: the same permutation and arithmetic, so the same pivots to
    the bit as a new solver's), for the two shifts of a count and for every system of
    the same patterns (a study's variants of one mesh, :data:`KEEP_ANALYSES`)."""

    def __init__(self, K: Any, M: Any) -> None:
        Kc, Mc = _clean(K), _clean(M)
        n = Kc.shape[0]
        key = pattern_digest(n, Kc, Mc)
        with _LOCK:
            got = _ANALYSES.get(key)
        if got is None:
            got = _analysis(n, Kc, Mc)
            if got.rows.size <= ANALYSIS_ENTRIES:
                with _LOCK:  # threads of one process share the store
                    while len(_ANALYSES) >= KEEP_ANALYSES:
                        del _ANALYSES[next(iter(_ANALYSES))]  # the oldest
                    _ANALYSES[key] = got
        self._analysis, self._n = got, n
        self._s = 1.0 / np.sqrt(Kc.diagonal())
        self._k = np.zeros(got.rows.size)
        self._k[got.k_at] = Kc.data[got.k_from]
        self._m = np.zeros(got.rows.size)
        self._m[got.m_at] = Mc.data[got.m_from]

    def below(self, x: float) -> int | None:
        """How many eigenvalues of ``(K, M)`` lie below ``x``; None where QDLDL meets a
        zero pivot (a new solver raises; an update leaves that pivot 0 in ``D``)."""
        a, s = self._analysis, self._s
        A = sp.csc_matrix(((s[a.rows] * (self._k - x * self._m)) * s[a.cols], a.rows,
                           a.indptr), shape=(self._n, self._n))
        with a.lock:
            try:
                if a.solver is None:
                    a.solver = qdldl.Solver(A, upper=True)
                else:
                    a.solver.update(A, upper=True)
            except (ValueError, RuntimeError):  # "... not quasi-definite"
                a.solver = None
                return None
            d = np.asarray(a.solver.factors()[1])
        if np.any(d == 0):
            return None
        return int(np.count_nonzero(d < 0))


def _clean(A: Any) -> Any:
    """``A`` as CSC, without duplicates or stored zeros (a copy)."""
    out = sp.csc_matrix(A, copy=True)
    out.sum_duplicates()
    out.eliminate_zeros()
    return out


def _analysis(n: int, K: Any, M: Any) -> _Analysis:
    """The common upper-triangular pattern of ``K`` and ``M`` (clean CSC) and where each
    one's upper entries go in it."""
    def upper(A: Any) -> tuple[NDArray[np.int64], NDArray[np.intp]]:
        cols = np.repeat(np.arange(n, dtype=np.int64), np.diff(A.indptr))
        keep = np.flatnonzero(A.indices <= cols)
        return cols[keep] * n + A.indices[keep], keep.astype(np.intp)

    (kk, kf), (mk, mf) = upper(K), upper(M)
    at = np.union1d(kk, mk)  # sorted column-major positions: CSC order
    cols = (at // n).astype(np.intp)
    indptr = np.searchsorted(cols, np.arange(n + 1)).astype(np.intp)
    return _Analysis((at % n).astype(np.intp), indptr, cols,
                     np.searchsorted(at, kk).astype(np.intp), kf,
                     np.searchsorted(at, mk).astype(np.intp), mf)


@dataclass(frozen=True, eq=False)
class Carried:
    """What :func:`carrying` found for a check of the ``n`` lowest damped frequencies:
    ``modes``, the mode set to check on (grown where nearly overdamped modes above it are
    among them), ``candidates``, the sizes to try, and ``rayleigh``, the pair counted with
    (None where nothing is counted: a dense system, or a damping given as None and not
    read as Rayleigh's). Handed to the later checks of the same choice
    (:func:`~wheeliso.models.modal_basis.modal_convergence`'s ``modes``), which do not
    count again: the count is carried by the caller, not remembered by the module."""

    modes: ModeSet
    candidates: tuple[int, ...]
    n: int
    rayleigh: tuple[float, float] | None


def carried_limit(modes: ModeSet) -> tuple[int, int]:
    """``(most, limit)``: the modes the basis check's reference space holds beside the
    loads' blocks (``REFERENCE_MAX_VECTORS - REFERENCE_BLOCKS x`` the load columns) and the
    most :func:`carrying` grows a set to, that bounded by the model's dofs less two; past
    ``limit`` it refuses. A study's per-design check asks the same bound."""
    most = REFERENCE_MAX_VECTORS - REFERENCE_BLOCKS * modes.static().shape[1]
    return most, min(most, modes.system.n_dofs - 2)


def carrying(modes: ModeSet | Carried, n: int, rayleigh: tuple[float, float] | None,
             candidates: Sequence[int]) -> Carried:
    """``modes`` and ``candidates`` as they are, unless the ``n`` lowest damped
    frequencies at rest include modes above ``modes`` (:func:`beyond_the_modes`, damped
    as ``rayleigh`` says; None: as :func:`rayleigh_of` reads it): then the lowest modes
    up to ``2 / bb``, every one of which a basis carrying them holds, the only candidate
    (no smaller one carries them, and a check would fail after trying them all: 709 s at
    95,856 dofs), or, where the check's reference could not be solved on them (more than
    ``REFERENCE_MAX_VECTORS`` vectors with its blocks), the one-line refusal naming
    ``platform.rayleigh_beta_s``. Every path that chooses or certifies an FE basis calls
    it (the pipeline, :func:`~wheeliso.models.modal_basis.modal_convergence` and so
    :func:`~wheeliso.models.modal_basis.select_basis`, a study's per-design check).

    ``modes`` may be the :class:`Carried` of an earlier call: for the same ``n`` and
    damping (``rayleigh``, or for None the pair :func:`rayleigh_of` reads from ``C``,
    the pair it counted with) nothing is counted again and its mode set is checked on
    with ``candidates`` as given (the record's own, for a grown set its one size); for
    another ``n`` or pair (a record of a given pair equal to ``C``'s only to round-off
    too) its mode set is counted."""
    record: Carried | None = None
    if isinstance(modes, Carried):
        record, modes = modes, modes.modes
    pair = rayleigh_of(modes.system) if rayleigh is None else _pair(rayleigh)
    if record is not None and record.n == n and pair == record.rayleigh:
        return replace(record, candidates=tuple(candidates))
    if pair is None:
        return Carried(modes, tuple(candidates), n, None)
    got = beyond_the_modes(modes.system, modes.w2, n, pair)
    if got is None:
        return Carried(modes, tuple(candidates), n, pair)
    most, limit = carried_limit(modes)
    if got.needed <= limit:
        log.info("modal basis: %d nearly overdamped modes above the %d lowest are among "
                 "the %d lowest damped frequencies: the basis takes the %d modes below "
                 "%.0f Hz", got.count, modes.w2.size, n, got.needed, got.hi_hz)
        from wheeliso.models.modal_basis import mode_set
        grown = mode_set(modes.system, got.needed, stiffness=modes.stiffness)
        return Carried(grown, (got.needed,), n, pair)
    m, one = modes.w2.size, got.count == 1
    raise InputError(
        f"platform.rayleigh_beta_s = {pair[1]:g}: {got.count} nearly overdamped "
        f"mode{'' if one else 's'} above the {m} lowest (undamped {got.lo_hz:.0f} to "
        f"{got.hi_hz:.0f} Hz, where the damping ratio nears 0.999 at 2/bb) "
        f"{'has a damped frequency' if one else 'have damped frequencies'} below "
        f"{got.top_hz:.1f} Hz, the {_ordinal(n)} lowest of those {m}, so a basis carrying "
        f"the {n} lowest damped frequencies takes every one of the {got.needed} modes "
        f"below {got.hi_hz:.0f} Hz; the basis check verifies at most {limit} ("
        + (f"its reference's space, REFERENCE_MAX_VECTORS = {REFERENCE_MAX_VECTORS} "
           "vectors with the loads' blocks" if limit == most else
           f"the model's {modes.system.n_dofs} dofs less two") +
        f"); allowed: a design whose {n} lowest damped frequencies belong to its "
        f"{limit} lowest modes (fewer equal beams, or another damping)")


def _pair(rayleigh: tuple[float, float]) -> tuple[float, float]:
    return float(rayleigh[0]), float(rayleigh[1])


def _ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def rayleigh_of(system: SecondOrderSystem) -> tuple[float, float] | None:
    """The ``(aa, bb)`` of a sparse ``system``'s damping ``C = aa M + bb K``, fitted on the
    matrices' entries (least squares on the norm-scaled ``M``, ``K``), for a check not
    given the design's pair; None for a dense system (or ``M``, ``K`` alike in form).
    :func:`beyond_the_modes` checks the form to round-off, so a damping that is not
    Rayleigh's is not counted; ``aa`` is read to the round-off of ``bb K``'s entries,
    where its share of a mode's damping ratio near ``2 / bb`` (``aa bb / 4``) is nil."""
    if not system.is_sparse:
        return None
    M, K, C = (sp.csr_matrix(A) for A in (system.M, system.K, system.C))
    nm, nk = float(spla.norm(M)), float(spla.norm(K))
    if not (nm > 0 and nk > 0):
        return None
    mk = float(M.multiply(K).sum()) / (nm * nk)
    gram = np.array([[1.0, mk], [mk, 1.0]])
    rhs = np.array([float(M.multiply(C).sum()) / nm, float(K.multiply(C).sum()) / nk])
    if abs(1 - abs(mk)) < 1e-12:
        return None
    a, b = np.linalg.solve(gram, rhs)
    return float(a) / nm, float(b) / nk
