"""``basis_vectors.residual_blocks`` (models/basis_vectors.py) applies ``K^-1 M`` only to a
block that another block follows: one solve per block after the first, none after the
last (it used to solve once more, for a block it did not make; each candidate basis of a
check paid it). On the paper's platform (Zhou & Li 2012, 462 dofs), each block ``k + 1``
lies in the span of the modes, the blocks before and ``K^-1 M`` of block ``k``, solved here
by scipy's ``spsolve`` (independent of the set's factorisation), and a sequence continued
from its first blocks (``made``, as ``ModeSet.blocks`` does) is the sequence made at once.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from wheeliso.models.basis_vectors import residual_blocks
from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline.stages import design_model


@pytest.fixture(scope="module")
def modes() -> Any:
    return mode_set(design_model(zhou_li_2012_platform()), 10)


def _counted(modes: Any) -> tuple[Any, list[int]]:
    calls: list[int] = []
    solve = modes.stiffness.solve

    def counted(b: Any) -> Any:
        calls.append(np.shape(b)[-1])
        return solve(b)

    return replace(modes.stiffness, solve=counted), calls


@pytest.mark.parametrize("k", [1, 2, 3])
def test_one_solve_per_block_after_the_first(modes, k) -> None:
    st, calls = _counted(modes)
    got = residual_blocks(modes.system, modes.phi, st, modes.static(), k)
    assert len(got) == k and len(calls) == k - 1


def test_each_block_is_k_inverse_m_of_the_one_before(modes) -> None:
    s = modes.system
    blocks = residual_blocks(s, modes.phi, modes.stiffness, modes.static(), 3)
    K = s.K.tocsc()
    for i in (1, 2):
        target = spla.spsolve(K, np.asarray(s.M @ blocks[i - 1]))
        basis = np.hstack([modes.phi, *blocks[:i + 1]])
        coef, *_ = np.linalg.lstsq(basis, target, rcond=None)
        # the span holds it to the round-off of the solves (1e-8 of its size, with room)
        assert np.linalg.norm(basis @ coef - target) <= 1e-8 * np.linalg.norm(target)


def test_a_continued_sequence_is_the_one_made_at_once(modes) -> None:
    s, st = modes.system, modes.stiffness
    first = residual_blocks(s, modes.phi, st, modes.static(), 2)
    counted, calls = _counted(modes)
    more = residual_blocks(s, modes.phi, counted, modes.static(), 3, first)
    whole = residual_blocks(s, modes.phi, st, modes.static(), 3)
    assert len(calls) == 1  # the third block's solve only
    assert all(np.array_equal(a, b) for a, b in zip(more, whole, strict=True))
