"""A study's per-design count (``study.fe_basis._carried``) refuses exactly where
``models.overdamped.carrying`` does on the other side of its limit, the model's dofs less
two (the limit ``min(REFERENCE_MAX_VECTORS - REFERENCE_BLOCKS x loads, n_dofs - 2)`` is
written in both modules; tests/fe/test_per_design_count.py covers its first term only).

The case: a chain of 14 unit masses between springs of 1e6 N/m (fixed at both ends), its
undamped frequencies ``omega_j = 2 sqrt(k / m) sin(j pi / 30)`` (closed form), damped
``C = bb K`` with ``2 / bb`` just above ``omega_j`` (``zeta = 0.999`` there, where the
count's upper point lies): the ``j`` lowest modes lie below it, so a basis carrying the
lowest damped frequency (that of the set's 3 modes, far below) takes ``j`` modes, and
the check verifies at most 12 (14 dofs less two; one load column leaves 237 of the
reference's vectors).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp

from carried_checks import grows_as_carrying, refuses_as_carrying
from wheeliso.models.modal_basis import mode_set
from wheeliso.models.system import SecondOrderSystem

N, STIFF = 14, 1.0e6  # masses, spring stiffness [N/m]
LIMIT = N - 2


def _chain(bb: float) -> SecondOrderSystem:
    K = sp.diags([2 * STIFF * np.ones(N), -STIFF * np.ones(N - 1), -STIFF * np.ones(N - 1)],
                 [0, 1, -1]).tocsr()
    M = sp.identity(N, format="csr")
    B = np.zeros((N, 1))
    B[0, 0] = 1.0
    return SecondOrderSystem(M=M, C=(bb * K).tocsr(), K=K, G1=sp.csr_matrix((N, N)),
                             dofs=[f"q{i}" for i in range(N)], B=B, inputs=["F"],
                             Cd=np.eye(1, N), Cv=np.zeros((1, N)), Ca=np.zeros((1, N)),
                             outputs=["y"], rotor_map=np.zeros((6, N)), name="chain")


@pytest.mark.parametrize("needed", [LIMIT, LIMIT + 1])
def test_the_count_refuses_where_carrying_does_at_the_dofs_limit(monkeypatch, needed
                                                                  ) -> None:
    omega = 2 * math.sqrt(STIFF) * math.sin(needed * math.pi / (2 * (N + 1)))
    pair = (0.0, 2 * 0.999 / (1.0005 * omega))  # 2 / bb between modes j and j + 1
    modes = mode_set(_chain(pair[1]), 3)
    if needed <= LIMIT:  # counted, none solved; carrying grows the set to it
        assert grows_as_carrying(monkeypatch, modes, 1, pair) == (needed,)
        return
    refusal = refuses_as_carrying(modes, 1, pair)
    assert f"verifies at most {LIMIT} (the model's {N} dofs less two)" in refusal
