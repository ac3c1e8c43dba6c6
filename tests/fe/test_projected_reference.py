"""The basis check's reference frequencies by projection (models/damped.py
``projected_reference``, issue 28 section 2).

Sources: LAPACK's eigenvalues of the dense first-order form of a small, well-conditioned
sparse system (an independent solver, accurate there to ~1e-13); on the paper's platform,
ARPACK's reference (the other route, through ``K^-1``) within its own estimated error.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import wheeliso.models.damped as damped
from wheeliso.design.settings import AnalysisSettings
from wheeliso.models.modal_basis import modal_convergence, mode_set
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import BASIS_COMPARE, design_model, speed_grid

N = 80
N_COMPARE = 6


def _chain(extra_damping: bool = False) -> SecondOrderSystem:
    """A clamped chain of N masses with Rayleigh damping, a gyroscopic pair on its tip's two
    dofs and a damper on a dof its input loads; ``extra_damping``: a damping on every dof
    besides (outside the load patterns)."""
    rng = np.random.default_rng(11)
    k = rng.uniform(1e4, 3e4, N)
    K = sp.diags_array([np.r_[k[:-1] + k[1:], k[-1]], -k[1:], -k[1:]], offsets=[0, 1, -1])
    M = sp.diags_array(rng.uniform(0.5, 1.5, N))
    C = 0.02 * M + 1e-5 * K
    C = C + sp.csr_array(([3.0], ([N // 2], [N // 2])), shape=(N, N))  # a local damper
    if extra_damping:
        C = C + sp.diags_array(rng.uniform(0.0, 2.0, N))
    G = sp.csr_array(([0.8, -0.8], ([N - 2, N - 1], [N - 1, N - 2])), shape=(N, N))
    B = np.zeros((N, 2))
    B[N // 2, 0] = B[N - 1, 1] = 1.0
    return SecondOrderSystem.build(M=sp.csr_array(M), K=sp.csr_array(K), C=sp.csr_array(C),
                                   G1=G, B=B, inputs=["F1", "F2"],
                                   dofs=[f"x{i}" for i in range(N)], name="chain")


def _lapack(system: SecondOrderSystem, speed: float) -> np.ndarray:
    lam = np.linalg.eigvals(system.dense().state_matrices(speed)[0])
    return np.sort(lam.imag[damped.oscillatory(lam)])[:N_COMPARE] / (2 * np.pi)


def test_the_projected_reference_is_the_full_models_eigenvalues() -> None:
    system = _chain()
    modes = mode_set(system, 30)
    speeds = np.array([0.0, 300.0, 900.0])
    got = damped.projected_reference(system, modes.phi, modes.blocks(damped.REFERENCE_BLOCKS),
                                     speeds, N_COMPARE)
    assert got is not None
    ref, own = got
    for i, w in enumerate(speeds):
        np.testing.assert_allclose(ref[i], _lapack(system, w), rtol=1e-10)
    assert own.max() <= damped.REFERENCE_RTOL
    # the gyroscopic pair does split the tip's frequencies: the speeds differ
    assert np.abs(ref[2] - ref[0]).max() > 1e-4 * ref[0].max()


def test_a_damping_outside_the_load_patterns_is_left_to_arpack() -> None:
    system = _chain(extra_damping=True)
    modes = mode_set(system, 30)
    speeds = np.array([0.0, 900.0])
    assert damped.projected_reference(system, modes.phi, modes.blocks(damped.REFERENCE_BLOCKS),
                                      speeds, N_COMPARE) is None
    conv = modal_convergence(system, [30], speeds, n_compare=N_COMPARE, modes=modes)
    for i, w in enumerate(speeds):  # ARPACK's route: the full model's frequencies still
        np.testing.assert_allclose(conv.reference_hz[i], _lapack(system, w), rtol=1e-9)


def test_on_the_papers_platform_it_agrees_with_arpacks_reference() -> None:
    design = zhou_li_2012_platform()
    full = design_model(design)
    modes = mode_set(full, 40)
    grid = speed_grid(design, AnalysisSettings())
    speeds = np.array([0.0, grid[grid.size // 2], grid[-1]])
    got = damped.projected_reference(full, modes.phi, modes.blocks(damped.REFERENCE_BLOCKS),
                                     speeds, BASIS_COMPARE)
    assert got is not None
    ref, own = got
    for i, w in enumerate(speeds):
        f, refined = damped.reference_frequencies(full, w, BASIS_COMPARE,
                                                  stiffness=modes.stiffness)
        assert refined is not None
        arpack_own = np.abs(f - refined) / f
        # within the two references' own errors (each estimated) and LAPACK-level slack
        assert np.all(np.abs(ref[i] - f) / f
                      <= damped.FLOOR_FACTOR * (arpack_own + own[i]) + 1e-10)
    assert own.max() < 1e-8


def test_against_it_a_basis_too_small_still_fails() -> None:
    from wheeliso.errors import InputError
    from wheeliso.models.modal_basis import select_basis

    design = zhou_li_2012_platform()
    full = design_model(design)
    grid = speed_grid(design, AnalysisSettings())
    kw = dict(speeds=np.array([0.0, grid[grid.size // 2], grid[-1]]),
              n_compare=BASIS_COMPARE, static_correction=False)
    # 8 modes alone are 1.1e-4 off the full model (the golden file): refused at 1e-5
    with pytest.raises(InputError, match=r"not reached with up to 8 modes"):
        select_basis(full, tol=1e-5, candidates=(8,), **kw)  # type: ignore[arg-type]
    n, conv = select_basis(full, tol=1e-5, candidates=(8, 30), **kw)  # type: ignore[arg-type]
    assert n == 30 and not conv.at_floor(1e-5).any()


@pytest.mark.parametrize(("tol", "corrected"), [(1e-4, True), (1e-5, False)])
def test_growth_chooses_what_every_candidate_would(tol: float, corrected: bool) -> None:
    from wheeliso.models.modal_basis import select_basis
    from wheeliso.pipeline import BASIS_CANDIDATES

    design = zhou_li_2012_platform()
    full = design_model(design)
    grid = speed_grid(design, AnalysisSettings())
    kw = dict(tol=tol, speeds=np.array([0.0, grid[grid.size // 2], grid[-1]]),
              n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES,
              modes=mode_set(full, 40), static_correction=corrected)
    n_all, every = select_basis(full, **kw)  # type: ignore[arg-type]
    n_grown, grown = select_basis(full, every=False, **kw)  # type: ignore[arg-type]
    assert n_grown == n_all
    k = len(grown.n_modes)
    assert grown.n_modes == every.n_modes[:k] and grown.n_modes[-1] >= n_all
    np.testing.assert_array_equal(grown.errors, every.errors[:k])
    if corrected:  # the first candidate passes: no other is solved
        assert grown.n_modes == (BASIS_CANDIDATES[0],)
    else:  # modes alone: 16 the first within 1e-5 (8.8e-6, the golden file)
        assert n_grown == 16 and grown.n_modes == (8, 10, 12, 16)


def test_the_pipeline_records_the_frequencies_of_the_size_the_responses_chose(
        monkeypatch: pytest.MonkeyPatch) -> None:
    import wheeliso.pipeline.platform as platform
    from wheeliso.analysis.basis_check import select_by_response
    from wheeliso.pipeline import BASIS_CANDIDATES, choose_basis

    def second(reductions, *args):  # type: ignore[no-untyped-def]
        # the responses refuse the first size: the second is taken
        return select_by_response(list(reductions)[1:], *args)

    monkeypatch.setattr(platform, "select_by_response", second)
    design = zhou_li_2012_platform()
    chosen = choose_basis(design, design_model(design),
                          speed_grid(design, AnalysisSettings()))
    assert chosen.n_modes == BASIS_CANDIDATES[1]
    assert chosen.convergence.n_modes == BASIS_CANDIDATES[:2]


def test_the_reference_on_fewer_modes_is_the_same() -> None:
    # the truncated modes are in the blocks' series: the 16-mode space (the pipeline's)
    # gives the 40-mode space's frequencies to well within either's use
    from wheeliso.models.basis_vectors import residual_blocks

    design = zhou_li_2012_platform()
    full = design_model(design)
    modes = mode_set(full, 40)
    grid = speed_grid(design, AnalysisSettings())
    speeds = np.array([0.0, grid[grid.size // 2], grid[-1]])
    k = damped.REFERENCE_MODES
    few = damped.projected_reference(
        full, modes.phi[:, :k], residual_blocks(full, modes.phi[:, :k], modes.stiffness,
                                                modes.static(), damped.REFERENCE_BLOCKS),
        speeds, BASIS_COMPARE)
    every = damped.projected_reference(full, modes.phi, modes.blocks(damped.REFERENCE_BLOCKS),
                                       speeds, BASIS_COMPARE)
    assert few is not None and every is not None
    np.testing.assert_allclose(few[0], every[0], rtol=1e-10)
    conv = modal_convergence(full, [8], speeds, n_compare=BASIS_COMPARE, modes=modes)
    np.testing.assert_array_equal(conv.reference_hz, few[0])  # the one the check takes
