"""The response check's accurate solves are made only where they are needed
(analysis/basis_check.py): with the factor kept or factorised again, the same numbers;
a size within the tolerance of the direct solves, and the study's per-design check,
make none."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheeliso.analysis import basis_check
from wheeliso.analysis.basis_check import FullSolves, response_error, select_by_response
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import design_model, speed_grid

DESIGN = zhou_li_2012_platform()


@pytest.fixture(scope="module")
def full():  # type: ignore[no-untyped-def]
    return design_model(DESIGN)


def test_an_accurate_solve_with_the_kept_factor_or_a_new_one_is_the_same(
        full, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    # SuperLU factorises the same Z to the same factor: the kept one or one made again
    speed = 2 * np.pi * 20.0
    kept = FullSolves(full)
    direct = kept.outputs(1.0, speed)
    assert kept._kept and kept.exact == {}  # nothing refined until asked
    got, moved = kept.accurate(1.0, speed)
    monkeypatch.setattr(basis_check, "KEEP_FACTOR_BYTES", 0)
    again = FullSolves(full)
    again.outputs(1.0, speed)
    assert again._kept == {}
    np.testing.assert_array_equal(again.accurate(1.0, speed)[0], got)
    # 462 dofs, far from a resonance: the direct solve is accurate already (the
    # condition of Z times the round-off, docs/fe.md), and refinement moves it by round-off
    assert moved < 1e-12
    np.testing.assert_allclose(got, direct, rtol=0, atol=1e-10 * np.abs(direct).max())


def test_no_accurate_solve_within_the_tolerance_nor_in_the_per_design_check(full) -> None:  # type: ignore[no-untyped-def]
    sweep = speed_grid(DESIGN, AnalysisSettings())[::4]
    args = (DESIGN.wheel, check_disturbances(DESIGN.disturbances), sweep,
            DESIGN.wheel.abs_speed_range)
    red = mode_set(full, 10).reduction(8)
    solves = FullSolves(full)
    err, _ = response_error(red, solves, *args)
    assert 0 < err < 1e-4 and solves.exact == {}  # 3e-5 off: no accurate solve made
    n, check = select_by_response([(8, red)], full, *args, tol=1e-4, solves=solves)
    assert n == 8 and math.isnan(check.accurate_errors[0]) and solves.exact == {}
    assert not check.accurate and check.error == err  # the same direct solves
