"""Anti-windup of observer-based laws in the clipped run-up (control.anti_windup).

Independent references:
* the saturated closed loop of a one-mode plant and its LQG law written out by hand here
  (plant ``m x'' + c x' + k x = F cos(W t) + b sat(Va)``, observer
  ``xh' = A_k xh + B_k x' + B_va (sat(Va) - Va)``, ``Va = C_k xh``) and integrated with
  scipy's ``solve_ivp`` (DOP853, another method than the code's LSODA);
* a closed form: subtracting the observer's state equation ``xh' = A xh + B_va sat(Va) +
  L (z - S xh)`` from the plant's ``X' = A X + B u + B_va sat(Va)`` gives
  ``e' = (A - L S) e + B u`` for ``e = X - xh``: with anti-windup the estimation error
  does not depend on the voltage at all, so it is the same clipped as unclipped; without
  it the error equation gains ``-B_va (sat(Va) - Va)`` and the two differ;
* the exact response from rest (harmonic steady state plus matrix-exponential free
  response, control.responses.harmonic_signals) for the far-limit case.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wheeliso.control.laws.anti_windup import observer_windup
from wheeliso.control.laws.h2 import H2Design, h2_available
from wheeliso.control.laws.law import ClosedLoop, plant_state_space
from wheeliso.control.laws.lqg import LQGDesign
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.control.limits.clipped import clipped_run_up
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.responses import harmonic_signals
from wheeliso.disturbance import Harmonic, SpeedProfile
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012 import zhou_li_2012

WHEEL = zhou_li_2012().wheel
INPUTS = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
OUTPUTS = ["Fx_out", "Fy_out", "Fz_out"]
M, C, K, BA, F0 = 2.0, 0.2, 50.0, -0.5, 1.0
W = np.sqrt(K / M)  # excited at its resonance: the demand is largest there


@dataclass(frozen=True)
class Push:
    """``Fx = Re(F0 e^{i W t})``, the same amplitude at every speed (order 1)."""

    name: str = "push"
    description: str = "a harmonic push on Fx"

    def harmonics(self, wheel, speeds):
        return (Harmonic(1.0, {"Fx": np.full(np.size(speeds), F0, dtype=complex)}),)


def one_mode():
    """``m x'' + c x' + k x = Fx + b Va``, sensor ``Vs = x'``, outputs ``k x`` on Fx_out."""
    B = np.zeros((1, 6))
    B[0, 0] = 1.0
    s = SecondOrderSystem.build(M=[[M]], C=[[C]], K=[[K]], dofs=["x"], B=B, inputs=INPUTS,
                                Cd=[[K], [0.0], [0.0]], outputs=OUTPUTS)
    return s, FeedbackLoops(np.array([[1.0]]), np.array([[BA]]), ("p",))


@pytest.fixture(scope="module")
def lqg():
    system, loops = one_mode()
    # a cheap voltage: the law asks for much more than the limit below
    return system, loops, LQGDesign(voltage_weight=1e-6, sensor_noise=1e-4).design(
        system, loops, 0.0)


def _run(system, loops, law, limit, anti_windup=True, duration=6.0):
    return clipped_run_up(system, loops, law, WHEEL, [Push()], SpeedProfile.ramp(
        W, W, duration), limit, initial="rest", anti_windup=anti_windup)


def _by_hand(law, limit, t, anti_windup):
    """The saturated loop written out (module docstring); states [x, x', xh]."""
    A = np.array([[0.0, 1.0], [-K / M, -C / M]])
    b = np.array([0.0, BA / M])

    def rhs(tk, y):
        X, xh = y[:2], y[2:]
        va = float(law.C_k[0] @ xh)
        sat = min(max(va, -limit), limit)
        dX = A @ X + np.array([0.0, F0 * np.cos(W * tk) / M]) + b * sat
        dxh = law.A_k @ xh + law.B_k[:, 0] * X[1] + (b * (sat - va) if anti_windup else 0.0)
        return np.concatenate([dX, dxh])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(4), method="DOP853", t_eval=t,
                    rtol=1e-10, atol=1e-12)
    va = sol.y[2:].T @ law.C_k[0]
    return K * sol.y[0], np.clip(va, -limit, limit)


def test_lqg_is_an_observer_its_windup_map_is_the_actuator_column(lqg):
    system, loops, law = lqg
    p = plant_state_space(system, loops, 0.0)
    np.testing.assert_array_equal(law.B_w, p.B_va)
    cl = law.close(system, loops, 0.0)
    assert np.all(cl.B_windup[:2] == 0)
    np.testing.assert_array_equal(cl.B_windup[2:], p.B_va)
    # referred back through the gain: B_w / g
    np.testing.assert_allclose(law.with_gain(2.0).close(system, loops, 0.0).B_windup[2:],
                               p.B_va / 2.0, rtol=1e-15)
    assert law.with_gain(0.0).close(system, loops, 0.0).B_windup is None
    # a controller not in observer form is recognised as such
    assert observer_windup(p, law.A_k + 1e-3 * np.abs(law.A_k).max(), law.B_k, law.C_k,
                           law.D_k) is None
    # PPF's filters are driven by the sensor alone: nothing to wind up
    ppf = PPFDesign(gain=0.3).design(system, loops, 0.0)
    assert ppf.B_w is None and ppf.close(system, loops, 0.0).B_windup is None


@pytest.mark.skipif(h2_available() is not None, reason="slycot not installed")
def test_h2_controller_comes_in_observer_form():
    system, loops = one_mode()
    law = H2Design(voltage_weight=1e-6, sensor_noise=1e-4).design(system, loops, 0.0)
    np.testing.assert_array_equal(law.B_w, plant_state_space(system, loops, 0.0).B_va)


def test_far_limit_the_clipped_lqg_run_is_the_linear_one(lqg):
    system, loops, law = lqg
    sim = _run(system, loops, law, 1e9, duration=2.0)
    np.testing.assert_allclose(sim.clipped, sim.linear, rtol=0, atol=1e-12)
    assert sim.saturated_fraction == 0.0
    assert sim.anti_windup and sim.windup_map
    # and both are the exact response from rest of the linear closed loop
    exact = harmonic_signals(law.close(system, loops, W), sim.times, W, {"Fx": F0})["Fx_out"]
    np.testing.assert_allclose(sim.output("Fx_out"), exact, atol=1e-5 * np.abs(exact).max())


@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_clipped_lqg_matches_the_saturated_loop_written_by_hand(lqg):
    system, loops, law = lqg
    demand = np.abs(_run(system, loops, law, 1e9).va_linear).max()
    limit = 0.2 * demand
    for aw in (True, False):
        sim = _run(system, loops, law, limit, anti_windup=aw)
        assert sim.saturated_fraction > 0.3
        fx, va = _by_hand(law, limit, sim.times, aw)
        peak = np.abs(fx).max()
        np.testing.assert_allclose(sim.output("Fx_out"), fx, atol=1e-5 * peak)
        np.testing.assert_allclose(sim.va_applied[:, 0], va, atol=1e-5 * limit)
    # the two schemes are distinguishable here (the test above can tell them apart)
    other, _ = _by_hand(law, limit, sim.times, True)
    assert np.abs(sim.output("Fx_out") - other).max() > 1e-2 * peak


def test_with_anti_windup_the_estimation_error_ignores_the_clipping(lqg):
    system, loops, law = lqg
    limit = 0.2 * np.abs(_run(system, loops, law, 1e9).va_linear).max()
    errors = {}
    for aw in (True, False):
        sim = _run(system, loops, law, limit, anti_windup=aw)
        e_lin = sim.states_linear[:, :2] - sim.states_linear[:, 2:]
        e_clip = sim.states_clipped[:, :2] - sim.states_clipped[:, 2:]
        errors[aw] = np.abs(e_clip - e_lin).max(axis=0) / np.abs(e_lin).max(axis=0)
    assert np.all(errors[True] < 1e-5)  # e' = (A - L S) e + B u either way
    assert np.all(errors[False] > 0.1)  # the observer integrated a voltage never applied


def test_a_bad_windup_map_is_refused(lqg):
    system, loops, law = lqg
    cl = law.close(system, loops, 0.0)
    bad = np.ones_like(cl.B_windup)  # the plant's rows are the plant's B_va, not the law's
    with pytest.raises(InputError, match="B_windup"):
        ClosedLoop(cl.A, cl.B, cl.C, cl.D, cl.states, cl.inputs, cl.outputs, cl.speed,
                   cl.plant, B_windup=bad)
    with pytest.raises(InputError, match="B_w"):
        type(law)(law.A_k, law.B_k, law.C_k, law.D_k, B_w=np.ones((3, 1)))
    with pytest.raises(InputError, match="anti_windup"):
        _run(system, loops, law, 1.0, anti_windup="yes")  # type: ignore[arg-type]
