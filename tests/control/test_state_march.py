"""The time march of :func:`wheeliso.control.laws.time_response.state_response` against
the recurrence written out step by step (``X[k+1] = Phi X[k] + G0 u[k] + G1 (u[k+1] -
u[k])``, the zoh/foh discretisation of the same module): the same doubles, bit for bit,
while an input acts (from a state holding negative zeros too); the input-free steps (the
free response the harmonic signals start from, a pulse's tail), taken a block of powers
of ``Phi`` at a time, within round-off of the stepwise recurrence and of the exact
``expm(A t_k) x0``. Physics of the march: tests/control/test_time_response*.py."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from wheeliso.control.laws.time_response import discretise, state_response


def _stepwise(A, B, C, D, t, U, x0, method):
    Phi, G0, G1 = discretise(A, B, float(t[1] - t[0]), method=method)
    dU = np.diff(U, axis=0)
    X = np.zeros((t.size, A.shape[0]))
    X[0] = x0
    for k in range(t.size - 1):
        X[k + 1] = Phi @ X[k] + G0 @ U[k] + G1 @ dU[k]
    return X, X @ C.T + U @ D.T


@pytest.mark.parametrize("method", ["zoh", "foh"])
def test_march_is_the_stepwise_recurrence_bit_for_bit(method):
    rng = np.random.default_rng(3)
    n, m, p = 12, 3, 4
    K = rng.standard_normal((n // 2, n // 2))
    K = K @ K.T + n * np.eye(n // 2)
    A = np.block([[np.zeros((n // 2, n // 2)), np.eye(n // 2)], [-K, -0.05 * np.eye(n // 2)]])
    B, C, D = rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m))
    t = np.arange(400) * 1e-3
    U = rng.standard_normal((t.size, m))
    x0 = -np.where(np.arange(n) % 3 == 0, 0.0, rng.standard_normal(n))  # -0.0 entries
    X, Y = state_response(A, B, C, D, t, U, x0=x0, method=method)
    X_ref, Y_ref = _stepwise(A, B, C, D, t, U, x0, method)
    assert np.all(np.isfinite(X)) and np.abs(X).max() > 1e-3
    np.testing.assert_array_equal(X.view(np.int64), X_ref.view(np.int64))
    np.testing.assert_array_equal(Y.view(np.int64), Y_ref.view(np.int64))


def _lightly_damped(n=16, zeta=1e-3, seed=5):
    """``X' = A X`` of ``n / 2`` modes of 5-80 Hz at damping ``zeta``, mixed by a random
    congruence (non-normal ``A``), with an input matrix."""
    rng = np.random.default_rng(seed)
    h = n // 2
    w = 2 * np.pi * np.linspace(5.0, 80.0, h)
    T = rng.standard_normal((h, h)) + 3 * np.eye(h)
    K, Cm = T @ np.diag(w**2) @ np.linalg.inv(T), T @ np.diag(2 * zeta * w) @ np.linalg.inv(T)
    A = np.block([[np.zeros((h, h)), np.eye(h)], [-K, -Cm]])
    return A, rng.standard_normal((n, 2)), rng


@pytest.mark.parametrize("pulse_steps", [0, 4])
def test_free_steps_within_round_off_of_the_stepwise_and_exact_solutions(pulse_steps):
    """A free response (``pulse_steps = 0``, from a random state) and a 4-step pulse
    from rest, 3000 steps of 1 ms (many blocks and a partial last one): the blocked march
    equals the stepwise recurrence while the pulse acts and stays within 1e-12 of the
    largest state after it (measured 5e-14: both accumulate round-off over the steps, the
    powers of ``Phi`` add ``~ FREE_BLOCK eps``), and both within 2e-12 of the exact
    solution ``expm(A (t_k - t_p)) X[p]`` (scipy's ``expm``, a different computation of
    the flow; measured 2.4e-13 for both)."""
    A, B, rng = _lightly_damped()
    n = A.shape[0]
    C, D = np.eye(n), np.zeros((n, 2))
    t = np.arange(3001) * 1e-3
    U = np.zeros((t.size, 2))
    U[:pulse_steps] = rng.standard_normal(2)
    x0 = rng.standard_normal(n) if pulse_steps == 0 else np.zeros(n)
    X, _ = state_response(A, B, C, D, t, U, x0=x0, method="zoh")
    X_ref, _ = _stepwise(A, B, C, D, t, U, x0, "zoh")
    p = pulse_steps
    np.testing.assert_array_equal(X[:p + 1], X_ref[:p + 1])
    scale = np.abs(X_ref).max()
    assert scale > 0 and np.abs(X - X_ref).max() <= 1e-12 * scale
    k = np.arange(p, t.size, 250)
    exact = np.array([scipy.linalg.expm(A * (t[i] - t[p])) @ X_ref[p] for i in k])
    assert np.abs(X[k] - exact).max() <= 2e-12 * scale
    assert np.abs(X_ref[k] - exact).max() <= 2e-12 * scale


@pytest.mark.parametrize("steps", [1, 2, 31, 32, 33, 64, 65, 100])
def test_every_state_of_a_free_march_is_marched_whatever_the_block_count(steps):
    """Free responses of fewer steps than a block, exactly one or two blocks and a block
    and a bit (``FREE_BLOCK = 32``): every state, the last included, within round-off
    of the stepwise recurrence (1e-12 of the largest, the bound above; a state left out
    is zero, off by the whole state)."""
    A, B, rng = _lightly_damped()
    n = A.shape[0]
    t = np.arange(steps + 1) * 1e-3
    x0 = rng.standard_normal(n)
    U = np.zeros((t.size, 2))
    X, _ = state_response(A, B, np.eye(n), np.zeros((n, 2)), t, U, x0=x0)
    X_ref, _ = _stepwise(A, B, np.eye(n), np.zeros((n, 2)), t, U, x0, "zoh")
    assert np.all(np.abs(X_ref[1:]).max(axis=1) > 0)
    assert np.abs(X - X_ref).max() <= 1e-12 * np.abs(X_ref).max()
