"""Every path that chooses or certifies an FE basis carries the nearly overdamped modes.

The case of tests/fe/test_overdamped_beyond.py (7 beams of 20-segment folds, one element a
segment: 804 dofs): its seventh lowest damped frequency at rest (675.47 Hz) is the 41st
mode's, above the 40 lowest. Before, only the pipeline counted it; ``select_basis`` and
``modal_convergence`` called directly passed 8 modes against a reference missing it
(seventh frequency 947 Hz), and a study's per-design check passed the nominal's 8 modes
against the 10-mode basis, which misses it too. Now each calls
``models.overdamped.carrying``. The reference: LAPACK's ``eigh`` of the dense ``(K, M)``
with the closed-form damped frequency of each proportionally damped mode, independent of
the sparse solvers and of the counting by inertia.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.linalg as sla
from test_overdamped_beyond import _damped_at_rest, _design

from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import modal_convergence, oscillatory, select_basis
from wheeliso.models.overdamped import rayleigh_of
from wheeliso.pipeline import basis_check_speeds, speed_grid
from wheeliso.pipeline.stages import design_model
from wheeliso.study.fe_basis import NominalBasis, reduce_fe

RAYLEIGH = (1e-4, 1e-4)  # the example's aa [1/s], bb [s]


@pytest.fixture(scope="module")
def case() -> tuple[Any, Any, np.ndarray, np.ndarray]:
    design = _design()
    full = design_model(design)
    w2 = sla.eigh(full.dense().K, full.dense().M, eigvals_only=True)
    fd = _damped_at_rest(w2, *RAYLEIGH)
    exact = np.sort(fd[~np.isnan(fd)])  # every oscillatory mode is below 2 / bb: 41
    speeds = speed_grid(design, AnalysisSettings())
    return design, full, exact, speeds


def _lowest_at_rest(system: Any, n: int = 7) -> np.ndarray:
    lam = np.linalg.eigvals(system.state_matrices(0.0)[0])
    return np.sort(lam.imag[oscillatory(lam)])[:n] / (2 * np.pi)


def test_the_damping_read_from_the_matrices_is_the_designs(case) -> None:
    # bb to round-off; aa (its aa M below the round-off of bb K's entries where they
    # meet) to 1e-5, where its share of a damping ratio near 2 / bb is aa bb / 4 = 2.5e-9
    _, full, _, _ = case
    aa, bb = rayleigh_of(full)
    assert bb == pytest.approx(RAYLEIGH[1], rel=1e-12)
    assert aa == pytest.approx(RAYLEIGH[0], rel=1e-5)


@pytest.mark.parametrize("rayleigh", [None, RAYLEIGH])
def test_select_basis_called_directly_carries_them(case, rayleigh) -> None:
    # fails on the code before: 8 modes, whose seventh damped frequency is 947 Hz
    _, full, exact, speeds = case
    n, conv = select_basis(full, tol=1e-4, speeds=basis_check_speeds(speeds), n_compare=7,
                           rayleigh=rayleigh)
    assert n == exact.size == 41 and conv.n_modes == (41,)
    assert conv.reference_hz[0] == pytest.approx(exact[:7], rel=1e-6)


def test_modal_convergence_called_directly_carries_them(case) -> None:
    # fails on the code before: sizes (8, 40), its reference's seventh 947.09 Hz
    _, full, exact, speeds = case
    conv = modal_convergence(full, [8, 40], basis_check_speeds(speeds), n_compare=7)
    assert conv.n_modes == (41,)
    assert conv.reference_hz[0] == pytest.approx(exact[:7], rel=1e-6)
    assert exact[6] == pytest.approx(675.466, abs=1e-3)


def test_select_basis_refuses_in_the_pipelines_line(case, monkeypatch) -> None:
    # a reference of at most 60 vectors (8 loads x 3 blocks: 36 modes) cannot hold the 41
    import wheeliso.models.overdamped as overdamped

    _, full, _, speeds = case
    monkeypatch.setattr(overdamped, "REFERENCE_MAX_VECTORS", 60)
    with pytest.raises(InputError, match=r"^platform\.rayleigh_beta_s = 0\.0001: 1 nearly "
                                         r"overdamped mode above the 40 lowest .* every one "
                                         r"of the 41 modes below 3180 Hz; the basis check "
                                         r"verifies at most 36 .*; allowed: ") as exc:
        select_basis(full, tol=1e-4, speeds=basis_check_speeds(speeds), n_compare=7)
    assert "\n" not in str(exc.value)


def test_a_studys_per_design_check_gives_the_design_the_full_check(case) -> None:
    # fails on the code before: the nominal's 8 modes passed against the 10-mode basis
    # (error 5e-14), both missing the 41st mode
    design, full, exact, speeds = case
    red = reduce_fe(design, full, speeds, NominalBasis(n_modes=8, n_compare=7))
    assert red.full_check and red.n_modes == 41
    assert _lowest_at_rest(red.system) == pytest.approx(exact[:7], rel=1e-6)
