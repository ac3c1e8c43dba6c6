"""Rayleigh damping C = aa M + bb K with aa != bb (Zhou & Li 2012 Eq. 24).

For a non-spinning system with C = aa M + bb K every undamped mode phi_i (frequency w_i)
stays a mode: modal damping phi_i' C phi_i = aa + bb w_i^2 (mass-normalised phi_i), so
lambda_i = -zeta_i w_i +/- i w_i sqrt(1 - zeta_i^2) with zeta_i = aa / (2 w_i) + bb w_i / 2
and |lambda_i| = w_i. With aa = 5e-2 1/s and bb = 1e-5 s the two terms are of the same
size in the platform's first modes (ratio 0.5-2.3 at 7-16 Hz), so swapping aa and bb
(zeta ~ 1 instead of ~5e-4) or losing a factor 2 fails at once.

The undamped w_i come from scipy's symmetric-definite eigensolver on M phi = mu K phi
(mu = 1 / w^2, largest first: the form that keeps the lowest modes accurate).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from wheeliso import modal, modal_reduction, reduced_model
from wheeliso.control.piezo.loops import with_rayleigh_damping
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.assembly import assemble
from wheeliso.fe.model import wheel_on_platform

AA, BB = 5e-2, 1e-5
COARSE = FoldedBeamPlatform(elements_per_segment=2)


def _lowest_undamped(system, count: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    system = system.dense()
    mu = scipy.linalg.eigh(system.M, system.K, eigvals_only=True)[::-1][:count]
    return np.asarray(1.0 / np.sqrt(mu))


def _zeta(w: np.ndarray) -> np.ndarray:
    return AA / (2 * w) + BB * w / 2


def test_massless_platform_modal_damping_ratios(wheel) -> None:  # type: ignore[no-untyped-def]
    # beams massless: the 6 wheel-on-platform modes, a well-conditioned 12-state problem
    sys_ = wheel_on_platform(COARSE, wheel, rayleigh=(AA, BB), include_beam_mass=False)
    w = _lowest_undamped(sys_, 6)
    ratio = (AA / (2 * w)) / (BB * w / 2)
    assert np.all((ratio > 0.3) & (ratio < 3))  # both terms matter
    res = modal(sys_, 0.0)
    # eigenvalues of a 12 x 12 matrix with |lambda| spread < 3x: ~1e-14 relative
    np.testing.assert_allclose(res.damping_ratios, _zeta(w), rtol=1e-10)
    np.testing.assert_allclose(np.abs(res.eigenvalues), w, rtol=1e-10)


def test_platform_with_beam_mass_modal_damping_ratios(wheel) -> None:  # type: ignore[no-untyped-def]
    # full FE model (beam mass, local beam modes near 330 Hz): a 12-mode basis carries
    # C = aa M + bb K as diag(aa + bb w^2) exactly, so its modes have the closed-form zeta
    sys_ = wheel_on_platform(COARSE, wheel, rayleigh=(AA, BB))
    w = _lowest_undamped(sys_, 12)
    res = modal(modal_reduction(sys_, 12), 0.0)
    # |lambda| spans 47..3000 rad/s in a 24-state problem: < 1e-12 relative (observed)
    np.testing.assert_allclose(res.damping_ratios, _zeta(w), rtol=1e-9)
    np.testing.assert_allclose(np.abs(res.eigenvalues), w, rtol=1e-9)


def test_control_with_rayleigh_damping(paper_design) -> None:  # type: ignore[no-untyped-def]
    undamped = reduced_model(paper_design.wheel, paper_design.support).with_damping(
        np.zeros((6, 6)))
    sys_ = with_rayleigh_damping(undamped, AA, BB)
    w = np.sort(_lowest_undamped(sys_, 6))
    res = modal(sys_, 0.0)
    order = np.argsort(np.abs(res.eigenvalues))
    np.testing.assert_allclose(res.damping_ratios[order], _zeta(w), rtol=1e-10)


def test_base_force_balance_with_mass_proportional_damping(wheel) -> None:  # type: ignore[no-untyped-def]
    # x-force balance of the whole structure at frequency w (all nodes, clamps included,
    # P = x-momentum amplitude of wheel + beams): tau' K = 0 for a rigid translation tau,
    # so bb K exerts no net force, while aa M acts like a damper to an absolute frame:
    # (-w^2 + i w aa) P = Fx - Fx_out, i.e. Fx_out = Fx + (w^2 - i w aa) P, whatever bb.
    sys_ = wheel_on_platform(COARSE, wheel, rayleigh=(AA, BB)).dense()
    _, M = assemble(COARSE.mesh(master_height=0.02))
    X = sys_.fe.expansion
    tau = np.zeros(X.shape[0])
    tau[0::6] = 1.0
    for w in (2 * np.pi * 5.0, 2 * np.pi * 200.0):
        Z = sys_.K - w**2 * sys_.M + 1j * w * sys_.C
        q = np.linalg.solve(Z, sys_.B[:, 0])
        y = (sys_.Cd + 1j * w * sys_.Cv - w**2 * sys_.Ca) @ q
        momentum = wheel.mass * q[0] + tau @ (M @ (X @ q))
        expected = 1.0 + (w**2 - 1j * w * AA) * momentum
        # y - expected is a sum of the solve's residuals (backward stable: |r| ~ eps |Z||q|)
        # over <= n dofs
        tol = 10 * np.sqrt(sys_.n_dofs) * np.finfo(float).eps * np.linalg.norm(Z, 2) * abs(
            np.linalg.norm(q))
        assert abs(y[0] - expected) < tol
        # the aa term is far above that tolerance, so dropping it fails
        assert abs(w * AA * momentum) > 1e3 * tol
        assert y[0] != pytest.approx(1.0 + w**2 * momentum, abs=1e2 * tol)


def test_output_maps_are_the_clamp_reactions_resolved_at_O(wheel) -> None:  # type: ignore[no-untyped-def]
    # The base receives minus the clamps' reactions r = (K u + C u' + M u'') at the clamp
    # dofs, C = aa M + bb K of the assembled (unconstrained) matrices; resolved at O
    # (h_AO = 0.055 m below A) as sum F and sum (M_n + (r_n - O) x F_n) (Eq. 8 as r x F).
    # The aa M part of the clamps' reaction is ~1e-12 N here, too small for any balance
    # of forces to see; this is the test that it is there, with the right coefficient.
    sys_ = wheel_on_platform(COARSE, wheel, rayleigh=(AA, BB))
    mesh = COARSE.mesh(master_height=0.02)
    K, M = (m.toarray() for m in assemble(mesh))
    X = sys_.fe.expansion
    origin = np.array([0.0, 0.0, -0.055])

    def resultant(full: np.ndarray) -> np.ndarray:
        out = np.zeros((6, X.shape[1]))
        for node in mesh.clamped:
            rows = full[6 * node:6 * node + 6] @ X  # reaction on the structure per q
            force, moment = -rows[:3], -rows[3:]
            arm = mesh.nodes[node] - origin
            out[:3] += force
            out[3:] += moment + np.cross(arm[:, None], force, axis=0)
        return out

    Cd, Ca = resultant(K), resultant(M)
    Cv = resultant(AA * M + BB * K)
    for got, want in ((sys_.Cd, Cd), (sys_.Ca, Ca), (sys_.Cv, Cv)):
        # sums of a few products per entry: round-off ~1e-15 of the largest entry
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())
    # aa's share of Cv, the mass part, is resolvable at that tolerance
    assert np.abs(AA * Ca).max() > 1e3 * 1e-12 * np.abs(Cv).max()
