"""``models.damped.modes_of_the_lowest`` on a diagonal system whose modes are the unit
vectors (M = I, K = diag(omega^2), C = diag(2 zeta omega)): each mode's damped frequency
is the closed form ``omega sqrt(1 - zeta^2)`` below critical damping and none at or above
it (its roots are real), so how many of the lowest modes the ``n`` lowest damped
frequencies come from is read off by hand."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wheeliso.models.damped import modes_of_the_lowest

F_HZ = np.array([100.0, 200, 300, 400, 500, 600, 700, 800, 3100, 3200])
# light damping, then a mode at zeta 0.98 (damped 3100 sqrt(1 - 0.98^2) = 616.9 Hz) and
# one past critical (1.005: real roots, no damped frequency; a complex form of its roots
# would read 3200 sqrt(1.005^2 - 1) = 320.4 Hz)
ZETA = np.array([0.01] * 8 + [0.98, 1.005])


def _system() -> tuple[SimpleNamespace, np.ndarray, np.ndarray]:
    w = 2 * np.pi * F_HZ
    return SimpleNamespace(C=np.diag(2 * ZETA * w)), w**2, np.eye(w.size)


@pytest.mark.parametrize("n, expected", [
    (6, 6),   # 100 .. 600 Hz: the six lowest modes
    (7, 9),   # then 616.9 Hz, the ninth mode's (the overdamped tenth has none)
    (9, 9),   # 700, 800 Hz: still the nine lowest
    (10, 0),  # only nine modes oscillate: fewer than n
])
def test_the_lowest_damped_frequencies_come_from_the_modes_read_by_hand(n, expected):
    system, w2, phi = _system()
    assert modes_of_the_lowest(system, w2, phi, n) == expected  # type: ignore[arg-type]
