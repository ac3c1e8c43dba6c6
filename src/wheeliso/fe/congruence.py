"""The constrained matrices ``T^T A T`` and the reactions at O as maps of ``A``'s entries.

Every design of a study's mesh has the same sparsity and the same constraint
transformation ``T`` (:func:`wheeliso.fe.model._constrained`); only the entries of the
assembled matrices change. The products :func:`wheeliso.fe.model._assembled` forms per
design, ``(T^T A T + (T^T A T)^T) / 2`` and ``-P (A[clamped] T)``, are then fixed linear
maps of ``A.data``: a :class:`_Product` holds, for ``C = L R`` of two CSR matrices, every
product ``L_ik R_kj`` as a pair of indices into the operands' entries and the entry of ``C``
it is added to, in the order scipy's ``csr_matmat`` adds them (row ``i`` of ``L`` in its
stored order, then row ``k`` of ``R``), so ``np.bincount``'s sequential sum gives each entry
of ``C`` to the last bit. Entries that come out exactly zero are dropped, as scipy drops
them. The plan is made once per (pattern of ``A``, ``T``) and kept (:data:`KEEP_PLANS`, up
to :data:`MAX_PLANNED_NNZ` entries of ``A``; larger matrices take scipy's products).

``A`` must be exactly symmetric (every matrix :mod:`wheeliso.fe.assembly` makes is): scipy
forms ``T^T A`` from ``A``'s CSC arrays, which are then its CSR arrays.
"""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

__all__ = ["congruence", "reactions", "KEEP_PLANS", "MAX_PLANNED_NNZ"]

IntArray = NDArray[np.intp]

#: Plans kept, the most recent (a mesh's ``K`` and ``M`` patterns, both products each).
KEEP_PLANS = 8
#: Largest ``A.nnz`` planned (about 10k dofs; a plan holds three indices per product).
MAX_PLANNED_NNZ = 500_000
_PLANS: dict[bytes, Any] = {}
_LOCK = threading.Lock()


@dataclass(frozen=True, eq=False)
class _Product:
    """``C = L R`` (CSR) as a map of ``L.data`` and ``R.data``: ``C.data[slot[p]] +=
    L.data[left[p]] * R.data[right[p]]`` in the order ``p``; ``indptr``, ``indices``: the
    pattern of ``C`` before its zeros are dropped (sorted)."""

    slot: IntArray
    left: IntArray
    right: IntArray
    indptr: IntArray
    indices: IntArray
    shape: tuple[int, int]

    def data(self, left: NDArray[np.float64], right: NDArray[np.float64]
             ) -> NDArray[np.float64]:
        """The entries of ``C`` on :attr:`indptr`, :attr:`indices`."""
        return np.asarray(np.bincount(self.slot, weights=left[self.left] * right[self.right],
                                      minlength=self.indices.size), dtype=np.float64)


def _plan(lp: IntArray, li: IntArray, rp: IntArray, ri: IntArray,
          shape: tuple[int, int]) -> _Product:
    """The :class:`_Product` of ``L`` (``lp``, ``li``) and ``R`` (``rp``, ``ri``)."""
    n_rows, n_cols = shape
    lp, li, rp, ri = (np.asarray(a, dtype=np.intp) for a in (lp, li, rp, ri))
    rows = np.repeat(np.arange(n_rows), np.diff(lp))
    counts = np.diff(rp)[li]  # the length of R's row k for every entry (i, k) of L
    left = np.repeat(np.arange(li.size), counts)
    ends = np.cumsum(counts)
    right = np.arange(int(ends[-1]) if ends.size else 0) - np.repeat(ends - counts, counts)
    right += np.repeat(rp[li], counts)
    keys, slot = np.unique(rows[left] * n_cols + ri[right], return_inverse=True)
    indptr = np.zeros(n_rows + 1, dtype=np.intp)
    np.cumsum(np.bincount(keys // n_cols, minlength=n_rows), out=indptr[1:])
    return _Product(slot.reshape(-1), left, right, indptr, keys % n_cols, shape)


def _csr(data: NDArray[np.float64], prod: _Product) -> sp.csr_array:
    """``prod``'s pattern with ``data``, its exact zeros dropped."""
    keep = data != 0.0
    rows = np.repeat(np.arange(prod.shape[0]), np.diff(prod.indptr))[keep]
    indptr = np.zeros(prod.shape[0] + 1, dtype=np.int32)
    np.cumsum(np.bincount(rows, minlength=prod.shape[0]), out=indptr[1:])
    return sp.csr_array((data[keep], prod.indices[keep].astype(np.int32), indptr),
                        shape=prod.shape)


def _key(what: str, A: Any, *others: Any) -> bytes:
    """A digest of ``A``'s pattern and the whole of ``others`` (the constraint
    transformation and the reactions' map: small, their entries enter the plan)."""
    h = hashlib.blake2b(what.encode(), digest_size=16)
    for M in (A, *others):
        h.update(np.asarray(M.shape, dtype=np.int64).tobytes())
        arrays = (M.indptr, M.indices) if M is A else (M.indptr, M.indices, M.data)
        for a in arrays:
            h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


def _kept(key: bytes, make: Any) -> Any:
    with _LOCK:
        plan = _PLANS.get(key)
    if plan is None:
        plan = make()
        with _LOCK:  # threads of one process share the store
            while len(_PLANS) >= KEEP_PLANS:
                del _PLANS[next(iter(_PLANS))]  # the oldest
            _PLANS[key] = plan
    return plan


def _plannable(A: Any) -> bool:
    return (isinstance(A, sp.csr_matrix | sp.csr_array) and A.nnz <= MAX_PLANNED_NNZ
            and A.has_sorted_indices and A.dtype == np.float64)


def _congruence_plan(A: Any, T: sp.csr_array
                     ) -> tuple[_Product, _Product, NDArray[np.float64], IntArray]:
    """The plans of ``Y = A T`` and ``R = T^T Y`` and the transpose map of ``R``'s
    (symmetric) pattern."""
    first = _plan(A.indptr, A.indices, T.indptr, T.indices, (A.shape[0], T.shape[1]))
    Tc = sp.csc_array(T)
    Tc.sort_indices()
    second = _plan(Tc.indptr, Tc.indices, first.indptr, first.indices,
                   (T.shape[1], T.shape[1]))
    n = T.shape[1]
    rows = np.repeat(np.arange(n), np.diff(second.indptr))
    keys = rows * n + second.indices
    flipped = second.indices * n + rows
    transpose = np.searchsorted(keys, flipped)
    if not np.array_equal(keys[np.minimum(transpose, keys.size - 1)], flipped):
        raise ValueError("the pattern of T^T A T is not symmetric")  # pragma: no cover
    return first, second, np.asarray(Tc.data, dtype=float), transpose


def congruence(A: Any, T: sp.csr_array) -> Any:
    """``(T^T A T + (T^T A T)^T) / 2`` as ``_symmetric(T.T @ A @ T)`` of
    :mod:`wheeliso.fe.model` gives it (CSR, the same entries to the bit)."""
    if not _plannable(A):
        sym = 0.5 * ((R := T.T @ A @ T) + R.T)
        return sp.csr_array(sym)
    first, second, tdata, transpose = _kept(_key("TtAT", A, T),
                                            lambda: _congruence_plan(A, T))
    r = second.data(tdata, first.data(A.data, T.data))
    return _csr((r + r[transpose]) * 0.5, second)


def _reaction_plan(A: Any, rows: IntArray, T: sp.csr_array, P: sp.csr_array
                   ) -> tuple[_Product, _Product, IntArray]:
    """The plans of ``Z = A[rows] T`` and ``W = P Z`` and where ``A[rows]``'s entries lie
    in ``A.data``."""
    starts, ends = A.indptr[rows], A.indptr[rows + 1]
    counts = ends - starts
    lp = np.zeros(rows.size + 1, dtype=np.intp)
    np.cumsum(counts, out=lp[1:])
    where = np.arange(int(lp[-1])) - np.repeat(lp[:-1], counts) + np.repeat(starts, counts)
    first = _plan(lp, A.indices[where], T.indptr, T.indices, (rows.size, T.shape[1]))
    second = _plan(P.indptr, P.indices, first.indptr, first.indices,
                   (P.shape[0], T.shape[1]))
    return first, second, where


def reactions(A: Any, rows: IntArray, T: sp.csr_array, P: sp.csr_array) -> NDArray[Any]:
    """``-(P @ (A[rows, :] @ T)).toarray()`` (dense, the same entries to the bit)."""
    if not _plannable(A) or not _plannable(P):
        return np.asarray(-(P @ (A[rows, :] @ T)).toarray())
    first, second, where = _kept(_key("PAT" + rows.tobytes().hex(), A, T, P),
                                 lambda: _reaction_plan(A, rows, T, P))
    w = second.data(P.data, first.data(A.data[where], T.data))
    out = np.zeros(second.shape)
    keep = w != 0.0
    r = np.repeat(np.arange(second.shape[0]), np.diff(second.indptr))
    out[r[keep], second.indices[keep]] = w[keep]
    return -out
