"""The closed loops over many speeds at once, and the margins' exact crossovers.

Sources of the expected numbers:
* batched eigenvalues and steady states (wheeliso/control/laws/speed_sweep.py): the same
  law closed at each speed by ``law.close`` and solved there alone, by scipy.linalg
  (``eigvals`` of one matrix, ``solve`` of one system): an independent path to the same
  numbers, equal to round-off (tolerances: a few hundred eps of the largest eigenvalue,
  the spread of eigenvalues of a non-normal matrix under round-off);
* margins: the loop L = 4 / (s + 1)^3 in closed form (phase crossover at w = sqrt(3),
  |L| = 1/2 there: GM = 2; gain crossover at w = sqrt(4^(2/3) - 1), PM = 180 - 3 atan(w)),
  and python-control's ``stability_margins`` on the transfer function of the same loop
  (its polynomial method, exact for a few states), both to 1e-9;
* the shared eigensolution of the study's closed loop: the modes of the second-order
  path (analysis.modal, its own eigenproblem) and the stability check that solves again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.linalg

from wheeliso.control.laws.law import ClosedLoop, VelocityFeedback, plant_state_space
from wheeliso.control.laws.margins import crossover_margins, frequency_grid, loop_margins
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.control.laws.speed_sweep import (
    affine_in_speed,
    sweep_eigenvalues,
    sweep_steady_state,
)
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.models.system import SecondOrderSystem

INPUTS = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
OUTPUTS = ["Fx_out", "Fy_out", "Fz_out"]
SPEEDS = np.array([0.0, 0.7, 1.9, 2.5, 4.0, 3.1])  # not sorted: the line uses min and max


def gyroscopic_pair():
    """Two coupled masses with a gyroscopic term and acceleration outputs (so ``A`` and
    ``C`` both change with speed), two collocated loops."""
    M = np.array([[2.0, 0.3], [0.3, 1.0]])
    K = np.array([[9.0, -2.0], [-2.0, 4.0]])
    C = 0.02 * K + 0.01 * M
    G1 = np.array([[0.0, 0.8], [-0.8, 0.0]])
    B = np.zeros((2, 6))
    B[0, 0], B[1, 1], B[0, 2] = 1.0, 1.0, 0.4
    system = SecondOrderSystem.build(
        M=M, K=K, C=C, G1=G1, dofs=["x1", "x2"], B=B, inputs=INPUTS,
        Cd=np.array([[1.0, 0.0], [0.0, 2.0], [0.5, 0.5]]),
        Ca=np.array([[0.1, 0.0], [0.0, 0.3], [0.2, 0.0]]), outputs=OUTPUTS)
    loops = FeedbackLoops(np.array([[1.0, 0.2], [0.0, 1.0]]),
                          np.array([[-0.5, 0.0], [0.1, -0.4]]), ("p1", "p2"))
    return system, loops


def controller() -> OutputFeedback:
    """A fixed stable second-order controller on the two sensor signals."""
    A_k = np.array([[-1.0, 2.0], [-2.0, -1.5]])
    return OutputFeedback(A_k, np.array([[0.3, 0.1], [0.0, 0.4]]),
                          np.array([[0.5, -0.2], [0.1, 0.3]]), 0.2 * np.eye(2))


@dataclass(frozen=True)
class Scheduled(VelocityFeedback):
    """Velocity feedback whose gain grows with speed: not affine in it."""

    def close(self, system, loops, speed):
        return VelocityFeedback(self.gain * (1.0 + speed**2), self.groups).close(
            system, loops, speed)


LAWS = [VelocityFeedback(0.8), controller(), Scheduled(0.3)]


def _same_set(got, want, tol):
    """Every eigenvalue of ``want`` has one of ``got`` within ``tol`` (and as many)."""
    assert got.size == want.size
    d = np.abs(got[:, None] - want[None, :])
    assert np.all(d.min(axis=0) <= tol) and np.all(d.min(axis=1) <= tol)


@pytest.mark.parametrize("law", LAWS, ids=["velocity", "output_feedback", "scheduled"])
def test_batched_eigenvalues_equal_one_matrix_closed_at_each_speed(law):
    system, loops = gyroscopic_pair()
    got = sweep_eigenvalues(system, loops, law, SPEEDS, chunk=4)  # two chunks
    assert len(got) == SPEEDS.size
    for W, lam in zip(SPEEDS, got, strict=True):
        want = scipy.linalg.eigvals(law.close(system, loops, float(W)).A)
        _same_set(lam, want, 500 * np.finfo(float).eps * np.abs(want).max())
    assert affine_in_speed(law) == (type(law) is not Scheduled)


def _direct(closed: ClosedLoop, w: float, U: np.ndarray) -> np.ndarray:
    Z = 1j * w * np.eye(closed.n_states) - closed.A
    return closed.C @ scipy.linalg.solve(Z, closed.B @ U) + closed.D @ U


@pytest.mark.parametrize("law", LAWS, ids=["velocity", "output_feedback", "scheduled"])
def test_batched_steady_state_equals_a_direct_solve_at_each_speed(law):
    system, loops = gyroscopic_pair()
    rng = np.random.default_rng(3)
    F = rng.normal(size=(SPEEDS.size, 6)) + 1j * rng.normal(size=(SPEEDS.size, 6))
    F[2] = 0.0  # no forcing at one speed: zero response, not solved
    om = 2.0 * SPEEDS + 0.3  # not synchronous
    Y, names = sweep_steady_state(system, loops, law, SPEEDS, F, frequencies=om, chunk=4)
    assert names == law.close(system, loops, 1.0).outputs
    for i, W in enumerate(SPEEDS):
        want = _direct(law.close(system, loops, float(W)), om[i], F[i])
        assert Y[i] == pytest.approx(want, rel=1e-10, abs=1e-12 * np.abs(want).max())
    assert np.all(Y[2] == 0)


def test_margins_of_a_third_order_loop_closed_form_and_python_control():
    control = pytest.importorskip("control")
    # L(s) = 4 / (s + 1)^3 as three first-order lags in series
    A = np.array([[-1.0, 0.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, -1.0]])
    B, C = np.array([4.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])

    def at(x):
        return complex(C @ np.linalg.solve(1j * x * np.eye(3) - A, B))

    w = frequency_grid(np.linalg.eigvals(A))
    resp = np.array([at(x) for x in w])
    gm, pm = crossover_margins(w, resp, at)
    wc = np.sqrt(4.0 ** (2 / 3) - 1)
    assert gm == pytest.approx(2.0, rel=1e-9)
    assert pm == pytest.approx(180 - 3 * np.degrees(np.arctan(wc)), rel=1e-9)
    gm_pc, pm_pc, *_ = control.stability_margins(control.tf([4.0], [1.0, 3.0, 3.0, 1.0]))
    assert (gm, pm) == pytest.approx((gm_pc, pm_pc), rel=1e-9)


def test_loop_margins_of_ppf_against_python_control_on_the_same_loop():
    control = pytest.importorskip("control")
    M, K = np.eye(1) * 2.0, np.eye(1) * 50.0
    system = SecondOrderSystem.build(M=M, K=K, C=0.01 * K, dofs=["x"], B=np.zeros((1, 6)),
                                     inputs=INPUTS, Cd=np.ones((3, 1)), outputs=OUTPUTS)
    loops = FeedbackLoops(np.array([[1.0]]), np.array([[-0.5]]), ("p",))
    law = PPFDesign(gain=0.3).design(system, loops, 0.0)
    (m,) = loop_margins(system, loops, law, 0.0)
    # L = -K(s) P(s), positive feedback in python-control's negative convention
    p = plant_state_space(system, loops, 0.0)
    P = control.ss(p.A, p.B_va, law.sensor_rows(p), 0.0)
    Kc = control.ss(law.A_k, law.B_k, law.gain * law.C_k, law.gain * law.D_k)
    gm, pm, *_ = control.stability_margins(-Kc * P)
    pm_short = 180 - abs((pm - 180 + 180) % 360 - 180)
    assert np.isfinite(pm) and m.phase_margin_deg == pytest.approx(pm_short, rel=1e-8)
    # python-control's gain margin here is PPF's static limit, a phase crossover at
    # w = 0 (L(0) = -0.3: GM = 1/0.3); frequency data from 0.01 x the lowest pole up, the
    # rule loop_margins follows, has no crossover to bracket and reports none
    assert 20 * np.log10(gm) == pytest.approx(20 * np.log10(1 / 0.3), rel=1e-9)
    assert m.gain_margin_dB == np.inf


def test_one_eigensolution_serves_the_stability_check_and_the_modes():
    # the study's closed loop at its speed: eigen-solved once (run._closed_at); the modes
    # read from it equal the second-order path's (analysis.modal) and the stability check
    # on its eigenvalues the check that solves again, to round-off
    from wheeliso.control.laws.closed_loop import check_stability
    from wheeliso.errors import InputError

    system, loops = gyroscopic_pair()
    law, W = VelocityFeedback(0.8), 2.5
    closed = law.close(system, loops, W)
    eig = np.linalg.eig(closed.A)
    shared, own = closed.modes(eig), closed.modes()
    assert own.eigenvalues.size == 2
    assert shared.eigenvalues == pytest.approx(own.eigenvalues, rel=1e-12)
    assert shared.types == own.types
    # the shapes agree up to each mode's complex phase (unit kinetic energy both)
    mac = np.abs(np.sum(shared.shapes.conj() * (system.M @ own.shapes), axis=0))
    assert mac == pytest.approx(np.ones(2), rel=1e-10)
    a = check_stability(system, loops, [0.8], W, law=law, eigenvalues=[eig[0]])
    b = check_stability(system, loops, [0.8], W, law=law)
    assert a.stable.all() and b.stable.all()
    assert a.max_real_part == pytest.approx(b.max_real_part, rel=1e-12)
    with pytest.raises(InputError, match=r"eigenvalues: one array per gain \(2\), got 1"):
        check_stability(system, loops, [0.8, 1.0], W, law=law, eigenvalues=[eig[0]])
