"""The FE wheel-on-platform system: conventions, outputs at O, reduction."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.assembly import assemble
from wheeliso.fe.model import INPUTS, wheel_on_platform
from wheeliso.fe.modes import nodal_mode_shapes
from wheeliso.models.modal_basis import (
    choose_n_modes,
    damped_frequencies,
    modal_convergence,
    modal_reduction,
)
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS

H_AF, H_AO = 0.02, 0.055  # Zhou & Li (2012) Table 1
COARSE = FoldedBeamPlatform(elements_per_segment=2)


@pytest.fixture
def fe_sys(wheel: object):  # type: ignore[no-untyped-def]
    return wheel_on_platform(COARSE, wheel)  # type: ignore[arg-type]


def _static_outputs(system, u: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    return system.Cd @ np.linalg.solve(system.dense().K, system.B @ u)


def test_labels_and_rotor_dofs(fe_sys) -> None:  # type: ignore[no-untyped-def]
    # outputs: the names of the one table at O, in its order
    assert fe_sys.inputs == INPUTS
    assert fe_sys.outputs == tuple(c.name for c in TRANSMITTED_OUTPUTS)
    assert fe_sys.dofs[:6] == ("n1_ux", "n1_uy", "n1_uz", "n1_rx", "n1_ry", "n1_rz")
    assert np.array_equal(fe_sys.rotor_map, np.eye(6, fe_sys.n_dofs))
    assert fe_sys.fe.mesh.nodes.shape == (1 + 4 * 11, 3)
    assert fe_sys.fe.expansion.shape == (6 * (1 + 4 * 11), fe_sys.n_dofs)
    assert fe_sys.fe.mesh.nodes[0] == pytest.approx([0.0, 0.0, H_AF])  # node 1: the CoM


def test_static_force_sign_convention(fe_sys) -> None:  # type: ignore[no-untyped-def]
    h = H_AF + H_AO
    # Statics: the load at the CoM goes through to O. +Fx: Fx_out = Fx, My_out = +h Fx
    # (the reduced model's convention, Zhou & Li 2012 Eq. 8 read as r x F)
    y = _static_outputs(fe_sys, np.array([1.0, 0, 0, 0, 0, 0]))
    assert y == pytest.approx([1, 0, 0, 0, h, 0], abs=1e-9)
    y = _static_outputs(fe_sys, np.array([0, 1.0, 0, 0, 0, 0]))
    assert y == pytest.approx([0, 1, 0, -h, 0, 0], abs=1e-9)
    y = _static_outputs(fe_sys, np.array([0, 0, 1.0, 0, 0, 0]))
    assert y == pytest.approx([0, 0, 1, 0, 0, 0], abs=1e-9)
    y = _static_outputs(fe_sys, np.array([0, 0, 0, 0.3, -0.2, 0.1]))
    assert y == pytest.approx([0, 0, 0, 0.3, -0.2, 0.1], abs=1e-9)


def test_gyroscopic_matrix(fe_sys, wheel) -> None:  # type: ignore[no-untyped-def]
    G1 = fe_sys.G1.toarray()  # the full FE system is sparse
    assert np.allclose(G1, -G1.T)
    a, b = fe_sys.dof_index("n1_rx"), fe_sys.dof_index("n1_ry")
    # It a'' + Ifz W b' = Tx: G1[alpha, beta] = +Ifz (Zhou & Li 2012 Eq. 7 appendix)
    assert G1[a, b] == wheel.spin_inertia and G1[b, a] == -wheel.spin_inertia
    assert np.count_nonzero(G1) == 2


def test_rayleigh_damping(fe_sys) -> None:  # type: ignore[no-untyped-def]
    # Zhou & Li (2012) section 4.3: Cs = aa M + bb K, aa = bb = 1e-4
    dense = fe_sys.dense()  # the full FE system is sparse
    assert dense.C == pytest.approx(1e-4 * dense.M + 1e-4 * dense.K)


def test_dynamic_force_balance_includes_beam_inertia(wheel) -> None:  # type: ignore[no-untyped-def]
    # Newton for the whole structure: Fx_out = Fx - d^2/dt^2 (x-momentum); harmonic at w:
    # Fx_out = Fx + w^2 (m x1 + sum over nodes of (M_beam u)_x)
    sys_ = wheel_on_platform(COARSE, wheel, rayleigh=(0.0, 0.0)).dense()
    K, M = assemble(COARSE.mesh(master_height=H_AF))
    X = sys_.fe.expansion
    tau = np.zeros(X.shape[0])
    tau[0::6] = 1.0
    for w in (2 * np.pi * 5.0, 2 * np.pi * 200.0):
        q = np.linalg.solve(sys_.K - w**2 * sys_.M, sys_.B[:, 0])
        y = (sys_.Cd - w**2 * sys_.Ca) @ q
        momentum = wheel.mass * q[0] + tau @ (M @ (X @ q))
        assert y[0] == pytest.approx(1.0 + w**2 * momentum, rel=1e-9)


def _harmonic_outputs(system, w: float, speed: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    system = system.dense()
    D = system.K - w**2 * system.M + 1j * w * (system.C + speed * system.G1)
    q = np.linalg.solve(D, system.B)
    return (system.Cd + 1j * w * system.Cv - w**2 * system.Ca) @ q


def test_reduced_outputs_at_O_match_full(fe_sys) -> None:  # type: ignore[no-untyped-def]
    modes_only = modal_reduction(fe_sys, 20, static_correction=False)
    corrected = modal_reduction(fe_sys, 20)
    speed = 3000 * np.pi / 30
    for f_hz in (3.0, 8.0, 50.0):
        w = 2 * np.pi * f_hz
        full = _harmonic_outputs(fe_sys, w, speed)
        scale = np.abs(full).max()
        # below the 7th mode (328 Hz) 20 modes alone reproduce the transmitted loads to
        # 0.5 %: the truncated modes' static contribution to Cd/Ca is what remains ...
        err = np.abs(_harmonic_outputs(modes_only, w, speed) - full).max() / scale
        assert 1e-5 < err < 5e-3
        # ... and the residual vectors (docs/fe.md, "Static correction") carry it: the
        # remainder is of order (w / w_21)^4 times it
        assert np.abs(_harmonic_outputs(corrected, w, speed) - full).max() / scale < 1e-7


def test_modal_reduction_converges(fe_sys) -> None:  # type: ignore[no-untyped-def]
    speeds = np.array([0.0, 6000 * np.pi / 30])
    conv = modal_convergence(fe_sys, [6, 10, 20], speeds)
    err = conv.max_error()
    # the accuracy claimed in docs/fe.md for 6 and 20 modes; errors fall with basis size
    assert err[-1] < 1e-5 and err[0] < 1e-3
    assert np.all(np.diff(err) <= 1e-12)
    assert choose_n_modes(fe_sys, tol=1e-3, speeds=speeds) <= 10
    red = modal_reduction(fe_sys, 12, static_correction=False)
    assert red.dofs[0] == "q1" and red.basis.vectors.shape == (fe_sys.n_dofs, 12)
    assert np.allclose(red.M, np.eye(12)) and red.basis.n_modes is None
    # with the correction: the 12 modes, then 2 x 6 residual vectors of the six inputs
    # (G1 acts on the wheel's tilts, inputs already), M-orthonormal to them and each other
    red = modal_reduction(fe_sys, 12)
    phi = red.basis.vectors
    assert phi.shape == (fe_sys.n_dofs, 24) and red.basis.n_modes == 12
    np.testing.assert_allclose(phi.T @ (fe_sys.M @ phi), np.eye(24), atol=1e-10)
    KK = phi.T @ (fe_sys.K @ phi)
    assert np.abs(KK - np.diag(np.diag(KK))).max() < 1e-9 * np.abs(KK).max()
    f = red.basis.frequencies_hz
    assert np.all(f[12:] >= f[11] * (1 - 1e-9))  # Ritz values above the kept modes


def test_campbell_on_reduced_basis_matches_full_model(fe_sys) -> None:  # type: ignore[no-untyped-def]
    # the tracked Campbell diagram of a 12-mode basis against the full model's own
    # eigenvalues (independent dense/ARPACK solve) at a few speeds; its speed is measured
    # by benchmarks/bench_fe.py, not here
    from wheeliso.analysis.campbell import campbell

    red = modal_reduction(fe_sys, 12)
    speeds = np.linspace(0.0, 6000 * np.pi / 30, 201)
    diag = campbell(red, speeds)
    for i in (0, 100, 200):
        full = damped_frequencies(fe_sys, speeds[i], 6)
        got = np.sort(diag.frequencies_hz[i])[:6]
        np.testing.assert_allclose(got, full, rtol=1e-4)


def test_nodal_mode_shapes(fe_sys) -> None:  # type: ignore[no-untyped-def]
    modes = nodal_mode_shapes(fe_sys, n_modes=7)
    assert modes.shapes.shape == (7, fe_sys.fe.mesh.n_nodes, 6)
    base = [i for i, nid in enumerate(fe_sys.fe.mesh.node_ids) if nid >= 42]  # last station
    assert np.allclose(modes.shapes[:, base], 0.0)
    red = nodal_mode_shapes(modal_reduction(fe_sys, 12), n_modes=7, speed=100.0)
    assert red.frequencies_hz[0] > 0 and red.shapes.dtype == complex


def test_input_errors(wheel) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InputError, match="h_AO"):
        wheel_on_platform(COARSE, wheel, h_AO=0.04)  # fold reaches 0.05 below A
    with pytest.raises(InputError, match="wheel"):
        wheel_on_platform(COARSE, object())  # type: ignore[arg-type]
    with pytest.raises(InputError, match="n_modes"):
        modal_reduction(wheel_on_platform(COARSE, wheel), 0)


def test_regression_overdamped_gyroscopic_modes_are_not_frequencies(fe_sys) -> None:  # type: ignore[no-untyped-def]
    # Bug pinned: with 40 modes, Rayleigh-overdamped high modes (omega > 2/bb) coupled by
    # the gyroscope got tiny imaginary parts and were reported as the lowest frequencies
    # (error 100 %). Frequencies must converge further as modes are added.
    conv = modal_convergence(fe_sys, [20, 40], [6000 * np.pi / 30], static_correction=False)
    assert conv.errors[1, 0] < 1e-6 and conv.errors[1, 0] < conv.errors[0, 0]
    # with the residual vectors both sizes are at the reference's own accuracy (~1e-11)
    conv = modal_convergence(fe_sys, [20, 40], [6000 * np.pi / 30])
    assert np.all(conv.errors < 1e-9)
