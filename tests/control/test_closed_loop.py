"""Closed-loop velocity feedback (Zhou & Li 2012, Eqs. 24-29)."""

from __future__ import annotations

import numpy as np
import pytest
from piezo_cantilever_model import piezo_cantilever

from wheeliso.control.laws.closed_loop import (
    check_stability,
    closed_loop,
    closed_loop_state_space,
    damping_ratios,
)
from wheeliso.control.piezo.loops import FeedbackLoops, gain_matrix, with_rayleigh_damping
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem


def _one_dof(m=2.0, k=800.0):
    return SecondOrderSystem.build(
        M=[[m]], K=[[k]], dofs=["x"], B=[[1.0]], inputs=["F"], Cd=[[1.0]], outputs=["x"]
    )


def test_one_dof_feedback_damping_ratio_closed_form():
    # Sensor s = 0.5 V s/m, actuator a = -2 N/V: C_c = -a Gc s = Gc; damping ratio of
    # m x'' + c x' + k x = 0 is c / (2 sqrt(k m)) (textbook) = Eq. (29) from eigenvalues.
    m, k, Gc = 2.0, 800.0, 10.0
    loops = FeedbackLoops(np.array([[0.5]]), np.array([[-2.0]]), ("p",))
    cl = closed_loop(_one_dof(m, k), loops, Gc)
    assert cl.C[0, 0] == pytest.approx(Gc)
    md = damping_ratios(cl, 0.0)
    assert md.damping_ratios[0] == pytest.approx(Gc / (2 * np.sqrt(k * m)), rel=1e-12)
    wn = np.sqrt(k / m)
    assert md.frequencies_hz[0] == pytest.approx(
        wn * np.sqrt(1 - (Gc / (2 * np.sqrt(k * m))) ** 2) / (2 * np.pi), rel=1e-12
    )
    assert cl.outputs == ("x", "Vs_p", "Va_p")


def test_piezo_cantilever_feedback_adds_damping_to_every_mode():
    sys, loops = piezo_cantilever()
    # The paper's aa = bb = 1e-4 (section 4.3.2) overdamps the kHz modes of a 50 mm beam;
    # bb = 1e-7 keeps all 8 modes underdamped. Gain 1 keeps them underdamped after control.
    sys = with_rayleigh_damping(sys, 1e-4, 1e-7)
    before = damping_ratios(sys, 0.0)
    after = damping_ratios(closed_loop(sys, loops, 1.0), 0.0)
    assert before.eigenvalues.size == after.eigenvalues.size == 8
    np.testing.assert_allclose(after.frequencies_hz[:2], before.frequencies_hz[:2], rtol=1e-3)
    assert np.all(after.damping_ratios > before.damping_ratios)
    Cc = closed_loop(sys, loops, 100.0).C - sys.C
    assert np.linalg.eigvalsh(0.5 * (Cc + Cc.T)).min() > -1e-12 * abs(Cc).max()
    # gain 0 is the open loop
    np.testing.assert_allclose(closed_loop(sys, loops, 0.0).C, sys.C)


def test_common_and_independent_loops():
    _, loops = piezo_cantilever(n_el=3)
    H = gain_matrix(loops, 5.0, groups="common")
    np.testing.assert_array_equal(H, 5.0 * np.ones((3, 3)))
    H = gain_matrix(loops, [1.0, 2.0], groups=[[0, 2], [1]])
    np.testing.assert_array_equal(H, [[1, 0, 1], [0, 2, 0], [1, 0, 1]])
    np.testing.assert_array_equal(gain_matrix(loops, [1, 2, 3]), np.diag([1.0, 2, 3]))
    with pytest.raises(InputError, match="groups"):
        gain_matrix(loops, 1.0, groups=[[0, 0]])
    with pytest.raises(InputError, match="gain"):
        gain_matrix(loops, [1.0, 2.0])


def test_state_space_named_and_dc_gain():
    # Static tip compliance of the cantilever = 1 / K-condensed; control adds only damping,
    # so the DC gain F_tip -> w_tip is unchanged: equal to the static solve.
    sys, loops = piezo_cantilever()
    ss = closed_loop_state_space(sys, loops, 50.0, 0.0, outputs=["w_tip", "Vs_e0", "Va_e3"])
    assert list(ss.input_labels) == ["F_tip"]
    assert list(ss.output_labels) == ["w_tip", "Vs_e0", "Va_e3"]
    static = np.linalg.solve(sys.K, sys.B)[:, 0] @ sys.Cd[0]
    # DC gain D - C A^-1 B by a direct solve: python-control's dcgain() evaluates the
    # transfer function through slycot where installed, which leaves ~1e-6 of round-off
    # on a channel that is exactly zero at DC
    dc = (ss.D - ss.C @ np.linalg.solve(ss.A, ss.B))[:, 0]
    assert dc[0] == pytest.approx(static, rel=1e-9)
    assert dc[1] == pytest.approx(0.0, abs=1e-12)  # velocity sensor: no DC


def test_gyroscopic_speed_enters_state_space():
    # Isotropic rotor x, y: M = m I, K = k I, G1 = [[0, J], [-J, 0]]: eigenfrequencies
    # w = sqrt(k/m + (J W / 2m)^2) +- J W / (2m) (textbook, e.g. Genta 2005).
    m, k, J, W = 1.0, 100.0, 0.5, 20.0
    sys = SecondOrderSystem.build(M=np.eye(2) * m, K=np.eye(2) * k, dofs=["x", "y"],
                                  G1=[[0.0, J], [-J, 0.0]])
    loops = FeedbackLoops(np.zeros((1, 2)), np.zeros((2, 1)), ("none",))
    ss = closed_loop_state_space(sys, loops, 0.0, W)
    w = np.sort(np.abs(np.linalg.eigvals(ss.A).imag))[::2]
    h = J * W / (2 * m)
    np.testing.assert_allclose(w, [np.sqrt(k / m + h**2) - h, np.sqrt(k / m + h**2) + h])


def test_destabilising_gain_is_named():
    sys, loops = piezo_cantilever()
    sys = with_rayleigh_damping(sys, 1e-4, 1e-7)
    res = check_stability(sys, loops, [0.0, 10.0, 200.0], 0.0)
    assert res.stable.all()
    with pytest.raises(InputError, match=r"gain = -50 destabilises"):
        check_stability(sys, loops, [0.0, -50.0], 0.0)
    with pytest.warns(UserWarning, match="gain = -50"):
        res = check_stability(sys, loops, [-50.0], 0.0, action="warn")
    assert not res.stable[0]


def test_loops_must_match_system():
    loops = FeedbackLoops(np.zeros((1, 3)), np.zeros((3, 1)), ("a",))
    with pytest.raises(InputError, match="3 dofs"):
        closed_loop(_one_dof(), loops, 1.0)
    with pytest.raises(InputError, match="S_v"):
        FeedbackLoops(np.zeros((1, 3)), np.zeros((2, 1)), ("a",))
