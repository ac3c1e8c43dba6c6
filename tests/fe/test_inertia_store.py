"""The store of symbolic analyses behind ``Inertia`` (models/overdamped.py): an analysis
is shared only by systems of the same patterns of ``K`` and ``M`` (one of another
pattern, even with the same entries per column, counts its own matrix), and the store
keeps the ``KEEP_ANALYSES`` most recent. Counts against LAPACK's ``eigvalsh`` of the
dense pencil (independent of QDLDL)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

import wheeliso.models.overdamped as overdamped
from wheeliso.models.overdamped import KEEP_ANALYSES, Inertia

N = 7


def _cyclic(step: int, seed: int) -> sp.csc_matrix:
    """A symmetric, diagonally dominant ``N x N`` matrix coupling ``i`` and ``i +- step``
    (mod ``N``): three entries in every column whatever ``step``, so the same ``indptr``."""
    rng = np.random.default_rng(seed)
    A = np.zeros((N, N))
    for i in range(N):
        c = rng.uniform(0.2, 1.0)
        A[i, (i + step) % N] = A[(i + step) % N, i] = -c
    A += np.diag(np.abs(A).sum(axis=1) + rng.uniform(0.5, 3.0, N))
    return sp.csc_matrix(A)


def _mass(kind: str) -> sp.csc_matrix:
    if kind == "lumped":
        return sp.diags(np.linspace(1.0, 2.0, N), format="csc")
    return sp.csc_matrix(np.diag(np.full(N, 2.0)) + np.diag(np.full(N - 1, 0.5), 1)
                         + np.diag(np.full(N - 1, 0.5), -1))


def _check(K: sp.csc_matrix, M: sp.csc_matrix) -> None:
    w2 = sla.eigvalsh(K.toarray(), M.toarray())  # ascending
    inertia = Inertia(K, M)
    for k in range(N + 1):  # mid-way between neighbours, below the lowest, above the top
        x = (w2[0] / 2 if k == 0 else 2 * w2[-1] if k == N
             else 0.5 * (w2[k - 1] + w2[k]))
        assert inertia.below(x) == k


@pytest.fixture
def store(monkeypatch) -> dict:
    fresh: dict = {}
    monkeypatch.setattr(overdamped, "_ANALYSES", fresh)
    return fresh


def test_same_entries_per_column_other_rows_is_another_analysis(store) -> None:
    a, b = _cyclic(1, 1), _cyclic(2, 2)  # the same indptr, other indices
    assert np.array_equal(a.indptr, b.indptr)
    M = _mass("lumped")
    for K in (a, b, a, b):
        _check(K, M)
    assert len(store) == 2


def test_same_stiffness_another_mass_pattern_is_another_analysis(store) -> None:
    K = _cyclic(1, 3)
    for kind in ("lumped", "consistent", "lumped", "consistent"):
        _check(K, _mass(kind))
    assert len(store) == 2


def test_the_store_keeps_the_most_recent_analyses(store) -> None:
    M = _mass("lumped")
    mats = [_cyclic(step, step) for step in (1, 2, 3)]
    made = [Inertia(K, M)._analysis for K in mats]
    assert len(store) == KEEP_ANALYSES == 2
    # the oldest (step 1) went; the two most recent are shared by a new count
    assert Inertia(mats[0], M)._analysis is not made[0]
    assert Inertia(mats[2], M)._analysis is made[2]


def test_duplicate_entries_count_as_their_sum(store) -> None:
    # each stored entry of K split in two halves in place: scipy's sum is the same matrix
    K = _cyclic(1, 5)
    twice = sp.csc_matrix((np.repeat(K.data / 2, 2), np.repeat(K.indices, 2), 2 * K.indptr),
                          shape=K.shape)
    assert not twice.has_canonical_format
    assert np.array_equal(twice.toarray(), K.toarray())
    _check(twice, _mass("consistent"))
