"""The sparse FE path (issue 10, section 1): same numbers as the dense path, linear cost.

Golden numbers: ``tests/fe/data/fe_golden.json``, written by
``PYTHONPATH=src python tests/fe/data/make_fe_golden.py`` at commit 6556bb1 (the dense
path: dense ``eigh``, dense ``solve``, dense 2n x 2n damped eigenvalues); its
``piezo_open_hz`` rewritten on the dense path after the laminate's torsion changed
(``make_fe_golden.py piezo``, issue 22). Independent dense computations are written out
here where a test needs one.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.fe.assembly import assemble, check_constrained, constrain
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.models.modal_basis import (
    damped_frequencies,
    modal_reduction,
    oscillatory,
    select_basis,
    undamped_modes,
)
from wheeliso.models.sparse_linalg import MAX_DENSE_DOFS, factorize_spd
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import BASIS_CANDIDATES, BASIS_COMPARE, speed_grid

GOLDEN = json.loads((Path(__file__).parent / "data" / "fe_golden.json").read_text())
DESIGN = zhou_li_2012_platform()
PD = DESIGN.platform
assert PD is not None
KW = dict(h_AF=PD.h_AF, h_AO=PD.h_AO, rayleigh=PD.rayleigh)


@pytest.fixture(scope="module")
def full() -> SecondOrderSystem:
    return wheel_on_platform(PD.platform, DESIGN.wheel, **KW)  # type: ignore[arg-type]


def _hz(w2: np.ndarray) -> np.ndarray:
    return np.sqrt(w2) / (2 * np.pi)


def test_the_full_system_is_sparse_and_its_reduction_dense(full) -> None:  # type: ignore[no-untyped-def]
    assert full.is_sparse and full.n_dofs == GOLDEN["n_dofs"] == 462
    assert all(sp.issparse(a) for a in (full.M, full.C, full.K, full.G1, full.fe.expansion))
    # the stiffness of a beam mesh has a few dozen entries per row, not n
    assert full.K.nnz < 40 * full.n_dofs
    red = modal_reduction(full, 12)
    assert not red.is_sparse and isinstance(red.K, np.ndarray)
    assert isinstance(red.fe.expansion, np.ndarray)
    assert full.dense().K == pytest.approx(full.K.toarray(), abs=0)


def test_frequencies_at_4_elements_agree_with_the_dense_path_to_1e9(full) -> None:  # type: ignore[no-untyped-def]
    w2, phi = undamped_modes(full, 40)
    np.testing.assert_allclose(_hz(w2), GOLDEN["undamped_hz"], rtol=1e-9)
    # mass-normalised: Phi^T M Phi = I, Phi^T K Phi = diag(omega^2)
    np.testing.assert_allclose(phi.T @ (full.M @ phi), np.eye(40), atol=1e-9)
    np.testing.assert_allclose(phi.T @ (full.K @ phi), np.diag(w2), atol=1e-9 * w2.max())
    massless = wheel_on_platform(PD.platform, DESIGN.wheel, include_beam_mass=False, **KW)
    np.testing.assert_allclose(_hz(undamped_modes(massless, 6)[0]), GOLDEN["massless_hz"],
                               rtol=1e-9)
    piezo = piezo_platform(full, rayleigh=PD.rayleigh).system
    assert piezo.is_sparse
    np.testing.assert_allclose(_hz(undamped_modes(piezo, 20)[0]), GOLDEN["piezo_open_hz"],
                               rtol=1e-9)


def _dense_K_A(platform) -> np.ndarray:  # type: ignore[no-untyped-def]
    """K_A by the dense path written out: dense constrained K, dense solve, inverse."""
    mesh = platform.mesh(master_height=0.0)
    K, _ = assemble(mesh)
    cf = constrain(mesh)
    Kq = (cf.T.T @ K @ cf.T).toarray()
    sl = cf.node_slice(0)
    E = np.zeros((Kq.shape[0], 6))
    E[sl] = np.eye(6)
    B = np.linalg.solve(Kq, E)[sl]
    return np.linalg.inv(0.5 * (B + B.T))


@pytest.mark.parametrize("eps", [4, 8])
def test_K_A_from_the_sparse_solve_equals_the_dense_one(eps: int) -> None:
    platform = PD.platform.with_elements_per_segment(eps)
    K_A = effective_stiffness(platform).K_A
    dense = _dense_K_A(platform)
    # entries relative to the largest (the off-diagonal zeros are round-off, ~1e-12 of it);
    # 1e-9 at 4 elements (issue 10); the condition number grows as the mesh is refined and
    # the two solvers' round-off differ by 1.3e-9 of kx at 8 elements
    tol = 1e-9 if eps == 4 else 1e-8
    np.testing.assert_allclose(K_A, 0.5 * (dense + dense.T), rtol=0,
                               atol=tol * np.abs(dense).max())
    if eps == 4:
        np.testing.assert_allclose(K_A, GOLDEN["K_A"], rtol=0, atol=1e-9 * np.abs(K_A).max())


def _newton(full: SecondOrderSystem, D, lam: complex) -> complex:  # type: ignore[no-untyped-def]
    """An eigenvalue of ``lam^2 M + lam D + K`` refined by inverse iteration and the
    Rayleigh-functional Newton step on the quadratic problem itself (sparse complex LU)."""
    M, K = full.M, full.K
    x = np.ones(full.n_dofs, dtype=complex)
    for _ in range(6):
        dQ = 2 * lam * M + D
        x = spla.spsolve(sp.csc_array(lam**2 * M + lam * D + K), dQ @ x)
        x /= np.linalg.norm(x)
        lam = lam - (x.conj() @ ((lam**2 * M + lam * D + K) @ x)) / (x.conj() @ (dQ @ x))
    return complex(lam)


def test_damped_frequencies_without_a_dense_state_matrix(full) -> None:  # type: ignore[no-untyped-def]
    for speed, ref in zip(GOLDEN["check_speeds_rad_s"], GOLDEN["damped_hz"], strict=True):
        f = damped_frequencies(full, speed, BASIS_COMPARE)
        # today's dense path (ARPACK on the dense 2n x 2n A) is itself reproducible only to
        # ~7e-8 between runs (its random start vector); the sparse path is ~100x closer to
        # the refined eigenvalues below
        np.testing.assert_allclose(f, ref, rtol=5e-8)
        # the six platform modes, refined on the quadratic problem (the seventh, a local
        # mode, sits in a cluster of four within 0.3 Hz that inverse iteration can't part)
        D = full.C + speed * full.G1
        exact = np.array([_newton(full, D, 1j * 2 * np.pi * fi - 0.5e-4 * (2 * np.pi * fi)**2)
                          for fi in f[:6]])
        assert np.all(oscillatory(exact))
        np.testing.assert_allclose(f[:6], np.sort(exact.imag) / (2 * np.pi), rtol=1e-8)


def test_the_basis_check_is_unchanged_on_the_default_design(full) -> None:  # type: ignore[no-untyped-def]
    speeds = speed_grid(DESIGN, AnalysisSettings())
    check = np.array([0.0, speeds[speeds.size // 2], speeds[-1]])
    assert check == pytest.approx(GOLDEN["check_speeds_rad_s"], rel=1e-15)
    # the golden file is of bases of modes only (the dense path had no static correction)
    n_modes, conv = select_basis(full, tol=PD.modal_tolerance, speeds=check,
                                 n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES,
                                 static_correction=False)
    assert n_modes == GOLDEN["basis_n_modes"] == 10
    assert conv.n_modes == tuple(GOLDEN["basis_candidates"])
    # errors are differences from the full model's damped frequencies, so they carry the
    # dense reference's ~5e-8 scatter (test above)
    np.testing.assert_allclose(conv.max_error(), GOLDEN["basis_max_error"], rtol=0, atol=5e-8)
    # the residual vectors enlarge the Ritz space: no candidate's frequencies get worse
    n_corr, corr = select_basis(full, tol=PD.modal_tolerance, speeds=check,
                                n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES)
    assert n_corr <= n_modes
    assert np.all(corr.max_error() <= conv.max_error() + 5e-8)


def _free_free() -> tuple:  # type: ignore[type-arg]
    mesh = PD.platform.mesh(master_height=0.02)
    unclamped = replace(mesh, clamped=())
    K, M = assemble(unclamped)
    cf = constrain(unclamped)
    return cf.T.T @ K @ cf.T, cf.T.T @ M @ cf.T, cf.dofs


def test_a_mechanism_is_found_by_the_factorisation_with_a_one_line_error() -> None:
    K, M, dofs = _free_free()  # no clamps: six rigid-body modes
    with pytest.raises(InputError, match=r"not fully constrained .*mechanism involves dof "
                                         r"'n\d+_(u|r)[xyz]'") as exc:
        check_constrained(K, dofs)
    assert "\n" not in str(exc.value)
    system = SecondOrderSystem.build(M=M, K=K, dofs=dofs)
    with pytest.raises(InputError, match="K must be positive definite for a modal basis"):
        undamped_modes(system, 6)
    with pytest.raises(InputError, match="K must be positive definite"):
        damped_frequencies(system, 0.0, 6)
    # clamped, the same structure passes: the test is of the clamps, not of the mesh
    mesh = PD.platform.mesh(master_height=0.02)
    K1, _ = assemble(mesh)
    cf = constrain(mesh)
    check_constrained(cf.T.T @ K1 @ cf.T, cf.dofs)


def test_indefinite_and_unstiffened_matrices_are_refused() -> None:
    # eigenvalues 3 and -1: positive diagonal, so only the pivots can tell
    with pytest.raises(InputError, match="singular or indefinite"):
        factorize_spd(sp.csr_array([[1.0, 2.0], [2.0, 1.0]]), ("a", "b"))
    with pytest.raises(InputError, match="dof 'b' has no stiffness"):
        factorize_spd(sp.csr_array([[1.0, 0.0], [0.0, 0.0]]), ("a", "b"))
    # positive definite (eigenvalues 3, 1) passes, and solves
    f = factorize_spd(sp.csr_array([[2.0, 1.0], [1.0, 2.0]]))
    assert f.solve(np.array([3.0, 3.0])) == pytest.approx([1.0, 1.0], rel=1e-15)
    assert f.solve(np.array([3.0 + 1j, 3.0 - 1j])) == pytest.approx([1.0 + 1j, 1.0 - 1j],
                                                                    rel=1e-15)


def test_a_10k_dof_platform_builds_and_reduces() -> None:
    platform = PD.platform.with_elements_per_segment(84)
    full = wheel_on_platform(platform, DESIGN.wheel, **KW)  # type: ignore[arg-type]
    assert full.n_dofs == 10062
    red = modal_reduction(full, 20)
    f = red.basis.frequencies_hz
    # the six platform modes on the wheel barely move from 4 to 84 elements per segment
    # (cubic beam elements: the 4-element mesh is already converged to ~1e-6 there)
    np.testing.assert_allclose(f[:6], GOLDEN["undamped_hz"][:6], rtol=1e-5)
    assert effective_stiffness(platform).K_A[0, 0] == pytest.approx(GOLDEN["K_A"][0][0],
                                                                    rel=1e-5)
    # its dense first-order form is refused, naming the bound
    with pytest.raises(InputError, match=f"MAX_DENSE_DOFS = {MAX_DENSE_DOFS}"):
        full.state_matrices(0.0)


def test_small_and_strongly_damped_sparse_systems() -> None:
    # a 6-dof sparse system (the massless platform's K and M made sparse): too small for
    # ARPACK, solved densely; the same numbers as its dense twin
    massless = wheel_on_platform(PD.platform, DESIGN.wheel, include_beam_mass=False, **KW)
    small = SecondOrderSystem.build(M=sp.csr_array(massless.M), K=massless.K, C=massless.C,
                                    G1=massless.G1, dofs=massless.dofs)
    assert small.is_sparse
    np.testing.assert_allclose(damped_frequencies(small, 300.0, 6),
                               damped_frequencies(massless, 300.0, 6), rtol=1e-12)
    np.testing.assert_allclose(undamped_modes(small, 6)[0], undamped_modes(massless, 6)[0],
                               rtol=1e-12)


def test_strong_damping_falls_back_to_a_large_reduced_basis(caplog) -> None:  # type: ignore[no-untyped-def]
    # bb = 1e-3 s: every mode above 2 / bb = 318 Hz is overdamped, and hundreds of slow
    # overdamped roots near -1 / bb = -1000 1/s crowd the eigenvalues nearest 0
    full = wheel_on_platform(PD.platform, DESIGN.wheel, h_AF=PD.h_AF, h_AO=PD.h_AO,
                             rayleigh=(1e-4, 1e-3))
    with caplog.at_level("INFO", logger="wheeliso.models.modal_basis"):
        f = damped_frequencies(full, 300.0, 6)
    assert "200-mode reduction" in caplog.text
    # refined on the full quadratic problem: modes 2-5 (from the guesses of the 1.44 Hz
    # backward whirl and the 57 Hz forward whirl the iteration slides onto real roots)
    D = full.C + 300.0 * full.G1
    exact = np.array([_newton(full, D, 1j * 2 * np.pi * fi - 0.5e-3 * (2 * np.pi * fi)**2)
                      for fi in f[1:5]])
    np.testing.assert_allclose(f[1:5], np.sort(exact.imag) / (2 * np.pi), rtol=1e-8)


def test_control_on_a_mesh_past_the_dense_bound_names_the_key(tmp_path: Path) -> None:
    # the active-control study solves the full laminated model densely: past
    # MAX_DENSE_DOFS the design is refused before any solve, naming the design-file key
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline import analyze_design

    example = Path(__file__).parents[2] / "examples" / "zhou_li_2012_intelligent.toml"
    text = example.read_text().replace("elements_per_segment = 4", "elements_per_segment = 32")
    (tmp_path / "d.toml").write_text(text)
    with pytest.raises(InputError, match=r"platform.elements_per_segment = 32 gives 3822 dofs;"
                                         r" with \[control\] at most MAX_DENSE_DOFS = 2000"):
        analyze_design(*load_design(tmp_path / "d.toml"))


def test_harmonic_response_of_the_sparse_system_equals_its_dense_copy(full) -> None:  # type: ignore[no-untyped-def]
    from wheeliso.analysis.response import harmonic_response

    speeds = np.array([50.0, 300.0, 600.0])
    forcing = np.zeros((3, 6), dtype=complex)
    forcing[:, 0], forcing[:, 1] = 1.0, -1j  # a rotating force at the CoM
    sparse = harmonic_response(full, speeds, forcing)
    dense = harmonic_response(full.dense(), speeds, forcing)
    # one complex solve each (sparse LU vs LAPACK): round-off of the conditioning only
    for name in ("Fx_out", "My_out"):
        a, b = sparse.output(name), dense.output(name)
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12 * np.abs(b).max())
