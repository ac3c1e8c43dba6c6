"""The clipped run-up's integrator (control.limits.clipped._integrate) on closed forms.

Independent references: a damped oscillator driven by ``cos(Omega t)`` from rest (steady
harmonic plus the free response fitted to the start) and a first-order loop whose
feedback voltage saturates (two exponentials joined where the voltage reaches the
limit). The integrator controls its local error to ``rtol`` (and ``atol``, here 1e-8 of
each state's size, as :data:`~wheeliso.control.limits.clipped.ATOL_RELATIVE` gives, or
``rtol`` of it when smaller); over these runs of a few time constants or periods the
global error stays within a multiple of it: the tests allow ``50 rtol`` of each state's
peak. Measured: LSODA 0.6-3.2 rtol at rtol 1e-7 and 1.1-23 rtol at 1e-9 (the oscillator's
phase error grows over its 6 forced periods), Radau 0.1-0.5 rtol.
"""

from __future__ import annotations

import numpy as np
import pytest

import wheeliso.control.limits.clipped as clipped
from wheeliso.control.limits.clipped import ATOL_RELATIVE, _integrate
from wheeliso.control.limits.clipped_model import ClippedModel
from wheeliso.errors import InputError

GLOBAL = 50.0  # the global error allowed, in units of rtol times the peak (docstring)


class _Inputs:
    """``one(t)``: no spin (the models have no speed terms) and the load ``u(t)``."""

    def __init__(self, u: object) -> None:
        self.u = u

    def one(self, tk: float) -> tuple[float, float, np.ndarray]:
        return 0.0, 0.0, np.atleast_1d(self.u(tk))  # type: ignore[operator]


def _model(A0: np.ndarray, B: np.ndarray, V0: np.ndarray, Bva: np.ndarray) -> ClippedModel:
    ns, k, m = A0.shape[0], V0.shape[0], B.shape[1]
    z = np.zeros((ns, ns))
    return ClippedModel(
        A0=A0, A1=z, Aa=z, B=B, C0=np.zeros((1, ns)), C1=np.zeros((1, ns)),
        Ca=np.zeros((1, ns)), D=np.zeros((1, m)), Dva=np.zeros((1, k)), V0=V0,
        V1=np.zeros((k, ns)), Vu=np.zeros((k, m)), Bva=Bva, Bwin=np.zeros((ns, k)),
        work=np.zeros((k, ns)), outputs=("x",))


W_N, ZETA, OMEGA = 2 * np.pi * 5.0, 0.05, 2 * np.pi * 3.0


def _oscillator() -> tuple[ClippedModel, _Inputs, np.ndarray, np.ndarray]:
    """``x'' + 2 zeta w x' + w^2 x = cos(Omega t)`` from rest; states ``[x, x']``."""
    A0 = np.array([[0.0, 1.0], [-W_N**2, -2 * ZETA * W_N]])
    mod = _model(A0, np.array([[0.0], [1.0]]), np.zeros((1, 2)), np.zeros((2, 1)))
    t = np.linspace(0.0, 2.0, 401)
    X = 1.0 / (W_N**2 - OMEGA**2 + 2j * ZETA * W_N * OMEGA)
    wd = W_N * np.sqrt(1 - ZETA**2)
    c1 = -X.real
    c2 = (OMEGA * X.imag + ZETA * W_N * c1) / wd
    decay = np.exp(-ZETA * W_N * t)
    x = (X * np.exp(1j * OMEGA * t)).real + decay * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    v = ((1j * OMEGA * X * np.exp(1j * OMEGA * t)).real - ZETA * W_N * (x - (X * np.exp(
        1j * OMEGA * t)).real) + decay * wd * (-c1 * np.sin(wd * t) + c2 * np.cos(wd * t)))
    return mod, _Inputs(lambda tk: np.cos(OMEGA * tk)), t, np.column_stack([x, v])


#: first-order loop: x' = -A x + BVA sat(Va) + U with Va = -G x, clipped at L
A, BVA, G, U, L = 1.0, 1.0, 9.0, 1.0, 0.5


def _first_order(limit: float) -> tuple[ClippedModel, _Inputs, np.ndarray, np.ndarray]:
    """The loop's model (``A0`` the linear closed loop ``-(A + BVA G)``), its constant load
    and the closed form: ``x = x1 (1 - exp(-k t))`` with ``k = A + BVA G``, ``x1 = U / k``
    until ``G x`` reaches ``L`` at ``t1``; then ``x = x2 + (L / G - x2) exp(-A (t - t1))``
    with ``x2 = (U - BVA L) / A`` (the feedback stuck at ``-L``)."""
    k = A + BVA * G
    mod = _model(np.array([[-k]]), np.array([[1.0]]), np.array([[-G]]), np.array([[BVA]]))
    t = np.linspace(0.0, 3.0, 301)
    x1 = U / k
    x = x1 * (1 - np.exp(-k * t))
    if np.isfinite(limit):
        t1 = -np.log(1 - limit / G / x1) / k
        x2 = (U - BVA * limit) / A
        late = t > t1
        x[late] = x2 + (limit / G - x2) * np.exp(-A * (t[late] - t1))
    return mod, _Inputs(lambda tk: U), t, x[:, None]


def _error(X: np.ndarray, want: np.ndarray) -> float:
    """Largest error of any state over the run, over that state's peak."""
    return float((np.abs(X - want).max(axis=0) / np.abs(want).max(axis=0)).max())


def _atol(want: np.ndarray, rtol: float = 1e-7) -> np.ndarray:
    """Per state, :data:`ATOL_RELATIVE` of its peak (the code's default), or ``rtol`` of
    it when that is smaller (else ``atol`` would govern the error)."""
    return min(ATOL_RELATIVE, rtol) * np.abs(want).max(axis=0)


@pytest.mark.parametrize("method", ["LSODA", "Radau"])
@pytest.mark.parametrize("rtol", [1e-7, 1e-9])
def test_damped_oscillator_within_a_multiple_of_rtol(method, rtol):
    mod, u, t, want = _oscillator()
    X, evals = _integrate(mod, u, t, np.zeros(2), float("inf"), method, rtol,  # type: ignore[arg-type]
                          _atol(want, rtol))
    assert X.shape == want.shape and evals > 0
    assert _error(X, want) < GLOBAL * rtol
    assert _error(X, want) > 0.0  # an integrator, not the closed form


@pytest.mark.parametrize("method", ["LSODA", "Radau"])
@pytest.mark.parametrize("limit", [L, float("inf")])
@pytest.mark.parametrize("rtol", [1e-7, 1e-9])
def test_saturated_first_order_loop_within_a_multiple_of_rtol(method, limit, rtol):
    mod, u, t, want = _first_order(limit)
    X, _ = _integrate(mod, u, t, np.zeros(1), limit, method, rtol, _atol(want, rtol))  # type: ignore[arg-type]
    assert _error(X, want) < GLOBAL * rtol
    if np.isfinite(limit):  # the clipping engaged: far from the linear loop's 1 / k
        assert abs(G * X[-1, 0]) > 5 * L


def test_the_evaluation_bound_stops_the_run(monkeypatch):
    monkeypatch.setattr(clipped, "MAX_SOLVER_EVALUATIONS", 30)
    mod, u, t, want = _oscillator()
    with pytest.raises(InputError, match="more than 30 solver evaluations "
                       r"\(MAX_SOLVER_EVALUATIONS\)"):
        _integrate(mod, u, t, np.zeros(2), float("inf"), "LSODA", 1e-7, _atol(want))  # type: ignore[arg-type]


def test_an_integration_failure_is_one_line():
    mod, u, t, want = _first_order(L)
    # ODEPACK refuses a negative absolute tolerance: its message, on one line
    with pytest.raises(InputError, match=r"^the clipped run-up failed to integrate: "
                       r"Illegal input[^\n]*$"):
        _integrate(mod, u, t, np.zeros(1), L, "LSODA", 1e-7, -_atol(want))  # type: ignore[arg-type]
    # a non-finite start runs through (ODEPACK does not check): refused afterwards
    with pytest.raises(InputError, match=r"non-finite states from t = 0 s"):
        _integrate(mod, u, t, np.array([np.nan]), L, "LSODA", 1e-7, _atol(want))  # type: ignore[arg-type]
