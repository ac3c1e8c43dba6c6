"""Exact LTI time responses against closed forms (single-dof oscillator)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from wheeliso.control.laws.time_response import harmonic_steady_state, lti_response
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem

M_, WN, ZETA = 2.0, 2 * np.pi * 5.0, 0.05
K_, C_ = M_ * WN**2, 2 * ZETA * WN * M_
WD = WN * np.sqrt(1 - ZETA**2)


def _osc():
    return SecondOrderSystem.build(
        M=[[M_]], K=[[K_]], C=[[C_]], dofs=["x"], B=[[1.0]], inputs=["F"],
        Cd=[[1.0], [0.0]], Cv=[[0.0], [C_]], outputs=["x", "F_damper"],
    )


def _decay(t):
    # free decay from x(0) = 1, x'(0) = 0 (textbook, e.g. Inman, Engineering Vibration)
    return np.exp(-ZETA * WN * t) * (np.cos(WD * t) + ZETA / np.sqrt(1 - ZETA**2) * np.sin(WD * t))


def test_free_decay_is_exact():
    t = np.linspace(0.0, 2.0, 2001)
    r = lti_response(_osc(), t, 0.0, x0=[1.0, 0.0])
    np.testing.assert_allclose(r.output("x"), _decay(t), atol=1e-12)
    assert r.dof("x")[0] == 1.0


@pytest.mark.parametrize("dt", [1e-4, 2.5e-4])
def test_rectangular_impulse_1N_1ms_is_exact(dt):
    # 1 N for 1 ms (Zhou & Li Figs. 14-15 load). Step response s(t) = (1 - decay(t)) / k;
    # pulse response x(t) = s(t) - s(t - T) H(t - T) (superposition, closed form).
    T = 1e-3
    t = np.arange(0.0, 1.0 + dt / 2, dt)
    u = (t < T - dt / 2).astype(float)  # zoh: u[k] held on [t_k, t_k+1)
    r = lti_response(_osc(), t, 0.0, u={"F": u})

    def s(tau):
        return np.where(tau >= 0, (1 - _decay(np.clip(tau, 0, None))) / K_, 0.0)

    exact = s(t) - s(t - T)
    np.testing.assert_allclose(r.output("x"), exact, atol=1e-12 * abs(exact).max() * 1e3)
    # short-pulse limit (T wn = 0.03): ideal impulse I = 1e-3 N s, x = I/(m wd) e^(-z wn t)
    # sin(wd t), first peak at wd t_p = atan(sqrt(1 - z^2) / z)
    tp = np.arctan(np.sqrt(1 - ZETA**2) / ZETA) / WD
    peak = 1e-3 / (M_ * WD) * np.exp(-ZETA * WN * tp) * np.sin(WD * tp)
    assert abs(r.output("x")).max() == pytest.approx(peak, rel=1e-3)


def test_harmonic_steady_state_amplitude():
    # F = F0 cos(w t): steady amplitude F0 / sqrt((k - m w^2)^2 + (c w)^2) (closed form).
    F0, w = 3.0, 2 * np.pi * 4.0
    X = F0 / np.hypot(K_ - M_ * w**2, C_ * w)
    Y = harmonic_steady_state(_osc(), 0.0, w, {"F": F0})
    assert abs(Y[0]) == pytest.approx(X, rel=1e-12)
    assert abs(Y[1]) == pytest.approx(C_ * w * X, rel=1e-12)
    # time response: after 20 s the transient has decayed by exp(-zeta wn 20) ~ 1e-14;
    # foh error O((w dt)^2 / 12) ~ 5e-5 for dt = 1e-3
    t = np.arange(0.0, 20.0, 1e-3)
    r = lti_response(_osc(), t, 0.0, u=F0 * np.cos(w * t), method="foh")
    tail = r.output("x")[t > 18.0]
    assert tail.max() == pytest.approx(X, rel=2e-4)
    np.testing.assert_allclose(tail, np.real(Y[0] * np.exp(1j * w * t[t > 18.0])),
                               atol=2e-4 * X)


def test_gyroscopic_response_matches_python_control():
    # Peer code: python-control forced_response on the same state space (zoh-held input
    # is not what it assumes, so compare a free response from an initial velocity).
    J, W = 0.5, 30.0
    sys = SecondOrderSystem.build(M=np.eye(2), K=100 * np.eye(2), C=0.2 * np.eye(2),
                                  G1=[[0.0, J], [-J, 0.0]], dofs=["x", "y"])
    t = np.linspace(0.0, 3.0, 3001)
    x0 = [0.0, 0.0, 1.0, 0.0]
    r = lti_response(sys, t, W, x0=x0)
    A, B, C, D = sys.state_matrices(W)
    ref = control.forced_response(control.ss(A, B, C, D), T=t, X0=x0)
    np.testing.assert_allclose(r.outputs.T, ref.outputs, atol=1e-10)
    assert abs(r.output("y")).max() > 0.1 * abs(r.output("x")).max()  # x excites y


def test_bad_time_grid_and_inputs():
    with pytest.raises(InputError, match="uniformly"):
        lti_response(_osc(), [0.0, 0.1, 0.3], 0.0)
    with pytest.raises(InputError, match="unknown input 'Fz'"):
        lti_response(_osc(), [0.0, 0.1], 0.0, u={"Fz": 1.0})
    with pytest.raises(InputError, match="method"):
        lti_response(_osc(), [0.0, 0.1], 0.0, method="rk4")
