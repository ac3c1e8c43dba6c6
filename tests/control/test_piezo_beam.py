"""Verification of the piezo-laminated beam element (Zhou & Li 2012, Eqs. 9-23)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wheeliso.control.piezo.beam import PiezoBeamElement, embed_in_frame, in_plane_matrices
from wheeliso.control.piezo.materials import (
    DEFAULT_MATERIAL,
    PVDF,
    PZT_5A,
    ZHOU_LI_2012,
    get_material,
)
from wheeliso.control.piezo.section import (
    LaminatedSection,
    PiezoLayer,
    bimorph_section,
    intelligent_section,
)
from wheeliso.errors import InputError

# Zhou & Li (2012) Table 1: b = 10 mm, tb = 1.5 mm, ta = ts = 0.25 mm, E = 2.1e11 Pa;
# steel density 7850 kg/m^3 is our assumption (not given in the paper).
PAPER = dict(
    width=0.010, host_thickness=0.0015, host_modulus=2.1e11, host_density=7850.0,
    sensor_thickness=0.00025, actuator_thickness=0.00025,
)


def _cantilever_tip(section: LaminatedSection, length: float, n_el: int, volts):
    """Nodal deflections of a cantilever (clamped at x = 0) under layer voltages."""
    el = PiezoBeamElement(section, length / n_el)
    K = np.zeros((2 * n_el + 2,) * 2)
    F = np.zeros(2 * n_el + 2)
    for e in range(n_el):
        sl = slice(2 * e, 2 * e + 4)
        K[sl, sl] += el.stiffness(electrodes="short")  # voltage-driven electrodes
        F[sl] += el.actuator_loads(volts)
    d = np.linalg.solve(K[2:, 2:], F[2:])
    return np.linspace(0.0, length, n_el + 1), np.concatenate([[0.0], d[0::2]])


@pytest.mark.parametrize("n_el", [1, 5])
def test_bimorph_cantilever_matches_closed_form(n_el):
    # Tzou & Tseng (1990) / Hwang & Park (1993) benchmark: PVDF series bimorph, L = 100 mm,
    # two 0.5 mm layers (h = 1 mm), d31 = 2.2e-11 m/V, V = 1 V across the pair (each
    # layer sees V/2; top layer against its poling so it contracts (d31 > 0) and the
    # bottom one along its poling so it extends: the tip moves to +z). Closed form:
    # delta(x) = 3 d31 V x^2 / (2 h^2); at x = L: 3 * 2.2e-11 * 0.01 / 2e-6 = 0.33 um.
    sec = bimorph_section(width=0.005, layer_thickness=0.5e-3, material=PVDF)
    x, w = _cantilever_tip(sec, 0.1, n_el, [-0.5, 0.5])
    closed = 3 * 2.2e-11 * 1.0 * x**2 / (2 * 1e-3**2)
    # Hermite cubics represent the constant curvature exactly: round-off tolerance only.
    np.testing.assert_allclose(w, closed, rtol=1e-10, atol=1e-18)
    assert w[-1] == pytest.approx(0.33e-6, rel=1e-9)


def test_sensor_output_matches_eq20():
    # Zhou & Li (2012) Eq. (20): V_o = Rf cp d31 z b (theta2' - theta1'), z = (tb + ts)/2,
    # for the sensor layer under a prescribed rate of rotation (curvature rate).
    sec = intelligent_section(**PAPER, material=ZHOU_LI_2012)
    el = PiezoBeamElement(sec, 0.05)
    Rf = 1.0e5
    ddot = np.array([1e-3, 0.02, -2e-3, 0.07])  # [w1', theta1', w2', theta2']
    mat = ZHOU_LI_2012
    z = (0.0015 + 0.00025) / 2
    expected = Rf * mat.cp * mat.d31 * z * 0.010 * (0.07 - 0.02)
    assert el.sensor_row("sensor", Rf) @ ddot == pytest.approx(expected, rel=1e-12)
    # the paper's symmetric section: neutral axis on the host mid-plane
    assert sec.neutral_axis == pytest.approx(0.0, abs=1e-15)


def test_free_element_stiffness_symmetric_psd_two_rigid_modes():
    # Free Euler-Bernoulli element: 2 rigid-body modes (translation, rotation), 2 elastic.
    el = PiezoBeamElement(intelligent_section(**PAPER), 0.05)
    for K in (el.stiffness_uu(), el.stiffness(electrodes="open")):
        np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * abs(K).max())
        ev = np.linalg.eigvalsh(K)
        assert np.sum(np.abs(ev) < 1e-9 * ev.max()) == 2
        assert ev.min() > -1e-9 * ev.max()
        L = 0.05
        for rigid in ([1, 0, 1, 0], [-L / 2, 1, L / 2, 1]):
            assert np.linalg.norm(K @ rigid) < 1e-9 * abs(K).max()


def test_mass_sums_to_total_mass():
    # rigid translation [1, 0, 1, 0]: u^T M u = total mass = sum(rho_i b t_i) L
    L = 0.05
    el = PiezoBeamElement(intelligent_section(**PAPER, material=ZHOU_LI_2012), L)
    total = 0.010 * L * (7850.0 * 0.0015 + 2 * ZHOU_LI_2012.density * 0.00025)
    u = np.array([1.0, 0.0, 1.0, 0.0])
    assert u @ el.mass() @ u == pytest.approx(total, rel=1e-12)


def test_layers_stiffen_the_host():
    # EI of host + two layers at arm z = (tb+tp)/2 (parallel-axis theorem):
    # E b tb^3/12 + 2 cp b (tp^3/12 + tp z^2)
    sec = intelligent_section(**PAPER, material=ZHOU_LI_2012)
    b, tb, tp = 0.010, 0.0015, 0.00025
    z = (tb + tp) / 2
    expected = 2.1e11 * b * tb**3 / 12 + 2 * 6.8e10 * b * (tp**3 / 12 + tp * z**2)
    assert sec.EI == pytest.approx(expected, rel=1e-12)
    assert sec.EI / sec.EI_host > 1.0


def test_open_circuit_stiffening_by_coupling_factor():
    # Under uniform curvature kappa (d = [0, 0, kappa L^2/2, kappa L]) the open-circuit
    # energy of a layer exceeds its short-circuit bending energy by
    # k^2/(1-k^2) * z^2/(z^2 + tp^2/12), with k^2 = d31^2 cp / eps33_T (derived in
    # docs/control.md). For a bimorph z = tp/2: the geometric factor is 3/4.
    mat = PZT_5A
    sec = bimorph_section(width=0.01, layer_thickness=0.5e-3, material=mat)
    L, kappa = 0.02, 0.3
    el = PiezoBeamElement(sec, L)
    d = np.array([0.0, 0.0, kappa * L**2 / 2, kappa * L])
    e_short = d @ el.stiffness(electrodes="short") @ d
    e_open = d @ el.stiffness(electrodes="open") @ d
    k2 = mat.d31**2 * mat.cp / mat.eps33_T
    assert e_open / e_short - 1.0 == pytest.approx(0.75 * k2 / (1 - k2), rel=1e-12)
    assert e_open > e_short


def test_active_damping_rank_one_psd_on_rotations():
    el = PiezoBeamElement(intelligent_section(**PAPER), 0.05)
    C = el.active_damping(sensor="sensor", actuator="actuator", Rf=1e4, Gc=100.0)
    np.testing.assert_allclose(C, C.T, atol=1e-15 * abs(C).max())  # equal layers: symmetric
    ev = np.linalg.eigvalsh(C)
    assert ev.min() > -1e-12 * ev.max() and np.sum(ev > 1e-12 * ev.max()) == 1
    assert np.all(C[[0, 2], :] == 0) and np.all(C[:, [0, 2]] == 0)


def test_in_plane_and_frame_embedding():
    el = PiezoBeamElement(intelligent_section(**PAPER), 0.05)
    mats = in_plane_matrices(el)
    assert mats.dofs == ("w1", "theta1", "w2", "theta2")
    assert mats.K_uf.shape == (4, 2) and mats.layers == ("actuator", "sensor")
    K12 = embed_in_frame(mats.K, "xz")
    np.testing.assert_allclose(K12, K12.T, atol=1e-12 * abs(K12).max())
    # x-z plane: ry = -dw/dx; a rigid rotation ry = 1 about node 1 gives uz2 = -L
    u = np.zeros(12)
    u[4] = u[10] = 1.0
    u[8] = -0.05
    assert np.linalg.norm(K12 @ u) < 1e-9 * abs(K12).max()
    assert embed_in_frame(mats.K_uf, "xy").shape == (12, 2)


def test_bad_input_names_the_parameter():
    with pytest.raises(InputError, match="thickness"):
        PiezoLayer(-1e-4, "top", "actuator")
    with pytest.raises(InputError, match="host_thickness"):
        LaminatedSection(width=0.01, host_thickness=-1e-3, host_modulus=2e11, host_density=1)
    with pytest.raises(InputError, match="unknown piezo layer 'nope'"):
        PiezoBeamElement(intelligent_section(**PAPER), 0.05).sensor_row("nope", 1.0)
    with pytest.raises(InputError, match="unknown piezo material"):
        get_material("quartz")
    el = PiezoBeamElement(intelligent_section(**PAPER, material=PZT_5A), 0.05)
    with pytest.warns(UserWarning, match="voltage of layer 'actuator'"):
        el.actuator_loads([200.0, 0.0])  # limit 0.5 MV/m * 0.25 mm = 125 V
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        el.actuator_loads([100.0, 0.0])


def test_materials():
    assert DEFAULT_MATERIAL is ZHOU_LI_2012
    assert ZHOU_LI_2012.cp == 6.8e10 and ZHOU_LI_2012.Gp == 2.6e10  # paper Table 1
    assert PVDF.e31 == pytest.approx(2e9 * 2.2e-11)  # Eq. (12): e31 = d31 cp
    # PZT-5A datasheet coupling k31 = 0.34 (Morgan TP-226); from its s11, d31, K3T: 0.35
    assert np.sqrt(PZT_5A.k31_squared) == pytest.approx(0.34, abs=0.02)
    with pytest.raises(InputError, match="max_voltage|thickness"):
        PZT_5A.max_voltage(-1.0)
    with pytest.raises(InputError, match="exceeds"):
        PZT_5A.check_voltage(1e4, 1e-3, action="raise")
