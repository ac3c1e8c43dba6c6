"""The FE platform carrying the two-body wheel: closed forms and the reduced model.

The wheel is Zhou & Li (2012)'s Table 1 wheel with a bearing fitted to Table 2 (radial
80 Hz, axial 200 Hz, rocking 120 Hz on a rigid mount); the platform is the paper's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso import (
    AnalysisSettings,
    analyze_design,
    equivalent_support,
    modal,
    modal_reduction,
    reduced_model,
    rpm,
    wheel_on_platform,
    zhou_li_2012_platform,
)
from wheeliso.analysis.modal import is_wheel_mode
from wheeliso.fe.material import Material
from wheeliso.models.modal_basis import undamped_modes
from wheeliso.papers.zhou_li_2012 import paper_bearing

F_TABLE2 = np.array([80.0, 80.0, 120.0, 120.0, 200.0])  # radial, rocking, axial [Hz]


@pytest.fixture(scope="module")
def design():  # type: ignore[no-untyped-def]
    d = zhou_li_2012_platform()
    return replace(d, wheel=d.wheel.with_bearing(paper_bearing(d.wheel.flywheel)))


def test_dofs_and_maps(design) -> None:  # type: ignore[no-untyped-def]
    rigid = wheel_on_platform(design.platform.platform, zhou_li_2012_platform().wheel).dense()
    sparse = wheel_on_platform(design.platform.platform, design.wheel)
    assert sparse.is_sparse  # the full FE model stays sparse with the flywheel attached
    fe = sparse.dense()
    assert fe.n_dofs == rigid.n_dofs + 5
    assert fe.dofs[-5:] == ("x_f", "y_f", "z_f", "alpha_f", "beta_f")
    assert fe.wheel_map is not None and fe.fe is not None
    assert fe.fe.expansion.shape[1] == fe.n_dofs  # the flywheel is no mesh node
    assert fe.G1[-2, -1] == 0.040  # Eq. (7)'s sign on the flywheel: G1[alpha_f, beta_f]
    assert np.count_nonzero(fe.G1) == 2
    # node 1 carries the base and the flywheel's polar inertia, the flywheel the rest
    assert np.trace(fe.M[:6, :6]) - np.trace(rigid.M[:6, :6]) == pytest.approx(
        -(4.0 * 3 + 0.021 * 2), rel=1e-12)


def test_static_force_on_the_flywheel(design) -> None:  # type: ignore[no-untyped-def]
    # statics: Fx at the CoM gives Fx_out = Fx, My_out = (h_AF + h_AO) Fx (as for the
    # rigid wheel, tests/fe/test_model.py), the bearing only passes the load on
    fe = wheel_on_platform(design.platform.platform, design.wheel).dense()
    y = fe.Cd @ np.linalg.solve(fe.K, fe.B)
    h = design.platform.h_AF + design.platform.h_AO
    np.testing.assert_allclose(y[:, 0], [1, 0, 0, 0, h, 0], atol=1e-9)
    np.testing.assert_allclose(y[:, 2], [0, 0, 1, 0, 0, 0], atol=1e-9)


def test_stiff_platform_tends_to_the_rigid_mount(design) -> None:  # type: ignore[no-untyped-def]
    # beams E, G x s -> inf hold the base: the wheel's own modes tend to Table 2's rigid-
    # mount values, the base's compliance a first-order perturbation (~ 1/s)
    pl = design.platform.platform
    scales = np.array([1e3, 1e4, 1e5])
    err = []
    for s in scales:
        m = pl.material
        stiff = replace(pl, material=Material(m.E * s, m.G * s, m.density, name="stiff"))
        fe = wheel_on_platform(stiff, design.wheel, rayleigh=(0.0, 0.0))
        w2, _ = undamped_modes(fe, 10)
        f = np.sqrt(w2) / (2 * np.pi)
        got = np.array([f[np.argmin(np.abs(f - r))] for r in F_TABLE2])
        err.append(np.max(np.abs(got / F_TABLE2 - 1)))
    assert np.polyfit(np.log(scales), np.log(err), 1)[0] == pytest.approx(-1.0, abs=0.05)
    assert err[-1] < 1e-3  # 6.8e-4 at 1e5: the coefficient of 1/s is ~ 68


def test_massless_platform_equals_the_reduced_two_body_model(design) -> None:  # type: ignore[no-untyped-def]
    # massless beams condense exactly onto node 1 (K_A); the reduced model on the
    # equivalent support reproduces that to the diagonal fit's residual (2.5e-9 for the
    # rigid wheel on this layout): the flywheel adds no error of its own
    pl = design.platform.platform
    fe = wheel_on_platform(pl, design.wheel, include_beam_mass=False)
    red = reduced_model(design.wheel, equivalent_support(design.platform))
    for W in (0.0, rpm(3000.0), rpm(6000.0)):
        a, b = modal(fe, W), modal(red, W)
        np.testing.assert_allclose(a.frequencies_hz, b.frequencies_hz, rtol=1e-7)
        assert a.types == b.types


@pytest.fixture(scope="module")
def fe_and_basis(design):  # type: ignore[no-untyped-def]
    """The FE two-body model and its 20-mode basis (exact at rest for the first 20
    undamped modes; used for the mode types)."""
    fe = wheel_on_platform(design.platform.platform, design.wheel)
    return fe, modal_reduction(fe, 20)


def _undamped_hz(system, n):  # type: ignore[no-untyped-def]
    w2, _ = undamped_modes(system, n)
    return np.sqrt(w2) / (2 * np.pi)


def test_beam_mass_shifts_the_system_modes_as_for_the_rigid_wheel(design, fe_and_basis) -> None:  # type: ignore[no-untyped-def]
    # with beam mass the FE system modes differ from the reduced model's (Table 3, < 0.5 %);
    # the two-body wheel changes that difference by less than 3e-4 (the beams' and the
    # plate's mass now ride on the base, not on a rigid wheel) and the reduced model's
    # radial and rocking wheel modes stay within 0.6 % of the FE's, the axial one within
    # 1.5 % (it sits just above the beams' local modes at 327 Hz, which push it down)
    fe2, basis = fe_and_basis
    sup = equivalent_support(design.platform)
    rigid_wheel = zhou_li_2012_platform().wheel
    fe1 = wheel_on_platform(design.platform.platform, rigid_wheel)
    r2, r1 = (reduced_model(w, sup) for w in (design.wheel, rigid_wheel))
    d2 = _undamped_hz(fe2, 6) / _undamped_hz(r2, 6) - 1
    d1 = _undamped_hz(fe1, 6) / _undamped_hz(r1, 6) - 1
    np.testing.assert_allclose(d2, d1, atol=3e-4)
    a, b = modal(basis, 0.0), modal(r2, 0.0)
    for t, tol in (("wheel_radial", 6e-3), ("wheel_rocking", 6e-3), ("wheel_axial", 1.5e-2)):
        fa = [f for f, u in zip(a.frequencies_hz, a.types, strict=True) if u == t]
        fb = [f for f, u in zip(b.frequencies_hz, b.types, strict=True) if u == t]
        assert fa and len(fa) == len(fb)
        np.testing.assert_allclose(fa, fb, rtol=tol)


def test_modal_basis_keeps_the_wheel_modes(design, fe_and_basis) -> None:  # type: ignore[no-untyped-def]
    # the basis types the same wheel modes as the reduced two-body model, at rest and at
    # the top speed (wheel_map projected with the basis)
    _, basis = fe_and_basis
    assert basis.wheel_map is not None and basis.wheel_stiffness is not None
    red = reduced_model(design.wheel, equivalent_support(design.platform))
    for W in (0.0, rpm(6000.0)):
        a, b = modal(basis, W), modal(red, W)
        assert [t for t in a.types if is_wheel_mode(t)] == [
            t for t in b.types if is_wheel_mode(t)]
        assert a.types[:5] == b.types[:5]


def test_pipeline_on_the_fe_platform_with_a_two_body_wheel(design) -> None:  # type: ignore[no-untyped-def]
    # a short sweep: the FE analysis and the reduced one beside it both report the
    # wheel's own modes
    a = analyze_design(replace(design, reference=None), AnalysisSettings(n_speeds=61))
    assert a.platform is not None and a.wheel_modes is not None
    assert a.platform.reduced.analysis.wheel_modes is not None
    # the basis check compares every frequency up to the highest wheel mode (the wheel
    # axial, above four local modes): 15
    assert a.platform.convergence.reference_hz.shape[1] == 15
    fe_rest = a.wheel_modes.coupled_at_rest.frequencies_hz
    red_rest = a.platform.reduced.analysis.wheel_modes.coupled_at_rest.frequencies_hz
    assert len(fe_rest) == len(red_rest) == 5
    assert fe_rest[0] == pytest.approx(red_rest[0], rel=6e-3)
    seventh = next(c for c in a.criteria if c.key == "seventh_above_max_speed")
    assert seventh.value == pytest.approx(fe_rest[0], rel=1e-12)
