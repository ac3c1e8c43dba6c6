"""Struts and the three-parameter strut against closed forms (docs/isolators.md).

Sources: the cubic hexapod's stiffness about its cube centre is derived in
docs/isolators.md ("Cubic hexapod": 2k, kL^2/2, 2kL^2); the three-parameter strut's fixed
point, its peak 1 + 2/N and its optimal damping in "Three-parameter strut". The
numerical checks are independent: a dense frequency scan of |T| (no closed form used) and
a virtual-work check of J^T with finite plate motions.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.fe.strut_geometry import (
    StrutSet,
    cubic,
    joint_circles,
    strut_jacobian,
    strut_stiffness,
)
from wheeliso.fe.three_parameter import ThreeParameterStrut


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    ax = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * ax + (1 - np.cos(angle)) * ax @ ax


@pytest.mark.parametrize("edge, strut", [(0.1, 0.05), (0.3, 0.29), (1.0, 0.2)])
def test_cubic_hexapod_stiffness_about_the_cube_centre_is_the_closed_form(edge, strut):
    k = 2.0e5
    centre = (0.01, -0.02, 0.07)
    K = strut_stiffness(cubic(edge_m=edge, strut_length_m=strut, centre_m=centre), k, centre)
    # docs/isolators.md: 2k per translation, k L^2/2 rocking (x, y), 2 k L^2 torsion (z),
    # no coupling; independent of the strut length (only the lines matter)
    expected = np.diag([2 * k, 2 * k, 2 * k, k * edge**2 / 2, k * edge**2 / 2, 2 * k * edge**2])
    np.testing.assert_allclose(K, expected, rtol=1e-12, atol=1e-9 * k * edge**2)


def test_cubic_struts_are_three_orthogonal_pairs_and_stand_on_the_base():
    s = cubic(edge_m=0.2, strut_length_m=0.1)
    n = s.directions
    gram = np.abs(n @ n.T)
    # every direction is parallel to exactly one other and orthogonal to the rest
    assert np.all(np.sort(gram, axis=1)[:, -2:] == pytest.approx(1.0, abs=1e-12))
    assert np.all(np.sort(gram, axis=1)[:, :-2] == pytest.approx(0.0, abs=1e-12))
    # base joints all at one height below the centre, plate joints at one height above:
    # the middle of each edge is at the centre's height, its z extent is length/sqrt(3)
    np.testing.assert_allclose(s.base[:, 2], -0.1 / (2 * np.sqrt(3)), rtol=1e-12)
    np.testing.assert_allclose(s.top[:, 2], 0.1 / (2 * np.sqrt(3)), rtol=1e-12)


def test_stiffness_turns_with_the_struts():
    """Invariance under rotation: struts turned by R give diag(R, R) K diag(R, R)^T."""
    s = joint_circles(base_radius_m=0.12, top_radius_m=0.08, base_height_m=0.0,
                      top_height_m=0.1, base_pair_angle_deg=20.0, top_pair_angle_deg=30.0)
    p = np.array([0.0, 0.0, 0.15])
    R = _rotation(np.array([0.3, -0.5, 0.8]), 0.7)
    turned = StrutSet(base=s.base @ R.T, top=s.top @ R.T)
    T = np.kron(np.eye(2), R)
    k = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e5
    np.testing.assert_allclose(strut_stiffness(turned, k, R @ p),
                               T @ strut_stiffness(s, k, p) @ T.T, rtol=1e-10, atol=1e-6)


def test_jacobian_is_the_strut_stretch_of_a_small_plate_motion():
    """Virtual work, independently: move the plate joints by a small rigid motion about P
    (exact rotation matrix) and measure each strut's change of length."""
    s = joint_circles(base_radius_m=0.1, top_radius_m=0.1, base_height_m=-0.02,
                      top_height_m=0.08, base_pair_angle_deg=15.0, top_pair_angle_deg=15.0)
    p = np.array([0.01, 0.0, 0.12])
    J = strut_jacobian(s, p)
    rng = np.random.default_rng(1)
    def stretch(q: np.ndarray) -> np.ndarray:
        moved = (s.top - p) @ _rotation(q[3:], np.linalg.norm(q[3:])).T + p + q[:3]
        return np.asarray(np.linalg.norm(moved - s.base, axis=1) - s.lengths)

    for _ in range(5):
        q = rng.normal(size=6) * 1e-6
        # the central difference cancels the second-order stretch; what is left is third
        # order (|q|^3 / L^2 ~ 1e-16) and the round-off of a length difference
        # (eps * L / |q| relative, 1e-11): 1e-8 relative holds with a wide margin
        np.testing.assert_allclose((stretch(q) - stretch(-q)) / 2, J @ q, rtol=1e-8)


def test_stiffness_is_symmetric_positive_definite_with_six_struts():
    s = joint_circles(base_radius_m=0.1, top_radius_m=0.06, base_height_m=0.0,
                      top_height_m=0.07, base_pair_angle_deg=10.0, top_pair_angle_deg=40.0)
    K = strut_stiffness(s, 1e5, (0.0, 0.0, 0.1))
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-9)
    assert np.linalg.eigvalsh(K).min() > 0.0


def test_struts_that_leave_a_mechanism_are_refused():
    # six struts all through one line of directions: every strut vertical
    base = np.array([[np.cos(a), np.sin(a), 0.0] for a in np.linspace(0, 5, 6)]) * 0.1
    top = base + [0.0, 0.0, 0.1]
    with pytest.raises(InputError, match=r"mechanism \(3 motion"):
        strut_jacobian(StrutSet(base=base, top=top), (0.0, 0.0, 0.1))


def test_coincident_joints_and_crossing_struts_name_the_strut():
    base = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    with pytest.raises(InputError, match="strut 2: its joints coincide"):
        StrutSet(base=base, top=np.array([[0.0, 0.0, 0.1], [0.1, 0.0, 0.0]]))
    with pytest.raises(InputError, match="strut 1 and strut 2 cross"):
        StrutSet(base=base, top=np.array([[0.1, 0.0, 0.1], [0.0, 0.0, 0.1]]))
    # a shared joint is a Stewart pair, not a crossing
    StrutSet(base=np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]),
             top=np.array([[0.1, 0.0, 0.1], [-0.1, 0.0, 0.1]]))


def test_three_parameter_stiffness_limits():
    s = ThreeParameterStrut(K_A=1e4, K_B=3e4, C_A=50.0)
    k = s.complex_stiffness(np.array([1e-6, 1e7]))
    # C_A w << K_B: the series branch is free, k* -> K_A; C_A w >> K_B: locked, K_A + K_B
    assert k[0] == pytest.approx(1e4, rel=1e-6)
    assert k[1] == pytest.approx(4e4, rel=1e-4)
    # the loss is positive (a damper dissipates) at every frequency
    assert np.all(s.complex_stiffness(np.geomspace(1, 1e5, 50)).imag > 0)


@pytest.mark.parametrize("N", [0.5, 1.0, 3.0, 10.0])
def test_optimal_damping_peaks_at_the_fixed_point_with_one_plus_two_over_n(N):
    K_A, m = 2.0e4, 3.0
    c_opt = ThreeParameterStrut.optimal_damping(K_A, N * K_A, m)
    w = np.linspace(0.2, 3.0, 400_001) * np.sqrt(K_A / m)

    def peak(c: float) -> tuple[float, float]:
        t = np.abs(ThreeParameterStrut(K_A, N * K_A, c).transmissibility(m, w))
        return float(t.max()), float(w[np.argmax(t)])

    top, where = peak(c_opt)
    # scan resolution 7e-6 of w and |T| flat at its peak: 1e-6 is far above the grid error
    assert top == pytest.approx(ThreeParameterStrut.optimal_peak(N), rel=1e-6)
    assert where == pytest.approx(ThreeParameterStrut(K_A, N * K_A, c_opt)
                                  .fixed_point_omega(m), rel=1e-3)
    # and any other damping peaks higher (the optimum is a minimum of the peak)
    for factor in (0.7, 1.4):
        assert peak(factor * c_opt)[0] > top * (1 + 1e-4)


def test_every_damping_passes_through_the_fixed_point():
    K_A, K_B, m = 1e4, 2.5e4, 2.0
    w = ThreeParameterStrut(K_A, K_B, 1.0).fixed_point_omega(m)
    values = [abs(ThreeParameterStrut(K_A, K_B, c).transmissibility(m, w))
              for c in (1.0, 30.0, 300.0, 1e4)]
    np.testing.assert_allclose(values, 1 + 2 / (K_B / K_A), rtol=1e-12)
