"""modal._eig_distinct (each distinct matrix of a stack solved once) against
numpy.linalg.eig of the whole stack, the call it replaces where a Campbell has no speed
term: the same eigenvalues and eigenvectors to the bit, and the same dtypes."""

from __future__ import annotations

import numpy as np

from wheeliso import reduced_model, zhou_li_2012
from wheeliso.analysis import modal as md


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(
        np.ascontiguousarray(a).view(np.uint8), np.ascontiguousarray(b).view(np.uint8))


def test_a_stack_with_repeats_and_signed_zeros_is_solved_as_in_one_call() -> None:
    rng = np.random.default_rng(3)
    A0, A1 = rng.standard_normal((2, 6, 6))
    A0[0, 1] = 0.0
    signed = A0.copy()
    signed[0, 1] = -0.0  # other bytes: its own solve
    stack = np.stack([A0, A1, A0, signed, A1, A0])
    lam, vec = md._eig_distinct(stack)
    want_lam, want_vec = np.linalg.eig(stack)
    assert _same(lam, want_lam) and _same(vec, want_vec)


def test_a_stack_of_real_spectra_stays_real() -> None:
    S = np.diag([1.0, 2.0, 3.0])
    stack = np.stack([S, S, 2 * S])
    lam, vec = md._eig_distinct(stack)
    want_lam, want_vec = np.linalg.eig(stack)
    assert _same(lam, want_lam) and _same(vec, want_vec) and lam.dtype == np.float64


def test_the_row_solver_of_a_system_without_gyroscopics_is_the_stack_solved_whole() -> None:
    # the reduced Zhou & Li model without G1: every speed's matrix equals the one at rest
    # but for signs of zeros (negative speeds); the solver's modes are those of one eig of
    # the whole stack, as before the distinct solves
    d = zhou_li_2012()
    plain = reduced_model(d.wheel, d.support).without_gyroscopics()
    w = np.linspace(-300.0, 300.0, 41)
    A0, dA = md.state_line(plain.dense())
    assert not dA.any()
    A = np.multiply(w[:, None, None], dA[None])
    A += A0
    lam, vec = md._eig_distinct(A)
    assert len({a.tobytes() for a in A}) < w.size  # repeats: solved fewer times
    want_lam, want_vec = np.linalg.eig(A)
    assert _same(lam, want_lam) and _same(vec, want_vec)
    got = md.row_solver(plain)(w)
    assert got[0].shape == (w.size, plain.n_dofs)
    assert np.array_equal(got[0][-2], got[0][-1])  # two positive speeds: one matrix


def test_an_empty_stack_is_solved_as_in_one_call() -> None:
    # no speeds: numpy.linalg.eig of a (0, n, n) stack returns (0, n) and (0, n, n); the
    # distinct solves did the same before the indices of an empty list were floats
    lam, vec = md._eig_distinct(np.zeros((0, 4, 4)))
    want_lam, want_vec = np.linalg.eig(np.zeros((0, 4, 4)))
    assert _same(lam, want_lam) and _same(vec, want_vec)


def test_the_row_solver_without_gyroscopics_at_no_speeds_is_empty_as_with_them() -> None:
    # the expected shapes are those of the same model with its gyroscopic term (plain eig)
    d = zhou_li_2012()
    model = reduced_model(d.wheel, d.support)
    want = md.row_solver(model)([])
    got = md.row_solver(model.without_gyroscopics())([])
    assert [g.shape for g in got] == [w.shape for w in want] == [
        (0, 6), (0, 6, 6), (0, 6, 6), (0,)]


def test_matrices_that_differ_past_their_first_row_or_in_a_sign_are_distinct() -> None:
    # the key is the whole matrix, bit for bit: a change in the last row only, or one
    # entry's sign only, is another matrix with other eigenvalues
    rng = np.random.default_rng(5)
    A = rng.standard_normal((5, 5))
    last = A.copy()
    last[-1, -1] += 1.0
    sign = A.copy()
    sign[2, 3] = -sign[2, 3]
    stack = np.stack([A, last, sign, A])
    lam, vec = md._eig_distinct(stack)
    want_lam, want_vec = np.linalg.eig(stack)
    assert _same(lam, want_lam) and _same(vec, want_vec)
    assert not np.array_equal(np.sort_complex(lam[0]), np.sort_complex(lam[1]))
    assert not np.array_equal(np.sort_complex(lam[0]), np.sort_complex(lam[2]))
