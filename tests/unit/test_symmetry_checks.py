"""The symmetry checks of ``SecondOrderSystem.build`` (models/system_checks.py): ``M`` and
``K`` symmetric, ``G1`` skew-symmetric, each to ``symmetry_rtol`` of its largest entry,
dense or sparse; and the largest absolute entry they read, which for a CSR or CSC
matrix without duplicates is read from its stored entries (the reference: scipy's own
``abs(a).max()``, which makes ``abs(a)`` and reduces it with the implicit zeros)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.sparse as sp

from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.models.system_checks import _abs_max


def _cases() -> list[Any]:
    rng = np.random.default_rng(3)
    a = sp.random(30, 30, density=0.2, random_state=4, format="csr") - 0.5 * sp.eye(30)
    unsorted = sp.csr_matrix((np.array([-2.0, 1.5, 3.0]), np.array([2, 0, 0]),
                              np.array([0, 2, 3, 3])), shape=(3, 3))  # not canonical
    return [a, a.tocsc(), sp.csr_array(a), a.tocoo(), unsorted, sp.csr_matrix((4, 4)),
            sp.csr_matrix(np.array([[0.0, -0.0], [0.0, 0.0]])), a.toarray(),
            rng.standard_normal((5, 5)), np.zeros((0, 0))]


@pytest.mark.parametrize("a", _cases())
def test_the_largest_absolute_entry_is_scipys(a: Any) -> None:
    want = float(abs(a).max()) if np.prod(a.shape) else 0.0
    assert _abs_max(a) == want


def test_a_matrix_not_in_canonical_form_is_read_by_scipy() -> None:
    unsorted = _cases()[4]
    assert not unsorted.has_canonical_format and _abs_max(unsorted) == 3.0



def test_the_largest_entry_in_size_may_be_negative_and_duplicates_are_summed() -> None:
    # closed form: |-4| is the largest; the two stored 2 and -2 at (0, 0) are one entry 0
    negative = sp.csr_matrix(np.array([[0.5, -4.0], [0.0, 1.0]]))
    assert negative.has_canonical_format and _abs_max(negative) == 4.0
    assert _abs_max(negative.tocsc()) == 4.0
    twice = sp.csr_matrix((np.array([2.0, -2.0, 1.0]), np.array([0, 0, 1]),
                           np.array([0, 2, 3])), shape=(2, 2))
    assert not twice.has_canonical_format and _abs_max(twice) == 1.0

def _chain(n: int = 6, sparse: bool = False) -> dict[str, Any]:
    K = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    M = np.eye(n)
    G = np.zeros((n, n))
    G[0, 1], G[1, 0] = 1.0, -1.0
    mats = {"M": M, "K": K, "G1": G}
    return {k: sp.csr_array(v) for k, v in mats.items()} if sparse else mats


@pytest.mark.parametrize("sparse", [False, True])
@pytest.mark.parametrize(("name", "i", "j"), [("M", 2, 3), ("K", 0, 1), ("G1", 0, 1)])
def test_a_matrix_off_its_symmetry_is_refused(sparse: bool, name: str, i: int, j: int
                                              ) -> None:
    mats = _chain()
    mats[name] = mats[name].copy()
    mats[name][i, j] += 1e-6 * np.abs(mats[name]).max()  # 1e-6 > symmetry_rtol = 1e-9
    if sparse:
        mats = {k: sp.csr_array(v) for k, v in mats.items()}
    what = "G1 must be skew-symmetric" if name == "G1" else f"{name} must be symmetric"
    with pytest.raises(InputError, match=f"^{what}$"):
        SecondOrderSystem.build(C=np.zeros((6, 6)), dofs=[f"d{k}" for k in range(6)], **mats)


@pytest.mark.parametrize("sparse", [False, True])
def test_round_off_within_the_tolerance_passes(sparse: bool) -> None:
    mats = _chain()
    mats["K"] = mats["K"].copy()
    mats["K"][0, 1] += 1e-12  # 5e-13 of the largest entry (2), below 1e-9
    if sparse:
        mats = {k: sp.csr_array(v) for k, v in mats.items()}
    s = SecondOrderSystem.build(C=np.zeros((6, 6)), dofs=[f"d{k}" for k in range(6)], **mats)
    assert s.n_dofs == 6
