"""A count that meets one nearly overdamped mode above a mode set (models/overdamped.py,
``beyond_the_modes``) on a system whose eigenvalues are known in closed form: ``K``
diagonal and ``M = I`` (sparse), so the ``omega^2`` are ``K``'s diagonal, and the damping
exactly Rayleigh's, ``C = aa M + bb K``. The damped frequency at rest is the closed form
``omega sqrt(1 - zeta^2)``, ``zeta = aa / (2 omega) + bb omega / 2``."""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from wheeliso.models.overdamped import OVERDAMPED, beyond_the_modes
from wheeliso.models.system import SecondOrderSystem

AA, BB = 1e-4, 1e-4  # Rayleigh's pair [1/s], [s]: 2 / bb = 2e4 rad/s
W = np.array([1000.0, 1500.0, 2000.0, 2500.0, 19960.0, 30000.0])  # rad/s


def _damped(w: float) -> float:
    zeta = AA / (2 * w) + BB * w / 2
    return w * math.sqrt(max(1 - zeta * zeta, 0.0))


def _system() -> SecondOrderSystem:
    K = sp.diags(W * W, format="csc")
    M = sp.identity(W.size, format="csc")
    return SecondOrderSystem.build(M=M, K=K, C=AA * M + BB * K,
                                   dofs=[f"x{i}" for i in range(W.size)])


def test_one_mode_between_the_shifts_above_the_set_is_counted() -> None:
    hi = (OVERDAMPED + math.sqrt(OVERDAMPED**2 - AA * BB)) / BB  # zeta = 0.999
    top = _damped(W[1])  # the 2nd lowest damped frequency of the set's four
    # 19960 rad/s: below the 0.999 point and damped below the set's 2nd frequency, so
    # among the two lowest; the falling branch meets ``top`` above the set's top mode
    assert W[4] < hi < W[5] and _damped(W[4]) < top
    assert _damped(W[3]) > top
    got = beyond_the_modes(_system(), W[:4] ** 2, 2, (AA, BB))
    # one mode beyond the four, five below the 0.999 point (the diagonal, closed form)
    assert got is not None and (got.count, got.needed) == (1, 5)


def test_a_set_missing_one_of_its_modes_still_counts_the_one_above() -> None:
    # the set (as a shift-invert that missed 1500 rad/s would give) is not the lowest
    # three: five lie below the 0.999 point, four below the lower shift, one between
    got = beyond_the_modes(_system(), W[[0, 2, 3]] ** 2, 2, (AA, BB))
    assert got is not None and (got.count, got.needed) == (1, 5)
