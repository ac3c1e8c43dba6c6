"""The record ``carrying`` hands on (models/overdamped.py, ``Carried``): reused as it is
only for the same count and damping (another Rayleigh pair is counted again), with the
caller's candidates, and ignored by ``modal_convergence`` for another system. On systems
whose eigenvalues are known in closed form: ``K`` diagonal, ``M = I`` (sparse), Rayleigh
damping ``C = aa M + bb K``, so the damped frequency at rest of each mode is
``omega sqrt(1 - zeta^2)``, ``zeta = aa / (2 omega) + bb omega / 2``."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.models.modal_basis import modal_convergence, mode_set
from wheeliso.models.overdamped import carrying
from wheeliso.models.system import SecondOrderSystem

AA = 1e-4  # [1/s]
HEAVY, LIGHT = 1e-4, 1e-6  # bb [s]: 2 / bb = 2e4 rad/s (19960 rad/s nearly overdamped)
W = np.array([1000.0, 1500.0, 2000.0, 2500.0, 19960.0] + [3e4 + 1e3 * i for i in range(7)])


def _system(w: np.ndarray, bb: float) -> SecondOrderSystem:
    K = sp.diags(w * w, format="csc")
    M = sp.identity(w.size, format="csc")
    return SecondOrderSystem.build(M=M, K=K, C=AA * M + bb * K,
                                   dofs=[f"x{i}" for i in range(w.size)])


def test_a_record_counted_with_another_pair_is_counted_again() -> None:
    modes = mode_set(_system(W, HEAVY), 4)
    # with bb = 1e-6 (not C's damping) nothing is counted beyond the four
    light = carrying(modes, 2, (AA, LIGHT), (2, 3, 4))
    assert light.modes is modes and light.rayleigh == (AA, LIGHT)
    # C's pair: 19960 rad/s is below the 0.999 point and among the two lowest damped
    # frequencies, the fifth mode (closed form): the set grows to the five
    heavy = carrying(light, 2, (AA, HEAVY), (2, 3, 4))
    assert heavy.modes.phi.shape[1] == 5 and heavy.candidates == (5,)


def test_a_record_for_the_same_count_takes_the_callers_candidates() -> None:
    modes = mode_set(_system(W, LIGHT), 4)
    record = carrying(modes, 2, None, (2, 3, 4))
    again = carrying(record, 2, None, (3,))
    assert again.modes is modes and again.candidates == (3,)


def test_modal_convergence_ignores_a_record_of_another_system() -> None:
    other = _system(W, LIGHT)
    record = carrying(mode_set(other, 4), 2, None, (3, 4))
    w = 1.1 * W  # another stiffness, the same pattern
    conv = modal_convergence(_system(w, LIGHT), [3, 4], [0.0], n_compare=2, modes=record)
    zeta = AA / (2 * w[:2]) + LIGHT * w[:2] / 2
    want = w[:2] * np.sqrt(1 - zeta**2) / (2 * np.pi)
    # the modes are the coordinates: every basis holding the two is exact (to round-off)
    assert np.allclose(conv.reference_hz[0], want, rtol=1e-9, atol=0)


def test_a_record_of_another_pair_is_counted_again_for_cs_own_damping() -> None:
    # None means C's damping (bb = 1e-4, read by rayleigh_of): a record counted with
    # bb = 1e-6 is no count of it, and C's pair grows the set to the five (closed form,
    # as above)
    modes = mode_set(_system(W, HEAVY), 4)
    light = carrying(modes, 2, (AA, LIGHT), (2, 3, 4))
    assert light.modes is modes
    own = carrying(light, 2, None, (2, 3, 4))
    assert own.modes.phi.shape[1] == 5 and own.candidates == (5,)
    assert own.rayleigh is not None and np.isclose(own.rayleigh[1], HEAVY, rtol=1e-9)


def test_a_record_for_another_count_is_counted_again() -> None:
    # C's pair (bb = 1e-4): the fifth mode's damped frequency at rest is 19960 sqrt(1 -
    # zeta^2) = 1262 rad/s (zeta = 0.998, closed form above), between the first (1000)
    # and the second (1500): the lowest one is in the four modes, the two lowest are not
    modes = mode_set(_system(W, HEAVY), 4)
    one = carrying(modes, 1, (AA, HEAVY), (2, 3, 4))
    assert one.modes is modes and one.candidates == (2, 3, 4) and one.n == 1
    two = carrying(one, 2, (AA, HEAVY), (2, 3, 4))  # a record of n = 1 is no count of 2
    assert two.modes.phi.shape[1] == 5 and two.candidates == (5,) and two.n == 2
