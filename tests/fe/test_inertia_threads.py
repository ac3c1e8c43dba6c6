"""Counts of two systems of one pattern (models/overdamped.py, ``Inertia``: one shared
QDLDL solver, updated for each count) made at once in two threads: each thread's counts
are those of its own system (LAPACK's ``eigvalsh`` of the dense pencil), so no update
for one system is read by the other's count. The interpreter switches threads every
microsecond here, so that unguarded updates would interleave."""

from __future__ import annotations

import sys
import threading

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

import wheeliso.models.overdamped as overdamped
from wheeliso.models.overdamped import Inertia

N = 40


def _chain(scale: float) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    K = sp.diags([-np.ones(N - 1), scale * np.linspace(2.5, 4.0, N), -np.ones(N - 1)],
                 [-1, 0, 1], format="csc")
    return K, sp.identity(N, format="csc")


def test_two_threads_count_their_own_system(monkeypatch) -> None:
    monkeypatch.setattr(overdamped, "_ANALYSES", {})
    jobs = []
    for scale in (1.0, 3.0):
        K, M = _chain(scale)
        w2 = sla.eigvalsh(K.toarray(), M.toarray())
        shifts = 0.5 * (w2[:-1] + w2[1:])  # mid-way: k + 1 below the k-th
        jobs.append((Inertia(K, M), shifts, np.arange(1, N)))
    assert jobs[0][0]._analysis is jobs[1][0]._analysis  # one solver for both
    wrong: list[int] = []

    def run(inertia: Inertia, shifts: np.ndarray, want: np.ndarray) -> None:
        for _ in range(20):
            got = [inertia.below(float(x)) for x in shifts]
            wrong.extend(int(g != w) for g, w in zip(got, want, strict=True))

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        threads = [threading.Thread(target=run, args=job) for job in jobs]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(old)
    assert len(wrong) == 2 * 20 * (N - 1) and sum(wrong) == 0
