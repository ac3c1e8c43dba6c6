"""The response check's floor is found only where it is needed (analysis/basis_check.py):
the refinement step made later with the kept factor, at once beyond the memory budget,
or later with the factorisation made again (a check that needs no floor), is the direct
computation ``Cd Z^-1 (B - Z X)``; a size within the tolerance, and the
study's per-design check, make none."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.analysis import basis_check
from wheeliso.analysis.basis_check import FullSolves, response_error, select_by_response
from wheeliso.analysis.response_solve import dynamic_stiffness, output_map
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import design_model, speed_grid

DESIGN = zhou_li_2012_platform()


@pytest.fixture(scope="module")
def full():  # type: ignore[no-untyped-def]
    return design_model(DESIGN)


def _direct_floor(system, speed: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """One refinement step written out: SuperLU on ``dynamic_stiffness``'s sparse sum."""
    Z = sp.csc_array(dynamic_stiffness(system, speed, speed), dtype=complex)
    lu = spla.splu(Z)
    B = np.asarray(system.B, dtype=complex)
    X = lu.solve(B)
    return np.asarray(output_map(system, speed) @ lu.solve(B - Z @ X))


@pytest.mark.parametrize(("budget", "eager"), [(basis_check.KEEP_FACTOR_BYTES, True),
                                               (0, True), (0, False)])
def test_the_floor_later_or_at_once_is_the_refinement_step(
        full, budget: int, eager: bool, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    # kept factor: made when asked; over the budget: at once, or (not eager) when asked
    # with the factorisation made again
    monkeypatch.setattr(basis_check, "KEEP_FACTOR_BYTES", budget)
    solves = FullSolves(full, eager_floor=eager)
    speed = 2 * np.pi * 20.0
    solves.outputs(1.0, speed)
    assert (solves.correction == {}) == (budget > 0 or not eager)
    got = solves.floor(1.0, speed)
    want = _direct_floor(full, speed)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6 * np.abs(want).max())
    assert 0 < np.abs(got).max() < 1e-6 * np.abs(solves.outputs(1.0, speed)).max()


def test_no_floor_within_the_tolerance_nor_in_the_per_design_check(full) -> None:  # type: ignore[no-untyped-def]
    sweep = speed_grid(DESIGN, AnalysisSettings())[::4]
    args = (DESIGN.wheel, check_disturbances(DESIGN.disturbances), sweep,
            DESIGN.wheel.abs_speed_range)
    red = mode_set(full, 10).reduction(8)
    solves = FullSolves(full)
    err, _ = response_error(red, solves, *args)
    assert 0 < err < 1e-4 and solves.correction == {}  # 3e-5 off: no refinement made
    n, check = select_by_response([(8, red)], full, *args, tol=1e-4, solves=solves)
    assert n == 8 and math.isnan(check.floors[0]) and solves.correction == {}
    assert check.error == err  # the same direct solves, the same comparison
