"""The dynamic stiffness of a sparse system on one pattern: ``Z = K(f) + i w (C + W G1) -
w^2 M`` as a sum of entries.

:class:`Pencil` holds ``K``, ``C``, ``G1``, ``M`` and the moduli's ``K_j`` on their common
pattern, so that ``Z`` at a speed is a sum of their entries: the numbers of
:func:`~wheeliso.analysis.response_solve.dynamic_stiffness` (the same operations on each
entry) without its sparse additions, which cost more than the factorisation on small
meshes (the basis check's direct solves, :mod:`wheeliso.analysis.basis_check`). The
pattern (the union's CSC indices, the same entries in CSR order and where each matrix's
entries go) is made once for every system of the same patterns: a batch's variants of one
mesh share it (:data:`KEEP_PATTERNS`).

:meth:`Pencil.residual` forms ``B - Z X`` in extended precision, the residual of an
iterative refinement that reaches working accuracy on meshes where a residual in working
precision is only the round-off of ``Z X`` (docs/fe.md, "The floor of the basis check").
"""

from __future__ import annotations

import hashlib
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from wheeliso.models.system import SecondOrderSystem

__all__ = ["EXTENDED", "KEEP_PATTERNS", "PATTERN_ENTRIES", "Pencil", "pattern_digest"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Patterns :meth:`Pencil.of` keeps, the most recent, by the digest of the matrices'
#: patterns; one is kept only up to this many entries (a mesh of about 10^4 dofs; about
#: 56 bytes an entry, so at most about 45 MB kept).
KEEP_PATTERNS = 2
PATTERN_ENTRIES = 400_000
_PATTERNS: dict[bytes, tuple[NDArray[np.intp], ...]] = {}
_LOCK = threading.Lock()

#: Whether numpy's ``longdouble`` is wider than double here (x86-64: 80 bits, a 64-bit
#: mantissa, unit round-off 5.4e-20; where it is double, :meth:`Pencil.residual` is one
#: of working precision and a refinement with it stagnates at the round-off of ``Z X``).
EXTENDED = bool(np.finfo(np.longdouble).eps < np.finfo(np.float64).eps)


@dataclass(frozen=True, eq=False)
class Pencil:
    """``K``, ``C``, ``G1``, ``M`` and the moduli's ``K_j`` of a sparse system on their
    common pattern (module docstring). ``rows``/``indptr``: the CSC pattern;
    ``cols``/``rowptr``/``order`` the same entries as CSR (for a product ``Z X``)."""

    shape: tuple[int, int]
    rows: NDArray[np.intp]
    indptr: NDArray[np.intp]
    cols: NDArray[np.intp]
    rowptr: NDArray[np.intp]
    order: NDArray[np.intp]
    data: tuple[FloatArray, ...]

    @classmethod
    def of(cls, s: SecondOrderSystem) -> Pencil:
        n = s.n_dofs
        mats = [sp.csc_array(A) for A in (s.K, s.C, s.G1, s.M, *(t.K for t in s.moduli))]
        clean = []
        for A in mats:
            A = A.copy()
            A.sum_duplicates()
            A.eliminate_zeros()  # every entry left is in the union's pattern
            clean.append(A)
        # a pattern too large to keep is not looked up either (its digest costs time)
        key = pattern_digest(n, *clean) if sum(A.nnz for A in clean) <= PATTERN_ENTRIES else None
        with _LOCK:
            pattern = None if key is None else _PATTERNS.get(key)
        if pattern is None:
            pattern = _pattern(mats, clean, n)
            if key is not None and pattern[0].size <= PATTERN_ENTRIES:
                with _LOCK:  # threads of one process share the store
                    while len(_PATTERNS) >= KEEP_PATTERNS:
                        del _PATTERNS[next(iter(_PATTERNS))]  # the oldest
                    _PATTERNS[key] = pattern
        rows, indptr, cols, rowptr, order, *where = pattern
        data = []
        for A, pos in zip(clean, where, strict=True):
            d = np.zeros(rows.size)
            d[pos] = A.data
            data.append(d)
        return cls((n, n), rows, indptr, cols, rowptr, order, tuple(data))

    def at(self, speed: float, w: float, ratios: ComplexArray | Sequence[complex] = ()
           ) -> tuple[Any, Any]:
        """``Z`` at (``speed``, ``w``), CSC and CSR (:meth:`values`)."""
        z = self.values(speed, w, ratios)
        return self.csc(z), self.csr(z)

    def values(self, speed: float, w: float, ratios: ComplexArray | Sequence[complex] = ()
               ) -> ComplexArray:
        """The entries of ``Z`` (CSC order) at spin ``speed`` and excitation ``w`` [rad/s];
        ``ratios``: each modulus's ``r_j(f)`` at ``f = w / 2 pi`` (``K(f) = K + sum_j
        (r_j - 1) K_j``)."""
        K, C, G, M, *terms = self.data
        z = K + 1j * w * (C + speed * G) - w**2 * M
        for Kj, r in zip(terms, ratios, strict=True):
            z = z + (r - 1.0) * Kj
        return np.asarray(z)

    def csc(self, z: ComplexArray) -> Any:
        """``Z`` of the entries ``z`` (:meth:`values`), CSC (to factorise)."""
        return sp.csc_array((z, self.rows, self.indptr), shape=self.shape)

    def csr(self, z: ComplexArray) -> Any:
        """``Z`` of the entries ``z`` (:meth:`values`), CSR (to multiply)."""
        return sp.csr_array((z[self.order], self.cols, self.rowptr), shape=self.shape)

    def residual(self, z: ComplexArray, X: NDArray[Any], B: NDArray[Any]) -> NDArray[Any]:
        """``B - Z X`` for the entries ``z`` (:meth:`values`), ``X``, ``B`` (n,) or (n, m),
        every product and sum in ``longdouble`` (:data:`EXTENDED`), returned in it: its
        own round-off is ``u_ext |Z| |X|`` (``u_ext`` = 5.4e-20 on x86-64) where a residual
        in double carries ``1.1e-16 |Z| |X|``, which on a fine mesh near a resonance is
        as large as the solve's error itself. ``X`` may be ``longdouble`` (a refined
        solution kept in it)."""
        ext = np.clongdouble
        X2 = np.asarray(X).reshape(self.shape[0], -1)
        B2 = np.asarray(B).reshape(self.shape[0], -1).astype(ext)
        zr = np.asarray(z)[self.order].astype(ext)
        rows = np.flatnonzero(np.diff(self.rowptr))  # rows with entries: reduceat's starts
        out = np.empty(B2.shape, dtype=ext)
        for j in range(X2.shape[1]):
            prod = zr * X2[self.cols, j].astype(ext)
            col = np.zeros(self.shape[0], dtype=ext)
            if prod.size:
                col[rows] = np.add.reduceat(prod, self.rowptr[rows])
            out[:, j] = B2[:, j] - col
        return out.reshape(np.shape(B))

    def refine(self, z: ComplexArray, solve: Any, X: ComplexArray, Y: Any, B: Any,
               steps: int) -> tuple[ComplexArray, ComplexArray]:
        """Iterative refinement of ``X`` (``Z X = B``, ``solve`` a factor's solve), the
        residual by :meth:`residual`, the solution kept in ``longdouble``, until a step
        moves the outputs ``Y X`` by at most 1e-12 of their largest or by more than half
        the step before (stagnation), at most ``steps``: the outputs and the last step's
        (:meth:`wheeliso.analysis.basis_check.FullSolves.accurate`)."""
        B = np.asarray(B, dtype=complex)
        Yx = np.asarray(Y).astype(np.clongdouble)
        x = np.asarray(X).astype(np.clongdouble)
        out = Yx @ x
        step = np.zeros(out.shape, dtype=complex)
        last = np.inf
        for _ in range(steps):
            d = solve(np.asarray(self.residual(z, x, B), dtype=complex))
            x = x + d.astype(np.clongdouble)
            step = np.asarray(Y @ d)
            out = Yx @ x
            moved = float(np.abs(step).max() / max(float(np.abs(out).max()), 1e-300))
            if moved <= 1e-12 or moved >= 0.5 * last:
                break
            last = moved
        return np.asarray(out, dtype=complex), step


def pattern_digest(n: int, *clean: Any) -> bytes:
    """A digest of the sparsity patterns of the canonical sparse matrices ``clean`` of
    order ``n`` (their index dtypes, ``indptr`` and ``indices``): the key of work that
    depends on the patterns alone (this module's pencils, the overdamped count's
    symbolic analyses)."""
    h = hashlib.blake2b(repr((n, [A.indices.dtype.str for A in clean])).encode(),
                        digest_size=16)
    for A in clean:
        h.update(np.ascontiguousarray(A.indptr, dtype=np.int64).tobytes())
        h.update(b"|")
        h.update(np.ascontiguousarray(A.indices, dtype=np.int64).tobytes())
        h.update(b"/")
    return h.digest()


def _pattern(mats: list[Any], clean: list[Any], n: int) -> tuple[NDArray[np.intp], ...]:
    """The common CSC pattern of ``mats`` (rows, column pointers), the same entries as
    CSR (columns, row pointers, their CSC positions) and the positions of each of
    ``clean``'s entries (``mats`` without duplicates or zeros) in it."""
    union = sp.csc_array(sum((abs(A) for A in mats[1:]), abs(mats[0])))
    union.sort_indices()

    def keys(A: Any) -> NDArray[np.int64]:  # column-major positions: CSC order
        cols = np.repeat(np.arange(n, dtype=np.int64), np.diff(A.indptr))
        return np.asarray(cols * n + A.indices)

    at = keys(union)
    where = [np.searchsorted(at, keys(A)).astype(np.intp) for A in clean]
    # the CSR order of the same entries: their CSC positions carried through tocsr
    csr = sp.csc_array((np.arange(at.size, dtype=float), union.indices, union.indptr),
                       shape=(n, n)).tocsr()
    csr.sort_indices()
    return (union.indices.astype(np.intp), union.indptr.astype(np.intp),
            csr.indices.astype(np.intp), csr.indptr.astype(np.intp),
            csr.data.astype(np.intp), *where)
