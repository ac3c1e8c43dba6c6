"""The inertia count of ``K - x M`` on one symbolic analysis (models/overdamped.py,
``Inertia``) and the second factorisation a count skips where no mode can lie between.

References: LAPACK's ``eigh`` of the dense ``(K, M)`` for the counts (independent of
QDLDL); a new ``qdldl.Solver`` on the same upper triangle for the pivots of a reused
analysis (``Solver.update`` keeps the ordering and the elimination tree, which depend on
the pattern alone, so the pivots must be those of a new solver to the bit); a 2-dof
system whose pivots are exact in binary for the zero pivot.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
import qdldl
import scipy.linalg as sla
import scipy.sparse as sp
from test_overdamped_beyond import _design

import wheeliso.models.overdamped as overdamped
from wheeliso.models.modal_basis import mode_set
from wheeliso.models.overdamped import Inertia, beyond_the_modes
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline.stages import design_model

RAYLEIGH = (1e-4, 1e-4)  # the example's aa [1/s], bb [s]


def _variant(thickness_change: float) -> Any:
    """The paper's platform (4 elements a segment, 462 dofs), its strips thicker by
    ``thickness_change`` [m]: another stiffness and mass on the same mesh."""
    d = zhou_li_2012_platform()
    pd = d.platform
    assert pd is not None
    pf: Any = pd.platform  # the paper's folded-beam platform
    p = replace(pf, thickness=pf.thickness + thickness_change)
    return design_model(replace(d, platform=replace(pd, platform=p)))


def _gap_shifts(w2: np.ndarray, hz: tuple[float, ...]) -> list[tuple[float, int]]:
    """Shifts mid-way in the widest gap of the eigenvalues near each frequency, with the
    count of eigenvalues below each (far from both neighbours: no round-off decides)."""
    out = []
    for f in hz:
        k = int(np.searchsorted(w2, (2 * np.pi * f) ** 2))
        near = np.arange(max(k - 3, 1), min(k + 4, w2.size))
        k = int(near[np.argmax((w2[near] - w2[near - 1]) / w2[near])])
        assert (w2[k] - w2[k - 1]) / w2[k] > 1e-6
        out.append((0.5 * (w2[k - 1] + w2[k]), k))
    return out


def _upper(system: Any, x: float) -> Any:
    """The upper triangle of ``S (K - x M) S`` as the count made it before the shared
    analysis (scipy's products, then the triangle)."""
    K = sp.csc_matrix(system.K)
    S = sp.diags(1.0 / np.sqrt(K.diagonal()))
    A = sp.csc_matrix(S @ (K - x * sp.csc_matrix(system.M)) @ S)
    A.sort_indices()
    return sp.triu(A, format="csc")


def test_variants_of_one_mesh_share_the_analysis_and_count_as_lapack() -> None:
    a, b = _variant(0.0), _variant(5e-5)
    first = Inertia(a.K, a.M)
    second = Inertia(b.K, b.M)
    assert second._analysis is first._analysis  # one pattern, one symbolic analysis
    for system, inertia in ((a, first), (b, second), (a, first)):
        w2 = sla.eigh(system.dense().K, system.dense().M, eigvals_only=True)
        for x, k in _gap_shifts(np.sort(w2), (300.0, 1500.0, 3170.0)):
            assert inertia.below(x) == k
            # the pivots of the update are a new solver's on the same matrix
            got = np.asarray(first._analysis.solver.factors()[1])
            new = np.asarray(qdldl.Solver(_upper(system, x), upper=True).factors()[1])
            assert np.array_equal(got, new)


def test_a_zero_pivot_gives_none_whether_new_or_updated() -> None:
    # K = [[2, 1], [1, 2]], M = I: eigenvalues 1 and 3. At x = 1 the scaled K - x M is
    # 0.5 everywhere, whose second pivot is 0.5 - 0.5 * 0.5 / 0.5 = 0 exactly in binary
    K = sp.csr_matrix(np.array([[2.0, 1.0], [1.0, 2.0]]))
    M = sp.identity(2, format="csr")
    assert Inertia(K, M).below(1.0) is None  # a new solver raises
    inertia = Inertia(K, M)
    assert [inertia.below(x) for x in (0.5, 1.0, 1.5, 1.0, 3.5)] == [0, None, 1, None, 2]


@pytest.fixture
def counted(monkeypatch) -> list[float]:
    shifts: list[float] = []
    real = overdamped.modes_below

    def counting(system: Any, x: float, *args: Any) -> Any:
        shifts.append(float(x))
        return real(system, x, *args)

    monkeypatch.setattr(overdamped, "modes_below", counting)
    return shifts


def test_no_second_count_where_no_mode_can_lie_between(counted) -> None:
    # the 7 long folds' grown set: its 41 modes are every mode below the 0.999 point
    # (LAPACK), and its top mode's damped frequency is the seventh lowest, so the falling
    # branch meets it at that mode: the lower shift is where round-off of the set's top
    # mode decides. With that mode a hair (1e-12) below, the lower shift is above the
    # set: one count at the 0.999 point finds the 41, all in the set, and none is beyond
    full = design_model(_design())
    w2 = sla.eigh(full.dense().K, full.dense().M, eigvals_only=True)
    hi = (0.999 + math.sqrt(0.999**2 - RAYLEIGH[0] * RAYLEIGH[1])) / RAYLEIGH[1]
    assert np.count_nonzero(w2 < hi * hi) == 41
    top = mode_set(full, 41).w2.copy()
    top[-1] *= 1 - 1e-12
    assert beyond_the_modes(full, top, 7, RAYLEIGH) is None
    assert counted == [pytest.approx(hi * hi, rel=1e-15)]
    counted.clear()
    # the 40 lowest: the 41st is beyond them, one count (the lower shift at the top mode)
    got = beyond_the_modes(full, mode_set(full, 40).w2, 7, RAYLEIGH)
    assert got is not None and (got.count, got.needed) == (1, 41) and len(counted) == 1
