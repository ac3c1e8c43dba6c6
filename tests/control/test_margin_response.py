"""The frequency response behind the disk margin (control.laws.margins._response).

Independent reference: ``C (i w I - A)^-1 B`` solved frequency by frequency with
``numpy.linalg.solve``. The modal form sums ``n`` terms of size up to ``cond(V)`` times
the response, so the two agree to about ``cond(V) n eps``: 1e-10 relative for this
well-conditioned random system (``cond(V)`` about 10 to 100).
"""

from __future__ import annotations

import numpy as np

from wheeliso.control.laws.margins import _response


def test_response_is_the_resolvent_solved_at_each_frequency():
    rng = np.random.default_rng(7)
    n, m, p = 12, 3, 2  # inputs and outputs of different counts: the axes cannot swap
    A = rng.standard_normal((n, n)) - 4.0 * np.eye(n)
    B, C = rng.standard_normal((n, m)), rng.standard_normal((p, n))
    w = np.geomspace(0.1, 100.0, 37)
    got = _response(A, B, C, w)
    want = np.array([C @ np.linalg.solve(1j * x * np.eye(n) - A, B) for x in w])
    assert got.shape == (w.size, p, m)
    assert np.abs(got - want).max() <= 1e-10 * np.abs(want).max()
