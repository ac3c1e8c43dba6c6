"""Properties of the reduced model that hold for every valid design (hypothesis).

Designs: flywheel and base masses 0.2-30 kg; principal inertias 1e-4-0.3 kg m^2 obeying
the triangle inequality (the base may be non-axisymmetric); support stiffnesses over
three decades (1e3-1e6 N/m, 1-1e4 N m/rad), each axis drawn on its own; heights h_AS
-0.05..0.1 m (S may lie above A), h_AF 0..0.1 m, h_AO 0.01..0.2 m; stiffness-
proportional damping 0..1e-4 s; spin speeds up to 10000 rpm. Facts used:

- M > 0 and K > 0 (K = T' Ks T with T invertible) make every undamped gyroscopic system
  stable with purely imaginary, non-zero eigenvalues (Thomson-Tait): six modes, all
  oscillatory, at every speed;
- gyroscopic forces do no work: with C = 0, E = 1/2 v'Mv + 1/2 q'Kq is constant;
- the mirror y -> -y, q -> P q with P = diag(1, -1, 1, -1, 1, -1), keeps M, K and C
  (diagonal, or coupling x-beta and y-alpha only) and turns G1 into -G1: the spectrum at
  -Omega is the one at +Omega, for anisotropic designs too.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg
from hypothesis import example, given, settings
from hypothesis import strategies as st

from wheeliso import (
    ElasticSupport,
    RigidBody,
    Wheel,
    campbell,
    critical_speeds,
    modal,
    reduced_model,
    rpm,
)
from wheeliso.analysis.critical import XTOL

# derandomize: the same 40 examples on every run (seeded by the test's name), so CI
# does not fail on a draw no one can reproduce; a case a random run finds is added as an
# @example once its cause is fixed.
PROPERTY = settings(max_examples=40, deadline=None, database=None, derandomize=True)
MIRROR = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(np.log10(lo), np.log10(hi)).map(lambda e: float(10.0**e))


@st.composite
def _body(draw: st.DrawFn, name: str, axisymmetric: bool) -> RigidBody:
    mass = draw(_log_uniform(0.2, 30.0))
    ix = draw(_log_uniform(1e-4, 0.3))
    iy = ix if axisymmetric else draw(_log_uniform(1e-4, 0.3))
    # triangle inequality: |Ix - Iy| <= Iz <= Ix + Iy
    iz = abs(ix - iy) + draw(st.floats(0.01, 1.0)) * (ix + iy - abs(ix - iy))
    return RigidBody(mass, (ix, iy, iz), name=name)


@st.composite
def _design(draw: st.DrawFn, damped: bool = True) -> tuple[Wheel, ElasticSupport]:
    wheel = Wheel(flywheel=draw(_body("flywheel", True)),
                  base=draw(_body("base", False)))
    translation = [draw(_log_uniform(1e3, 1e6)) for _ in range(3)]
    rotation = [draw(_log_uniform(1.0, 1e4)) for _ in range(3)]
    support = ElasticSupport.proportional(
        tuple(translation + rotation),  # type: ignore[arg-type]
        h_AS=draw(st.floats(-0.05, 0.1)), h_AF=draw(st.floats(0.0, 0.1)),
        h_AO=draw(st.floats(0.01, 0.2)),
        beta=draw(st.floats(0.0, 1e-4)) if damped else 0.0,
    )
    return wheel, support


SPEED = st.floats(0.0, float(rpm(10000.0)))


@PROPERTY
@given(_design(), SPEED)
def test_model_matrices_have_the_mechanical_symmetries(design, speed):
    sys_ = reduced_model(*design)
    for mat in (sys_.M, sys_.K, sys_.C):
        scale = np.abs(mat).max()
        np.testing.assert_allclose(mat, mat.T, rtol=0, atol=1e-14 * scale)
    np.testing.assert_array_equal(sys_.G1, -sys_.G1.T)
    assert np.all(np.linalg.eigvalsh(sys_.M) > 0)
    # K = T' Ks T with det T = 1: positive definite
    assert np.all(scipy.linalg.eigvalsh(sys_.K, sys_.M) > 0)
    # the gyroscopic matrix holds the flywheel's polar inertia only
    assert sys_.G(speed)[3, 4] == speed * design[0].spin_inertia


#: Found by a random run (2026-12-25): from rest, where the x/y pairs are degenerate, a
#: backward and a forward branch cross omega = W 0.0117 rad/s apart (2.17821, 2.18992
#: rad/s); the MAC-followed branch jumped between them and Brent's method stopped on
#: the jump 2.3e-5 rad/s from the backward root, reported refined (and typed forward).
SOFT_PAIR = (
    Wheel(flywheel=RigidBody(1.0, (10**-3.25, 10**-3.25, 2 * 10**-3.25), name="flywheel"),
          base=RigidBody(1.0, (0.20908, 0.20908, 2 * 0.20908), name="base")),
    ElasticSupport.proportional((1e3, 1e3, 1e3, 1.0, 1.0, 1.0), h_AS=0.0, h_AF=0.0,
                                h_AO=0.125, beta=0.0),
)


@PROPERTY
@given(_design(), SPEED)
@example(SOFT_PAIR, 0.0)
def test_analyses_run_and_frequencies_are_positive(design, speed):
    sys_ = reduced_model(*design)
    res = modal(sys_, speed)
    assert res.eigenvalues.size >= 1
    assert np.all(res.frequencies_hz > 0)
    assert np.all(res.damping_ratios >= -1e-12)  # C >= 0: no mode gains energy
    grid = np.linspace(-speed, speed, 9) if speed > 1.0 else np.linspace(0.0, 100.0, 9)
    diag = campbell(sys_, grid)
    assert diag.frequencies_hz.shape == (9, diag.n_branches) and diag.n_branches >= 1
    assert np.all(np.isfinite(diag.frequencies_hz)) and np.all(diag.frequencies_hz > 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a coarse grid may leave a root unrefined
        crossings = critical_speeds(sys_, diag)
    for c in crossings:
        if c.refined:
            # a refined crossing is a real one: some mode's frequency is |Omega| there;
            # brentq's XTOL on the speed, branch slopes |dw/dW| <= Ifz / It <= 2
            f = modal(sys_, c.speed).frequencies_hz * 2 * np.pi
            assert np.abs(f - abs(c.speed)).min() <= 10 * XTOL + 1e-9 * abs(c.speed)


@PROPERTY
@given(_design(damped=False), SPEED)
def test_undamped_modes_are_six_oscillations_and_match_at_rest(design, speed):
    sys_ = reduced_model(*design)
    res = modal(sys_, speed)
    assert res.eigenvalues.size == 6  # Thomson-Tait: no overdamped or unstable mode
    # a 12-state eigenproblem: real parts ~ eps |A| / |lambda| relative, |A| ~ w_max^2
    w = np.abs(res.eigenvalues)
    tol = 1e3 * np.finfo(float).eps * (w.max() ** 2 + 1.0) / w
    assert np.all(np.abs(res.eigenvalues.real) <= tol * w)
    # the same eigenvalues from the quadratic eigenproblem (K + lam W G1 + lam^2 M) x = 0,
    # linearised here by hand (x, lam x) and solved by scipy
    n = sys_.n_dofs
    Minv = np.linalg.inv(sys_.M)
    companion = np.block([[np.zeros((n, n)), np.eye(n)],
                          [-Minv @ sys_.K, -speed * Minv @ sys_.G1]])
    hand = scipy.linalg.eigvals(companion)
    hand = np.sort(hand[hand.imag > 0].imag)
    np.testing.assert_allclose(np.sort(res.eigenvalues.imag), hand, rtol=0,
                               atol=1e3 * np.finfo(float).eps * (w.max() ** 2 + 1.0))
    at_rest = np.sort(modal(sys_, 0.0).frequencies_hz * 2 * np.pi)
    exact = np.sqrt(scipy.linalg.eigvalsh(sys_.K, sys_.M))
    np.testing.assert_allclose(at_rest, exact, rtol=1e3 * np.finfo(float).eps
                               * (exact.max() / exact.min()) ** 2)


@PROPERTY
@given(_design(damped=False), SPEED, st.integers(0, 2**32 - 1))
def test_undamped_free_response_conserves_energy(design, speed, seed):
    sys_ = reduced_model(*design)
    A = sys_.state_matrices(speed)[0]
    n = sys_.n_dofs
    x0 = np.random.default_rng(seed).normal(size=2 * n)
    # energy coordinates z = S x, |z|^2 / 2 = E; they make the problem well scaled
    S = scipy.linalg.block_diag(np.linalg.cholesky(sys_.K).T, np.linalg.cholesky(sys_.M).T)
    w_low = np.abs(modal(sys_, speed).eigenvalues).min()
    e0 = 0.5 * np.sum((S @ x0) ** 2)
    times = np.array([0.25, 1.0, 2.5]) * 2 * np.pi / w_low  # up to 2.5 slowest periods
    A_hat = S @ A @ np.linalg.inv(S)
    for t in times:
        x = scipy.linalg.expm(A * t) @ x0
        q, v = x[:n], x[n:]
        energy = 0.5 * v @ sys_.M @ v + 0.5 * q @ sys_.K @ q
        # expm's error ~ eps |A t| in the energy-scaled frame, carried back through S
        tol = 1e2 * np.finfo(float).eps * (1 + np.linalg.norm(A_hat, 2) * t) * np.linalg.cond(S)
        assert abs(energy / e0 - 1) <= tol


@PROPERTY
@given(_design(), SPEED.filter(lambda w: w > 1.0))
def test_spectrum_and_mode_types_mirror_under_speed_reversal(design, speed):
    sys_ = reduced_model(*design)
    plus, minus = modal(sys_, speed), modal(sys_, -speed)
    assert plus.eigenvalues.size == minus.eigenvalues.size
    lam = np.abs(plus.eigenvalues)
    # eigenvalues of a 12-state matrix, |A| ~ w_max^2: errors ~ eps |A| (by frequency)
    np.testing.assert_allclose(minus.eigenvalues[np.argsort(minus.eigenvalues.imag)],
                               plus.eigenvalues[np.argsort(plus.eigenvalues.imag)],
                               rtol=0, atol=1e3 * np.finfo(float).eps * (lam.max() ** 2 + 1))
    # mode by mode: the mirror image of each mode at +Omega is a mode at -Omega with
    # the same whirl type relative to the spin (unless the pair is degenerate)
    for k in range(plus.eigenvalues.size):
        image = MIRROR @ plus.shapes[:, k]
        mac = np.abs(minus.shapes.conj().T @ sys_.M @ image) ** 2
        j = int(np.argmax(mac))
        if mac[j] > 1 - 1e-6:
            assert minus.types[j] == plus.types[k]
