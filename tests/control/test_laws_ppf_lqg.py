"""PPF, LQG, H2 and the margins on small systems with closed-form answers.

Sources of the expected numbers:
* PPF: the double-pole tuning derived in wheeliso/control/laws/ppf.py (characteristic
  polynomial matched term by term): both closed-loop pairs at the mode's frequency with
  damping sqrt(g / (1 - g)) / 2; checked here on the eigenvalues of the assembled loop.
* LQR: the algebraic Riccati equation of x'' + w^2 x = u with cost q1 x^2 + q2 x'^2 + r u^2
  solved by hand (the 2x2 ARE in closed form): k1 = sqrt(w^4 + q1/r) - w^2,
  k2 = sqrt(q2/r - 2 w^2 + 2 sqrt(w^4 + q1/r)) (at w = 0 the double integrator's
  k1 = sqrt(q1/r), k2 = sqrt(q2/r + 2 sqrt(q1/r)): the textbook case).
* H2 (SLICOT SB10HD) against LQG (lqr + lqe): the same cost and noise, so the same
  controller up to a state transformation: equal closed-loop eigenvalues.
* Disk margins: Seiler, Packard & Gahinet (2020): L = k/s gives |S - 1/2| = 1/2 at every
  frequency, alpha = 2; a constant L = k gives alpha = 2 (1 + k) / |1 - k|.
* Phase margin of L = b / (s + c): crossover at w = sqrt(b^2 - c^2), PM = 180 - atan(w / c).
"""

from __future__ import annotations

import sys
from types import SimpleNamespace

import numpy as np
import pytest

from wheeliso.control.laws.h2 import H2_UNAVAILABLE, H2Design, h2_available
from wheeliso.control.laws.law import VelocityFeedback, plant_state_space
from wheeliso.control.laws.lqg import LQGDesign, lqg_controller, lqg_problem, noise_rms
from wheeliso.control.laws.margins import (
    disk_gain_phase,
    disk_margin,
    disk_margin_from_sensitivity,
    loop_margins,
)
from wheeliso.control.laws.ppf import PPFDesign, ppf_tuning, static_gain_limit
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.compare import compare_laws
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012 import zhou_li_2012

INPUTS = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
OUTPUTS = ["Fx_out", "Fy_out", "Fz_out"]


def oscillator(m: float = 2.0, k: float = 50.0, c: float = 0.0, sign: float = -1.0):
    """One dof, one collocated pair (sensor s = 1, actuator b = sign * 0.5)."""
    sys1 = SecondOrderSystem.build(M=[[m]], K=[[k]], C=[[c]], dofs=["x"],
                                   B=np.zeros((1, 6)), inputs=INPUTS,
                                   Cd=np.ones((3, 1)), outputs=OUTPUTS)
    return sys1, FeedbackLoops(np.array([[1.0]]), np.array([[sign * 0.5]]), ("p",))


@pytest.mark.parametrize("g", [0.05, 0.3, 0.6])
@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_ppf_double_pole_tuning_on_one_mode(g, sign):
    system, loops = oscillator(sign=sign)
    w = np.sqrt(50.0 / 2.0)
    law = PPFDesign(gain=g).design(system, loops, 0.0)
    lam = law.close(system, loops, 0.0).eigenvalues()
    zeta = 0.5 * np.sqrt(g / (1 - g))
    want = w * (-zeta + 1j * np.sqrt(1 - zeta**2))
    upper = lam[lam.imag > 0]
    # a double pole: the two roots of a perturbed double root split by ~sqrt(eps)
    assert np.allclose(upper, want, rtol=1e-6, atol=1e-6 * w)
    t = ppf_tuning(g)
    assert t.closed_loop_damping == pytest.approx(zeta, rel=1e-12)


def test_ppf_filter_frequency_override_moves_the_poles_and_bad_gain_is_refused():
    system, loops = oscillator()
    tuned = PPFDesign(gain=0.3).design(system, loops, 0.0).close(system, loops, 0.0)
    other = PPFDesign(gain=0.3, frequency_hz=2.0).design(system, loops, 0.0)
    assert not np.allclose(np.sort_complex(tuned.eigenvalues()),
                           np.sort_complex(other.close(system, loops, 0.0).eigenvalues()))
    with pytest.raises(InputError, match=r"control\.ppf\.gain = 1: .*\(0, 1\)"):
        PPFDesign(gain=1.0)


def test_ppf_static_gain_limit_closed_form():
    # K - G P > 0 with P = sigma b s = 0.5: G_max = k / 0.5
    system, loops = oscillator(k=50.0)
    assert static_gain_limit(system, loops, np.array([-1.0])) == pytest.approx(100.0)


def two_modes(w1: float = 3.0, w2: float = 1.0, a: float = 2.0, b: float = 1.5,
              c: float = 0.7):
    """Two decoupled unit masses (w1, w2), actuators B_a = I, sensors V_s = q';
    forces at O: Fx = a x1, Fy = c x1', Fz = b x2; noise inputs Fx -> x1, Fy -> x2."""
    B = np.zeros((2, 6))
    B[0, 0] = B[1, 1] = 1.0
    Cd = np.array([[a, 0.0], [0.0, 0.0], [0.0, b]])
    Cv = np.array([[0.0, 0.0], [c, 0.0], [0.0, 0.0]])
    system = SecondOrderSystem.build(M=np.eye(2), K=np.diag([w1**2, w2**2]), dofs=["x1", "x2"],
                                     B=B, inputs=INPUTS, Cd=Cd, Cv=Cv, outputs=OUTPUTS)
    return system, FeedbackLoops(np.eye(2), np.eye(2), ("p1", "p2"))


def lqr_closed_form(w, q1, q2, r):
    k1 = np.sqrt(w**4 + q1 / r) - w**2
    return k1, np.sqrt(q2 / r - 2 * w**2 + 2 * np.sqrt(w**4 + q1 / r))


def test_lqr_gain_against_the_hand_solved_riccati_equation():
    a, b, c, rho = 2.0, 1.5, 0.7, 0.1
    system, loops = two_modes(a=a, b=b, c=c)
    d = LQGDesign(force_weight=1.0, voltage_weight=rho, n_modes=2)
    law = lqg_controller(lqg_problem(plant_state_space(system, loops, 0.0), d), d)
    K = -law.C_k  # V_a = -K x_hat; states [x1, x2, x1', x2']
    k11, k12 = lqr_closed_form(3.0, a**2, c**2, rho)  # oscillator, weights a^2, c^2
    k21, k22 = lqr_closed_form(1.0, b**2, 0.0, rho)   # oscillator 2, weight b^2 on x2
    assert K == pytest.approx(np.array([[k11, 0, k12, 0], [0, k21, 0, k22]]), abs=1e-9)


def test_h2_synthesis_equals_lqg_and_noise_rms_matches_the_h2_norm():
    import control

    system, loops = two_modes()
    d = LQGDesign(voltage_weight=0.1, sensor_noise=0.01, n_modes=2)
    lqg = d.design(system, loops, 0.0)
    h2 = H2Design(voltage_weight=0.1, sensor_noise=0.01, n_modes=2).design(system, loops, 0.0)
    e1 = np.sort_complex(lqg.close(system, loops, 0.0).eigenvalues())
    e2 = np.sort_complex(h2.close(system, loops, 0.0).eigenvalues())
    assert e1 == pytest.approx(e2, rel=1e-6, abs=1e-8)
    # RMS of Fx from white sensor noise of intensity V: sqrt(V) ||T_{n -> Fx}||_2
    closed = lqg.close(system, loops, 0.0)
    A, C = closed.A, closed.C
    Bn = np.vstack([np.zeros((4, 2)), lqg.B_k])
    T = control.ss(A, Bn, C[[0]], np.zeros((1, 2)))
    rms = noise_rms(system, loops, lqg, 0.0, 0.01)
    assert rms["Fx_out"] == pytest.approx(np.sqrt(0.01) * control.norm(T, p=2), rel=1e-8)


def test_h2_is_skipped_with_a_message_without_slycot(monkeypatch):
    monkeypatch.setitem(sys.modules, "slycot", None)  # import slycot -> ImportError
    assert h2_available() == H2_UNAVAILABLE
    system, loops = two_modes()
    res = SimpleNamespace(modal_system=system, modal_loops=loops, speed=2.0,
                          critical_piezo=SimpleNamespace(speed=2.0))
    cmp = compare_laws(res, [H2Design(n_modes=2)], [0.5, 2.0], zhou_li_2012().wheel)
    assert cmp.laws == () and cmp.skipped == (("h2", H2_UNAVAILABLE),)
    with pytest.raises(InputError, match="slycot is not installed"):
        H2Design(n_modes=2).design(system, loops, 0.0)


def test_disk_margin_closed_forms():
    w = np.geomspace(1e-3, 1e3, 400)
    s = 1j * w
    k = 3.0
    S = (s / (s + k))[:, None, None]
    assert disk_margin_from_sensitivity(S)[0] == pytest.approx(2.0, rel=1e-9)
    for kk in (0.2, 0.5, 4.0):
        S = np.full((w.size, 1, 1), 1 / (1 + kk), dtype=complex)
        alpha = disk_margin_from_sensitivity(S)[0]
        assert alpha == pytest.approx(2 * (1 + kk) / abs(1 - kk), rel=1e-12)
    # alpha = 1: gains (1/3, 3) and phase 2 atan(1/2) = 53.13 deg (Seiler et al. 2020)
    gm, pm = disk_gain_phase(1.0)
    assert gm == pytest.approx(20 * np.log10(3.0)) and pm == pytest.approx(53.1301, abs=1e-4)


def test_loop_phase_margin_of_a_first_order_loop():
    # 1 dof, K = 0, C = c, velocity sensor and feedback: L = beta / (s + c),
    # beta = Gc * 0.5 (m = 1): crossover at sqrt(beta^2 - c^2)
    system = SecondOrderSystem.build(M=[[1.0]], K=[[0.0]], C=[[0.4]], dofs=["x"],
                                     B=np.zeros((1, 6)), inputs=INPUTS,
                                     Cd=np.ones((3, 1)), outputs=OUTPUTS)
    loops = FeedbackLoops(np.array([[1.0]]), np.array([[-0.5]]), ("p",))
    law = VelocityFeedback(6.0)
    beta, c = 3.0, 0.4
    wc = np.sqrt(beta**2 - c**2)
    (m,) = loop_margins(system, loops, law, 0.0)
    # the crossover is refined on the exact response (no spline): to round-off
    assert m.phase_margin_deg == pytest.approx(180 - np.degrees(np.arctan(wc / c)), rel=1e-9)
    assert m.gain_margin_dB == np.inf


def test_disk_margin_of_a_collocated_rate_loop_is_two():
    # L = beta s / (s^2 + c s + k) is positive real: |S - 1/2| <= 1/2, = 1/2 at w = 0
    # and w -> inf, so alpha = 2 (gain margin infinite, phase margin 90 deg)
    system, loops = oscillator(m=1.0, k=25.0, c=0.1)
    dm = disk_margin(system, loops, VelocityFeedback(4.0), 0.0)
    assert dm.alpha == pytest.approx(2.0, rel=1e-3) and dm.gain_margin_dB == np.inf
    # a destabilising gain (positive feedback, Gc < 0 beyond the damping) has no margin
    assert disk_margin(system, loops, VelocityFeedback(-1.0), 0.0).alpha == 0.0
