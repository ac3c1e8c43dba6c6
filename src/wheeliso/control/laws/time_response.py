"""Time responses of a second-order system, exact for LTI systems (Zhou & Li 2012 Figs. 11-15).

The state ``X = [q, q']`` of the spine's first-order form (``state_matrices(speed)``) is
advanced with the matrix exponential of the augmented matrix (Van Loan 1978)::

    zoh:  X[k+1] = Phi X[k] + Gamma0 u[k]                       Phi = expm(A dt)
    foh:  X[k+1] = Phi X[k] + Gamma0 u[k] + Gamma1 (u[k+1] - u[k])

which is the exact solution when ``u`` is held constant (``"zoh"``) or varies linearly
(``"foh"``) between samples; there is no truncation error in time. A smooth input (the
imbalance harmonics of Eqs. 1-5) is then represented to ``O(dt^2)`` by ``"foh"``. A
rectangular impulse (1 N for 1 ms, Figs. 14-15) is exact with ``"zoh"`` when its
duration is a whole number of steps.

:func:`harmonic_steady_state` gives the complex steady amplitudes for a harmonic input
directly (the steady state of Figs. 11-13 and the gain study of Fig. 16).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.response import harmonic_response
from wheeliso.errors import InputError, check_finite
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = [
    "TimeResponse",
    "lti_response",
    "input_array",
    "harmonic_steady_state",
    "discretise",
    "state_response",
]


@dataclass(frozen=True, eq=False)
class TimeResponse:
    """Sampled response: ``outputs`` (len(t), p) named ``output_names``; ``states``
    (len(t), 2n) with ``X = [q, q']``."""

    t: FloatArray
    outputs: FloatArray
    states: FloatArray
    output_names: tuple[str, ...]
    dof_names: tuple[str, ...]
    speed: float

    def output(self, name: str) -> FloatArray:
        """The output called ``name`` over time."""
        if name not in self.output_names:
            raise InputError(f"unknown output {name!r}; available: {', '.join(self.output_names)}")
        return self.outputs[:, self.output_names.index(name)]

    def dof(self, name: str) -> FloatArray:
        """The generalised coordinate called ``name`` over time."""
        if name not in self.dof_names:
            raise InputError(f"unknown dof {name!r}; available: {', '.join(self.dof_names)}")
        return self.states[:, self.dof_names.index(name)]


def input_array(
    system: SecondOrderSystem, t: ArrayLike, signals: Mapping[str, ArrayLike]
) -> FloatArray:
    """Input samples (len(t), m) from named signals; inputs not named are zero."""
    tt = np.asarray(t, dtype=float)
    u = np.zeros((tt.size, system.n_inputs))
    for name, values in signals.items():
        v = np.broadcast_to(np.asarray(values, dtype=float), tt.shape)
        u[:, system.input_index(name)] = v
    return u


def discretise(
    A: ArrayLike, B: ArrayLike, dt: float, *, method: str = "zoh"
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(Phi, Gamma0, Gamma1)`` of the exact zoh/foh update (``Gamma1 = 0`` for zoh)."""
    Am, Bm = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n, m = Bm.shape
    if method == "zoh":
        E = np.zeros((n + m, n + m))
        E[:n, :n], E[:n, n:] = Am, Bm
        F = scipy.linalg.expm(E * dt)
        return F[:n, :n], F[:n, n:], np.zeros((n, m))
    if method == "foh":
        E = np.zeros((n + 2 * m, n + 2 * m))
        E[:n, :n], E[:n, n:n + m] = Am, Bm
        E[n:n + m, n + m:] = np.eye(m) / dt
        F = scipy.linalg.expm(E * dt)
        return F[:n, :n], F[:n, n:n + m], F[:n, n + m:]
    raise InputError(f"method must be 'zoh' or 'foh', got {method!r}")


def lti_response(
    system: SecondOrderSystem,
    t: ArrayLike,
    speed: float,
    *,
    u: ArrayLike | Mapping[str, ArrayLike] | None = None,
    x0: ArrayLike | None = None,
    method: str = "zoh",
) -> TimeResponse:
    """Response of ``system`` at spin ``speed`` [rad/s] on the uniform time grid ``t`` [s].

    Parameters
    ----------
    u : array (len(t), m), mapping of input name to samples, or None
        Input samples ``u(t_k)`` (e.g. imbalance forces at node 1); None: free response.
        With ``"zoh"`` the sample ``u[k]`` is held on ``[t_k, t_k+1)``.
    x0 : array (2n,), optional
        Initial state ``[q(0), q'(0)]``; zero by default (Eq. 24).
    method : {"zoh", "foh"}
    """
    tt = _time_grid(t)
    A, B, C, D = system.state_matrices(check_finite("speed", speed))
    U = _input_samples(system.inputs, tt, B.shape[1], u)
    X, Y = state_response(A, B, C, D, tt, U, x0=x0, method=method)
    return TimeResponse(t=tt, outputs=Y, states=X, output_names=system.outputs,
                        dof_names=system.dofs, speed=float(speed))


def _time_grid(t: ArrayLike) -> FloatArray:
    tt = np.asarray(t, dtype=float)
    if tt.ndim != 1 or tt.size < 2:
        raise InputError(f"t must be a 1-D array of at least 2 times, got shape {tt.shape}")
    dt = tt[1] - tt[0]
    if not dt > 0 or np.abs(np.diff(tt) - dt).max() > 1e-9 * max(abs(tt[-1]), dt):
        raise InputError("t must be increasing and uniformly spaced (exact discretisation)")
    return tt


def _input_samples(
    names: tuple[str, ...], t: FloatArray, m: int,
    u: ArrayLike | Mapping[str, ArrayLike] | None,
) -> FloatArray:
    """Input samples (len(t), m): zero, from named signals, or an array checked for shape."""
    if u is None:
        return np.zeros((t.size, m))
    if isinstance(u, Mapping):
        U = np.zeros((t.size, m))
        for name, values in u.items():
            if name not in names:
                raise InputError(f"unknown input {name!r}; available: {', '.join(names)}")
            U[:, names.index(name)] = np.broadcast_to(np.asarray(values, dtype=float), t.shape)
        return U
    U = np.asarray(u, dtype=float)
    U = U.reshape(-1, 1) if U.ndim == 1 else U
    if U.shape != (t.size, m):
        raise InputError(f"u must have shape ({t.size}, {m}), got {U.shape}")
    return U


def state_response(
    A: ArrayLike,
    B: ArrayLike,
    C: ArrayLike,
    D: ArrayLike,
    t: ArrayLike,
    u: ArrayLike | None = None,
    *,
    x0: ArrayLike | None = None,
    method: str = "zoh",
) -> tuple[FloatArray, FloatArray]:
    """States ``X`` (len(t), n) and outputs ``Y`` (len(t), p) of ``X' = A X + B u``,
    ``y = C X + D u`` on the uniform grid ``t`` [s], exact for zoh/foh inputs.

    The first-order core of :func:`lti_response`, shared with closed loops that carry
    states of their own (:class:`~wheeliso.control.laws.law.ClosedLoop`).
    """
    tt = _time_grid(t)
    Am, Bm = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    Cm, Dm = np.asarray(C, dtype=float), np.asarray(D, dtype=float)
    n2, m = Bm.shape
    U = _input_samples((), tt, m, None if u is None else np.asarray(u, dtype=float))
    X = np.zeros((tt.size, n2))
    if x0 is not None:
        x = np.asarray(x0, dtype=float).reshape(-1)
        if x.size != n2:
            raise InputError(f"x0 must hold {n2} values (the state), got {x.size}")
        X[0] = x
    Phi, G0, G1 = discretise(Am, Bm, float(tt[1] - tt[0]), method=method)
    _march(X, Phi, *_input_terms(G0, G1, U))
    Y = X @ Cm.T + U @ Dm.T
    return X, Y


def _input_terms(G0: FloatArray, G1: FloatArray,
                 U: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``G0 U[k]`` and ``G1 (U[k+1] - U[k])`` of every step (rows), each the same
    matrix-vector product as one step's (a stack of them); with no input, one row each,
    the same for every step."""
    dU = np.diff(U, axis=0)
    if not U.any():
        return G0 @ U[0], G1 @ dU[0]
    return np.matmul(G0, U[:-1, :, None])[..., 0], np.matmul(G1, dU[:, :, None])[..., 0]


def _march(X: FloatArray, Phi: FloatArray, P0: FloatArray, P1: FloatArray) -> None:
    """``X[k+1] = Phi X[k] + P0[k] + P1[k]`` in place (``P0``, ``P1`` one row for all
    steps when 1-D: no input, both zero). The steps up to the last one with an input are
    taken one by one in that order of operations; the input-free rest (all of a free
    response, the tail of a pulse) by :func:`_free_march`."""
    mm, add = np.matmul, np.add
    if P0.ndim == 1:  # no input: P0 = P1 = 0 (_input_terms)
        forced = 0
    else:
        busy = np.flatnonzero(P0.any(axis=1) | P1.any(axis=1))
        forced = int(busy[-1]) + 1 if busy.size else 0
    for k in range(forced):
        nxt = X[k + 1]
        mm(Phi, X[k], out=nxt)
        add(nxt, P0[k], out=nxt)
        add(nxt, P1[k], out=nxt)
    _free_march(X[forced:], Phi)


#: Steps of one block of :func:`_free_march`.
FREE_BLOCK = 32


def _free_march(X: FloatArray, Phi: FloatArray) -> None:
    """``X[k+1] = Phi X[k]`` in place, :data:`FREE_BLOCK` (``b``) steps at a time: each
    block's first state takes the block before's by one product with ``Phi^b``, then the
    states between, ``Phi^1 .. Phi^(b-1)`` times the first states of all blocks, come
    from one matrix-matrix product (the same ``n^2`` operations per step as step by step,
    in BLAS-3 instead of a matrix-vector product per block). The rounding differs from
    step-by-step products by that of the powers, ``~ b eps`` relative
    (tests/control/test_state_march.py bounds both against the exact ``expm(A t_k) x0``)."""
    steps = X.shape[0] - 1
    if steps <= 0:
        return
    n, b = Phi.shape[0], min(FREE_BLOCK, steps)
    powers = np.empty((b, n, n))
    powers[0] = Phi
    for i in range(1, b):
        np.matmul(Phi, powers[i - 1], out=powers[i])
    firsts = np.arange(0, steps, b)  # each block's first state; the block's others follow
    for k in range(b, steps + 1, b):  # the next block's first state (or the last state)
        np.matmul(powers[b - 1], X[k - b], out=X[k])
    if b > 1:
        inner = (X[firsts] @ powers[:b - 1].reshape((b - 1) * n, n).T).reshape(
            firsts.size, b - 1, n)
        full = steps // b  # blocks of b steps: their b - 1 states between
        X[(firsts[:full, None] + np.arange(1, b)).ravel()] = inner[:full].reshape(-1, n)
        m = steps - full * b
        if m:  # a last, shorter block: all its m states from the products
            X[full * b + 1:] = inner[full, :m]


def harmonic_steady_state(
    system: SecondOrderSystem,
    speed: float,
    omega: float,
    amplitudes: ArrayLike | Mapping[str, complex],
) -> NDArray[np.complex128]:
    """Complex output amplitudes ``Y`` for ``u(t) = Re(U exp(i omega t))``.

    ``Y = (Cd + i w Cv - w^2 Ca) (K - w^2 M + i w (C + Omega G1))^-1 B U``; the output is
    ``Re(Y exp(i omega t))`` and its steady amplitude ``|Y|``. For the imbalance of
    Zhou & Li Eqs. (1)-(5) at ``omega = Omega``: ``U_Fx = Us Omega^2``,
    ``U_Fy = -1j Us Omega^2`` (the sine lags the cosine).
    """
    w = check_finite("omega", omega)
    if isinstance(amplitudes, Mapping):
        Uc = np.zeros(system.n_inputs, dtype=complex)
        for name, val in amplitudes.items():
            Uc[system.input_index(name)] = complex(val)
    else:
        Uc = np.asarray(amplitudes, dtype=complex).reshape(-1)
        if Uc.size != system.n_inputs:
            raise InputError(f"amplitudes must hold {system.n_inputs} values, got {Uc.size}")
    resp = harmonic_response(system, [check_finite("speed", speed)], Uc[None, :],
                             frequencies=[w])
    return resp.outputs[0]
