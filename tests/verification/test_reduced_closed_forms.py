"""The reduced model against closed forms of rotor dynamics."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from wheeliso import ElasticSupport, campbell, critical_speeds, modal, reduced_model, rpm
from wheeliso.models.support import displacement_transfer

# Paper data (Table 1, section 3.3.1); used here only as realistic magnitudes.
M_TOT, IT, IP, IZ = 6.0, 0.035, 0.040, 0.060
KX, KZ, KA, KG = 42816.0, 46056.0, 112.0, 208.0


def _support(h_AS: float, h_AF: float = 0.02, beta: float = 0.0) -> ElasticSupport:
    return ElasticSupport.proportional((KX, KX, KZ, KA, KA, KG), h_AS=h_AS, h_AF=h_AF,
                                       h_AO=0.055, beta=beta)


def test_uncoupled_axes_are_sqrt_k_over_m(paper_design):
    # axial translation and axial rotation are decoupled from the rest: w = sqrt(k/m)
    sys = reduced_model(paper_design.wheel, _support(0.0223))
    res = modal(sys, rpm(3000.0))
    f = dict(zip(res.types, res.frequencies_hz, strict=False))
    assert f["axial_translation"] == pytest.approx(np.sqrt(KZ / M_TOT) / (2 * np.pi), rel=1e-10)
    assert f["axial_rotation"] == pytest.approx(np.sqrt(KG / IZ) / (2 * np.pi), rel=1e-10)


@pytest.mark.parametrize("speed_rpm", [500.0, 2000.0, 6000.0])
def test_rigid_rotor_on_isotropic_support_tilt_whirl(paper_design, speed_rpm):
    # h1 = 0 (S at the CoM) decouples tilt from translation; tilt whirl frequencies of a
    # rigid rotor: w = [+/- Ip W + sqrt(Ip^2 W^2 + 4 It k)] / (2 It) (e.g. Friswell et al.,
    # Dynamics of Rotating Machines, 2010, section 3.5), + forward, - backward.
    sys = reduced_model(paper_design.wheel, _support(h_AS=-0.02))
    W = rpm(speed_rpm)
    root = np.sqrt(IP**2 * W**2 + 4 * IT * KA)
    fwd = (IP * W + root) / (2 * IT) / (2 * np.pi)
    bwd = (-IP * W + root) / (2 * IT) / (2 * np.pi)
    res = modal(sys, W)
    got = {t: f for t, f in zip(res.types, res.frequencies_hz, strict=True)
           if t in ("forward", "backward") and abs(f - np.sqrt(KX / M_TOT) / 2 / np.pi) > 1e-6}
    assert got["forward"] == pytest.approx(fwd, rel=1e-10)
    assert got["backward"] == pytest.approx(bwd, rel=1e-10)


def test_undamped_eigenvalues_are_purely_imaginary(paper_design):
    sys = reduced_model(paper_design.wheel, _support(0.0223, beta=0.0))
    for w in rpm(np.array([0.0, 650.0, 3000.0, 6000.0])):
        lam = modal(sys, w).eigenvalues
        assert np.all(np.abs(lam.real) <= 1e-9 * np.abs(lam))


def test_matrices_symmetric_and_gyroscopic_skew(paper_system):
    s = paper_system
    np.testing.assert_array_equal(s.M, s.M.T)
    np.testing.assert_allclose(s.K, s.K.T, rtol=0, atol=1e-12 * np.abs(s.K).max())
    np.testing.assert_allclose(s.C, s.C.T, rtol=0, atol=1e-16)
    np.testing.assert_array_equal(s.G1, -s.G1.T)
    assert s.G1[3, 4] == IP  # Eq. (7) appendix: G[3,4] = Omega Ifz, only the flywheel spins


def test_stiffness_is_Ts1_Ks_Tsx1(paper_design, paper_system):
    # Eq. (7): the support's stiffness seen at P1, written out by hand for h1 = hAS + hAF
    h1 = 0.0223 + 0.02
    K = np.diag([KX, KX, KZ, KA + KX * h1**2, KA + KX * h1**2, KG])
    K[0, 4] = K[4, 0] = -KX * h1
    K[1, 3] = K[3, 1] = KX * h1
    np.testing.assert_allclose(paper_system.K, K, rtol=1e-12)
    T = displacement_transfer(h1)
    assert T[0, 4] == -h1 and T[1, 3] == h1


def test_x_and_y_branches_coincide_at_rest(paper_system):
    f = modal(paper_system, 0.0).frequencies_hz
    # radial pairs are degenerate by axisymmetry: (1, 2) and (5, 6)
    assert f[0] == pytest.approx(f[1], rel=1e-9)
    assert f[4] == pytest.approx(f[5], rel=1e-9)
    assert modal(paper_system, 0.0).types[0] == "radial"


def test_undamped_free_response_conserves_energy(paper_design):
    # gyroscopic forces do no work: E = 1/2 v'Mv + 1/2 q'Kq is constant without damping;
    # the response is propagated exactly by the matrix exponential of the state matrix
    sys = reduced_model(paper_design.wheel, _support(0.0223, beta=0.0))
    A, *_ = sys.state_matrices(rpm(3000.0))
    x0 = np.array([1e-3, -2e-4, 5e-4, 0.01, -0.02, 0.005, 0.0, 0.01, 0.0, 0.1, 0.0, -0.05])
    n = sys.n_dofs
    energies = []
    for t in np.linspace(0.0, 2.0, 9):
        x = scipy.linalg.expm(A * t) @ x0
        q, v = x[:n], x[n:]
        energies.append(0.5 * v @ sys.M @ v + 0.5 * q @ sys.K @ q)
    np.testing.assert_allclose(energies, energies[0], rtol=1e-9)


def _no_gyro_radial_critical_rpm(h1: float) -> np.ndarray:
    # G = 0: radial frequencies of the (x, beta) pair, roots of
    # m It w^4 - (m (kb + kx h1^2) + It kx) w^2 + kx kb = 0
    b = M_TOT * (KA + KX * h1**2) + IT * KX
    disc = np.sqrt(b**2 - 4 * M_TOT * IT * KX * KA)
    w = np.sqrt(np.array([b - disc, b + disc]) / (2 * M_TOT * IT))
    return w * 60 / (2 * np.pi)  # crossing omega = Omega: speed = frequency


def _forward_critical_rpm(h1: float, ip: float) -> np.ndarray:
    # forward circular whirl r = x + i y, phi = beta - i alpha, at omega = Omega:
    # (kx - m W^2)(kb + kx h1^2 - (It - Ip) W^2) - kx^2 h1^2 = 0, a quadratic in W^2
    a = M_TOT * (IT - ip)
    b = -(M_TOT * (KA + KX * h1**2) + KX * (IT - ip))
    c = KX * KA
    roots = np.roots([a, b, c])
    roots = np.sort(roots[(roots.real > 0) & (np.abs(roots.imag) < 1e-9)].real)
    return np.sqrt(roots) * 60 / (2 * np.pi)


def test_critical_speeds_without_gyroscopics_match_closed_form(paper_system):
    diag = campbell(paper_system.without_gyroscopics(), rpm(np.linspace(0, 2000, 201)))
    crit = [c for c in critical_speeds(paper_system.without_gyroscopics(), diag)
            if c.excited_by_imbalance]
    got = np.array([c.speed * 60 / (2 * np.pi) for c in crit])
    # the damped model (beta = 1e-4 s) shifts frequencies by ~zeta^2 ~ 1e-5: 0.01 rpm
    np.testing.assert_allclose(got, _no_gyro_radial_critical_rpm(0.0423), atol=0.05)


@pytest.mark.parametrize("ratio", [1.143, 0.98])
def test_forward_critical_speeds_match_closed_form(paper_design, ratio):
    wheel = paper_design.wheel.with_spin_inertia(ratio * IT)
    sys = reduced_model(wheel, _support(0.0223, beta=0.0))
    diag = campbell(sys, rpm(np.linspace(0, 8000, 401)))
    got = [c.speed * 60 / (2 * np.pi) for c in critical_speeds(sys, diag)
           if c.mode_type == "forward"]
    expected = _forward_critical_rpm(0.0423, ratio * IT)
    # refined by root finding to 1e-6 rad/s: far better than the 0.1 rpm asked for
    np.testing.assert_allclose(got, expected, atol=1e-3)
    assert len(got) == (1 if ratio > 1 else 2)
