"""The FE basis check's floor and its work done once (issue 28 section 2).

Sources: the Rayleigh functional is checked against LAPACK's eigenpairs of a small dense
problem (an independent solver); the frequency check's floor and the response check's
accurate solves by simulating a solver's round-off (the reference perturbed, its vectors
exact) on the paper's platform, and on a fine mesh where ARPACK's own error reaches the
tolerance (slow); the reuse by counting factorisations and meshes.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse as sp

import wheeliso.models.damped as damped
import wheeliso.models.sparse_linalg as sl
from wheeliso.analysis import basis_check
from wheeliso.analysis.basis_check import FullSolves, _reduced_harmonics, select_by_response
from wheeliso.analysis.response import disturbance_response
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.errors import InputError
from wheeliso.fe.model import isolator_mesh, wheel_on_platform
from wheeliso.models.modal_basis import modal_reduction, mode_set, select_basis
from wheeliso.models.sparse_linalg import factorize_spd, rayleigh_functional
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import BASIS_CANDIDATES, BASIS_COMPARE, design_model, speed_grid
from wheeliso.study.evaluate import mass_values

DESIGN = zhou_li_2012_platform()
PD = DESIGN.platform
assert PD is not None


@pytest.fixture(scope="module")
def full():  # type: ignore[no-untyped-def]
    return design_model(DESIGN)


def _check_speeds() -> np.ndarray:
    speeds = speed_grid(DESIGN, AnalysisSettings())
    return np.array([0.0, speeds[speeds.size // 2], speeds[-1]])


def _gyroscopic(n: int = 8, damping: float = 0.0):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(3)
    A = rng.standard_normal((n, n))
    K = A @ A.T + n * np.eye(n)
    M = np.diag(rng.uniform(1.0, 2.0, n))
    G = rng.standard_normal((n, n))
    D = 0.3 * (G - G.T) + damping * K
    return M, D, K


def _lapack_pairs(M, D, K):  # type: ignore[no-untyped-def]
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ D]])
    lam, Z = np.linalg.eig(A)
    return lam, Z[:n]


@pytest.mark.parametrize("damping", [0.0, 1e-3])
def test_the_rayleigh_functional_recovers_an_eigenvalue_from_its_vector(damping: float) -> None:
    M, D, K = _gyroscopic(damping=damping)
    lam, X = _lapack_pairs(M, D, K)
    # an eigenvalue off by 1e-4 (a solve's error), its vector exact: the functional of the
    # vector is the eigenvalue, to LAPACK's accuracy
    off = lam * (1 + 1e-4)
    np.testing.assert_allclose(rayleigh_functional(M, D, K, off, X), lam, rtol=1e-10)
    # a vector off by 1e-4: second order without damping (Hermitian), first order times
    # the damping with it
    rng = np.random.default_rng(5)
    Xp = X + 1e-4 * np.linalg.norm(X, axis=0) * rng.standard_normal(X.shape)
    err = np.abs(rayleigh_functional(M, D, K, lam, Xp) - lam) / np.abs(lam)
    assert err.max() < (1e-6 if damping == 0.0 else 1e-6 + 1e-4 * damping * 100)
    assert err.max() > 1e-12  # the perturbation did reach it


def _arpack_route(monkeypatch: pytest.MonkeyPatch) -> None:
    """The reference by ARPACK (the route where the projected one does not converge)."""
    monkeypatch.setattr(damped, "projected_reference", lambda *a, **kw: None)


def _perturbed(monkeypatch: pytest.MonkeyPatch, rel: float) -> None:
    """ARPACK's eigenvalues off by ``rel`` (a solver's round-off), its vectors exact; the
    reference taken by ARPACK."""
    _arpack_route(monkeypatch)
    real = sl.lowest_damped_eigenvalues

    def off(M, D, factor, k, *, vectors=False):  # type: ignore[no-untyped-def]
        out = real(M, D, factor, k, vectors=vectors)
        if vectors:
            return out[0] * (1 + rel), out[1]
        return out * (1 + rel)

    monkeypatch.setattr(damped, "lowest_damped_eigenvalues", off)


def test_a_reference_off_by_round_off_is_refined_and_the_size_is_kept(
        full, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    kw = dict(tol=PD.modal_tolerance, speeds=_check_speeds(), n_compare=BASIS_COMPARE,
              candidates=BASIS_CANDIDATES)
    _arpack_route(monkeypatch)
    n0, conv0 = select_basis(full, **kw)  # type: ignore[arg-type]
    assert conv0.floor is not None and conv0.floor.max() < 1e-8  # ARPACK accurate here
    assert not conv0.at_floor(PD.modal_tolerance).any()
    _perturbed(monkeypatch, 1e-3)  # ten times the tolerance
    n1, conv1 = select_basis(full, **kw)  # type: ignore[arg-type]
    assert np.all(conv1.max_error() > PD.modal_tolerance)  # every size "fails"...
    assert conv1.floor is not None and conv1.beyond_floor is not None
    np.testing.assert_allclose(conv1.floor, 1e-3, rtol=1e-3)  # ...by the reference's error
    assert n1 == n0 and conv1.at_floor(PD.modal_tolerance)[conv1.n_modes.index(n1)]


def test_a_basis_too_small_fails_even_with_the_floor(
        full, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    _perturbed(monkeypatch, 1e-6)  # a floor of 1e-6 cannot hide an error of 1e-4
    kw = dict(speeds=_check_speeds(), n_compare=BASIS_COMPARE)
    # 8 modes alone are 1.1e-4 off the full model (the golden file): refused at 1e-5
    with pytest.raises(InputError, match=r"not reached with up to 8 modes .*full model's own"):
        select_basis(full, tol=1e-5, candidates=(8,), static_correction=False,
                     **kw)  # type: ignore[arg-type]
    n, _ = select_basis(full, tol=1e-5, candidates=(8, 30), static_correction=False,
                        **kw)  # type: ignore[arg-type]
    assert n == 30  # 3.3e-8 (the golden file)


@pytest.mark.slow
def test_on_a_fine_mesh_the_check_converges_to_the_solvers_accuracy(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # 64 elements per segment (7662 dofs): ARPACK's frequencies through K^-1 are 2.2e-5
    # off at 326 Hz, every candidate's error sits at 2.3e-5; against the refined
    # frequencies 8 modes are within 1.3e-6: once that error is allowed for, within 1e-5
    platform = PD.platform.with_elements_per_segment(64)
    system = wheel_on_platform(platform, DESIGN.wheel, h_AF=PD.h_AF, h_AO=PD.h_AO,
                               rayleigh=PD.rayleigh)
    kw = dict(tol=1e-5, speeds=_check_speeds(), n_compare=BASIS_COMPARE,
              candidates=BASIS_CANDIDATES)
    # the projected reference has no solve's round-off in its frequencies: 8 modes are
    # within 1e-5 of it outright
    n, conv = select_basis(system, **kw)  # type: ignore[arg-type]
    assert n == 8 and conv.max_error()[0] < 1e-9 and not conv.at_floor(1e-5)[0]
    _arpack_route(monkeypatch)
    n, conv = select_basis(system, **kw)  # type: ignore[arg-type]
    assert conv.floor is not None and conv.beyond_floor is not None
    assert np.all(conv.max_error() > 1e-5) and conv.floor.max() > 1e-5
    assert n == 8 and conv.at_floor(1e-5)[0]


def test_the_reduced_sweep_of_the_check_is_the_response_sweep(full) -> None:  # type: ignore[no-untyped-def]
    red = mode_set(full, 10).reduction(8)
    speeds = speed_grid(DESIGN, AnalysisSettings())[::6]
    dists = check_disturbances(DESIGN.disturbances)
    got = _reduced_harmonics(red, DESIGN.wheel, dists, speeds)
    want = []
    for d in dists:
        r = disturbance_response(red, DESIGN.wheel, d, speeds)
        want += list(zip(r.orders, r.harmonics, strict=True))
    assert len(got) == len(want)
    for (k, F, Y), (k0, h) in zip(got, want, strict=True):
        assert k == k0
        np.testing.assert_array_equal(F, h.inputs)
        np.testing.assert_allclose(Y, h.outputs, rtol=1e-12, atol=1e-12 * np.abs(Y).max())


def test_the_response_check_sees_past_the_direct_solves_error_not_a_small_basis(
        full, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    """The direct solves given an error of 1e-3 (a solver's round-off simulated; on 128
    elements per segment it is 1e-2, tests/fe/test_accurate_reference.py): the corrected
    8 modes, 3.6e-5 from the model (at 462 dofs the direct solves are accurate:
    tests/fe/test_lazy_accurate.py), pass against the accurate solves, their error theirs;
    modes alone, 1-6 % off, are refused naming the model's size."""
    sweep = speed_grid(DESIGN, AnalysisSettings())[::4]
    args = (full, DESIGN.wheel, check_disturbances(DESIGN.disturbances), sweep,
            DESIGN.wheel.abs_speed_range)
    corrected = [(8, modal_reduction(full, 8))]
    n, clean = select_by_response(corrected, *args, tol=1e-4)
    assert not clean.accurate and 3e-5 < clean.error < 1e-4
    real = FullSolves.outputs
    monkeypatch.setattr(basis_check.FullSolves, "outputs",
                        lambda self, o, s: real(self, o, s) * (1 + 1e-3))
    n, check = select_by_response(corrected, *args, tol=1e-4)
    assert n == 8 and check.accurate and check.errors[0] > 9e-4
    # the model's error, not 1e-3: the two references differ by the direct solves' own
    # error at 462 dofs (8e-11 measured at the check's resonances)
    assert check.error == pytest.approx(clean.error, abs=1e-9)
    alone = [(8, modal_reduction(full, 8, static_correction=False))]
    with pytest.raises(InputError, match=r"not reached by the responses .* full model of "
                                         r"462 dofs solved accurately") as exc:
        select_by_response(alone, *args, tol=1e-4)
    assert "\n" not in str(exc.value) and "docs/fe.md" in str(exc.value)


def test_the_build_and_the_modes_factorise_k_once(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []
    real = sl._factorize
    monkeypatch.setattr(sl, "_FACTORED", {})
    monkeypatch.setattr(sl, "_factorize", lambda *a: calls.append(1) or real(*a))
    system = design_model(DESIGN)  # the positive-definiteness check
    mode_set(system, 10)  # the modes and the residual vectors
    assert len(calls) == 1
    K2 = sp.csr_array(system.K * 2.0)  # another matrix: factorised anew
    assert factorize_spd(K2) is not factorize_spd(system.K) and len(calls) == 2


def test_the_mass_metric_reads_the_models_mesh(monkeypatch: pytest.MonkeyPatch) -> None:
    d = replace(DESIGN, platform=replace(PD, platform=PD.platform.with_elements_per_segment(5)))
    pd = d.platform
    assert pd is not None
    fresh = pd.platform.mesh()  # independent of the cache: built here
    values = mass_values(d)
    assert values["platform_beam_mass_kg"] == pytest.approx(fresh.total_beam_mass(), rel=1e-14)
    assert values["isolator_mass_kg"] == pytest.approx(
        fresh.total_beam_mass() + fresh.discrete_mass(), rel=1e-14)
    assert isolator_mesh(pd.platform, pd.h_AF) is isolator_mesh(pd.platform, pd.h_AF)
    built = []
    monkeypatch.setattr(type(pd.platform), "mesh",
                        lambda self, **kw: built.append(1) or fresh)
    design_model(d)  # the model's mesh is the metric's
    assert built == []


def test_a_failed_eigenvector_step_falls_back_to_the_eigenvalues(full, monkeypatch):
    """ARPACK's dneupd can fail to reorder its Schur form when the eigenvectors are asked
    for (a fresh CI environment, the hexapod optimisation's study): the reference
    frequencies are then ARPACK's eigenvalues without the refinement (no floor), not an
    internal error."""
    import scipy.sparse.linalg as spla

    real = sl.lowest_damped_eigenvalues

    def flaky(*args, vectors=False, **kw):  # type: ignore[no-untyped-def]
        if vectors:
            raise spla.ArpackError(1)
        return real(*args, vectors=vectors, **kw)

    monkeypatch.setattr(damped, "lowest_damped_eigenvalues", flaky)
    f, refined = damped.reference_frequencies(full, 0.0, 6)
    assert refined is None
    assert f == pytest.approx(damped.damped_frequencies(full, 0.0, 6), rel=1e-12)


def test_the_summary_says_when_the_basis_passed_at_the_solvers_floor():
    """io/reports/platform_summary: a size that passed only once the reference's own error
    was allowed for is said to have converged to the solver's accuracy, not "within tol"."""
    from types import SimpleNamespace

    from wheeliso.io.reports.platform_summary import ModalBasisRow, _at_floor

    conv = SimpleNamespace(n_modes=[8, 12], at_floor=lambda tol: np.array([True, False]))
    assert _at_floor(conv, 8, 1e-4) and not _at_floor(conv, 12, 1e-4)
    assert not _at_floor(conv, 16, 1e-4) and not _at_floor(conv, 8, None)
    row = ModalBasisRow(8, 1e-4, (0.0,), (8, 12), (2e-4, 1e-6), 12, None, True)
    assert "converged to the solver's accuracy" in row.words()
    plain = ModalBasisRow(8, 1e-4, (0.0,), (8, 12), (2e-5, 1e-6), 12, None)
    assert "solver" not in plain.words() and "within 0.0001 (relative)" in plain.words()
