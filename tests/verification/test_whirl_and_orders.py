"""Whirl labels of a reaction wheel spinning backwards, and crossings of order k > 1.

Mirror symmetry (the reflection y -> -y): positions map by P_t = diag(1, -1, 1) and small
rotations, pseudo-vectors, by -P_t = diag(-1, 1, -1), so q -> P q with
P = diag(1, -1, 1, -1, 1, -1). P M P = M and P K P = K for the axisymmetric reduced model
(its only couplings, x-beta and y-alpha, keep their sign), while P G1 P = -G1: the
mirror image of a mode at +Omega is a mode at -Omega with the same eigenvalue. The
mirror reverses both the orbit's sense and the spin, so a mode that whirls forward
(with the spin) at +Omega whirls forward at -Omega too.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso import ElasticSupport, campbell, critical_speeds, modal, reduced_model, rpm
from wheeliso.analysis.critical import XTOL

M_TOT, IT, IP, IZ = 6.0, 0.035, 0.040, 0.060
KX, KZ, KA, KG = 42816.0, 46056.0, 112.0, 208.0
H1 = 0.0223 + 0.02  # h_AS + h_AF
MIRROR = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


def _support(h_AS: float = 0.0223, beta: float = 0.0) -> ElasticSupport:
    return ElasticSupport.proportional((KX, KX, KZ, KA, KA, KG), h_AS=h_AS, h_AF=0.02,
                                       h_AO=0.055, beta=beta)


@pytest.fixture(scope="module")
def rwa_diagram(paper_design):
    # the paper's wheel as an RWA (Table 1 range -3600..3600 rpm), damped support
    wheel = replace(paper_design.wheel, kind="RWA", speed_range=(rpm(-3600.0), rpm(3600.0)))
    sys = reduced_model(wheel, paper_design.support)
    return sys, campbell(sys, rpm(np.linspace(-3600.0, 3600.0, 241)))  # symmetric, has 0


def test_mirror_mode_at_minus_omega_has_the_same_frequency_and_type(rwa_diagram):
    sys, diag = rwa_diagram
    n = diag.speeds.size
    assert np.allclose(diag.speeds, -diag.speeds[::-1], rtol=0, atol=1e-9)
    checked = {"forward": 0, "backward": 0, "axial_translation": 0, "axial_rotation": 0}
    for i in range(n // 2):  # -Omega at i, +Omega at n-1-i
        j = n - 1 - i
        minus = diag.shapes[i]
        for b in range(diag.n_branches):
            image = MIRROR @ diag.shapes[j, :, b]
            # kinetic-energy MAC of the mirror image with every mode at -Omega
            mac = np.abs(minus.conj().T @ sys.M @ image) ** 2
            k = int(np.argmax(mac))
            assert mac[k] == pytest.approx(1.0, abs=1e-8)
            assert diag.eigenvalues[i, k] == pytest.approx(diag.eigenvalues[j, b], rel=1e-10)
            assert diag.types[i, k] == diag.types[j, b], (diag.speeds[j], b)
            checked[str(diag.types[j, b])] += 1
    assert min(checked.values()) >= n // 2  # every type was seen at every speed


def test_tracked_branch_swaps_label_through_zero(rwa_diagram):
    # Followed continuously through Omega = 0, a branch keeps its orbit sense (e.g.
    # counter-clockwise about +z); the spin reverses, so a branch forward at +Omega is
    # backward at -Omega, and its frequency there is the backward mode's.
    _, diag = rwa_diagram
    t_minus, t_plus = diag.types[0], diag.types[-1]
    f_minus, f_plus = diag.frequencies_hz[0], diag.frequencies_hz[-1]
    swap = {"forward": "backward", "backward": "forward"}
    for b in range(diag.n_branches):
        assert t_minus[b] == swap.get(str(t_plus[b]), t_plus[b])
    # per type, the spectrum at -Omega equals that at +Omega
    for kind in ("forward", "backward", "axial_translation", "axial_rotation"):
        np.testing.assert_allclose(np.sort(f_minus[t_minus == kind]),
                                   np.sort(f_plus[t_plus == kind]), rtol=1e-10)
    assert sorted(t_plus.tolist()) == ["axial_rotation", "axial_translation", "backward",
                                       "backward", "forward", "forward"]


@pytest.mark.parametrize("speed_rpm", [-3000.0, -500.0, 500.0, 3000.0])
def test_tilt_whirl_closed_form_at_either_spin_direction(paper_design, speed_rpm):
    # h1 = 0 decouples tilt from translation; rigid-rotor tilt whirl
    # w = [+/- Ip |W| + sqrt(Ip^2 W^2 + 4 It ka)] / (2 It), + forward, - backward
    # (Friswell et al., Dynamics of Rotating Machines, 2010, section 3.5): depends on |W|
    sys = reduced_model(paper_design.wheel, _support(h_AS=-0.02))
    W = rpm(speed_rpm)
    root = np.sqrt(IP**2 * W**2 + 4 * IT * KA)
    res = modal(sys, W)
    tilt = np.abs(res.frequencies_hz - np.sqrt(KX / M_TOT) / (2 * np.pi)) > 1e-6
    got = {t: f for t, f, keep in zip(res.types, res.frequencies_hz, tilt, strict=True)
           if keep and t in ("forward", "backward")}
    assert got["forward"] == pytest.approx((IP * abs(W) + root) / (2 * IT) / (2 * np.pi),
                                           rel=1e-10)
    assert got["backward"] == pytest.approx((-IP * abs(W) + root) / (2 * IT) / (2 * np.pi),
                                            rel=1e-10)


def _whirl_crossings(k: int, sense: int) -> np.ndarray:
    """Speeds [rad/s] where a circular whirl of frequency k |W| is a free vibration.

    Circular whirl r = x + i y ~ e^{i w t}, phi = beta - i alpha, sense +1 forward,
    -1 backward: (kx - m w^2)(ka + kx h1^2 - It w^2 + sense Ip W w) - kx^2 h1^2 = 0; with
    w = k W a quadratic in W^2 (for k = 1, sense +1 the verification closed form).
    """
    e = IT * k**2 - sense * IP * k
    a = M_TOT * k**2 * e
    b = -(M_TOT * k**2 * (KA + KX * H1**2) + KX * e)
    c = KX * KA
    r = np.roots([a, b, c])
    return np.sort(np.sqrt(r[(np.abs(r.imag) < 1e-9) & (r.real > 0)].real))


def test_higher_order_crossings_without_gyroscopics_are_frequency_over_k(paper_design):
    # G = 0: every branch is flat, so it meets w = k W at W = w_i / k exactly
    sys = reduced_model(paper_design.wheel, _support()).without_gyroscopics()
    diag = campbell(sys, rpm(np.linspace(0.0, 1500.0, 151)))
    got = critical_speeds(sys, diag, orders=(1, 2, 3))
    # radial (x, beta) pair: m It w^4 - (m (ka + kx h1^2) + It kx) w^2 + kx ka = 0
    b = M_TOT * (KA + KX * H1**2) + IT * KX
    disc = np.sqrt(b**2 - 4 * M_TOT * IT * KX * KA)
    radial = np.sqrt(np.array([b - disc, b + disc]) / (2 * M_TOT * IT))
    flat = {"radial": radial, "axial_translation": [np.sqrt(KZ / M_TOT)],
            "axial_rotation": [np.sqrt(KG / IZ)]}
    expected = sorted((w / k, k, kind) for kind, ws in flat.items() for w in ws
                      for k in (1, 2, 3))
    assert [(c.order, c.mode_type) for c in got] == [(k, kind) for _, k, kind in expected]
    # brentq stops within XTOL of the root; the branch frequency is exact to ~1e-13
    np.testing.assert_allclose([c.speed for c in got], [w for w, _, _ in expected],
                               rtol=0, atol=2 * XTOL)
    assert all(c.refined for c in got)
    assert [c.excited_by_imbalance for c in got] == [
        k == 1 and kind == "radial" for _, k, kind in expected]
    for c in got:
        assert c.frequency_hz == pytest.approx(c.order * c.speed / (2 * np.pi), rel=1e-15)


@pytest.mark.parametrize("k", [2, 3])
def test_higher_order_whirl_crossings_match_the_gyroscopic_closed_form(paper_design, k):
    sys = reduced_model(paper_design.wheel, _support())
    diag = campbell(sys, rpm(np.linspace(0.0, 1500.0, 151)))
    got = [c for c in critical_speeds(sys, diag, orders=(k,))]
    assert all(c.order == k and not c.excited_by_imbalance for c in got)
    for sense, kind in ((1, "forward"), (-1, "backward")):
        speeds = [c.speed for c in got if c.mode_type == kind]
        np.testing.assert_allclose(speeds, _whirl_crossings(k, sense), rtol=0, atol=2 * XTOL)
    flat = sorted(c.speed for c in got if c.mode_type in ("axial_translation", "axial_rotation"))
    np.testing.assert_allclose(flat, np.sort([np.sqrt(KZ / M_TOT) / k, np.sqrt(KG / IZ) / k]),
                               rtol=0, atol=2 * XTOL)


def _soft_gyroscopic_system():  # type: ignore[no-untyped-def]
    # h1 = 0, Ip = It = 0.2 kg m^2, ka = 1 N m/rad: tilt whirl (closed form above)
    # w = [-/+ Ip W + sqrt(Ip^2 W^2 + 4 It ka)] / (2 It) meets w = W only backward, at
    # W^2 = ka / (It + Ip) = 2.5, W = 1.5811 rad/s; torsional sqrt(kg / Iz) = sqrt(2.5)
    # too; translation and axial sqrt(k / m) = sqrt(500) = 22.36 rad/s
    from wheeliso import RigidBody, Wheel

    body = RigidBody(1.0, (0.1, 0.1, 0.2))
    support = ElasticSupport(stiffness=(1e3, 1e3, 1e3, 1.0, 1.0, 1.0), damping=(0.0,) * 6,
                             h_AS=0.0, h_AF=0.0, h_AO=0.125)
    return reduced_model(Wheel(flywheel=body, base=body), support)


def test_crossings_on_a_fine_grid_match_closed_forms():
    sys = _soft_gyroscopic_system()
    got = critical_speeds(sys, campbell(sys, np.linspace(0.0, 100.0, 2001)))
    want = [(np.sqrt(2.5), "backward"), (np.sqrt(2.5), "axial_rotation"),
            (np.sqrt(500.0), "radial"), (np.sqrt(500.0), "axial_translation")]
    assert sorted((c.mode_type, round(c.speed, 5)) for c in got) == sorted(
        (t, round(s, 5)) for s, t in want)  # the radial x/y pair reported once


def test_crossings_on_a_coarse_grid_are_refined_to_the_closed_forms():
    # On a coarse grid (12.5 rad/s steps) the backward branch falls from 4 to 0.8 rad/s
    # inside the first step, from rest, where the x/y pairs are degenerate: the shape the
    # branch was followed by (any mix of the two whirls at rest) made the MAC-followed
    # mode jump, and the crossing was left at the grid's estimate (before that, root
    # finding "converged" on the jump, 5.6 rad/s, and called it a radial critical speed).
    # Now the branch is followed by the mix of the rest pair most like it at 12.5 rad/s:
    # every crossing is refined, within XTOL of the closed forms above.
    sys = _soft_gyroscopic_system()
    got = critical_speeds(sys, campbell(sys, np.linspace(0.0, 100.0, 9)))
    want = [(np.sqrt(2.5), "axial_rotation"), (np.sqrt(2.5), "backward"),
            (np.sqrt(500.0), "radial"), (np.sqrt(500.0), "axial_translation")]
    assert [c.mode_type for c in got] == [t for _, t in want]
    np.testing.assert_allclose([c.speed for c in got], [s for s, _ in want], rtol=0,
                               atol=XTOL)
    assert all(c.refined for c in got)
    assert [c.speed for c in got if c.excited_by_imbalance] == pytest.approx(
        [np.sqrt(500.0)], abs=XTOL)
