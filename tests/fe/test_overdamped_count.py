"""The nearly overdamped modes are counted once per mode set along each path, and the
count is handed on, not remembered by the module (models/overdamped.py, ``Carried``).

The count is Sylvester's inertia of ``K - x M`` at one or two shifts, each one QDLDL
factorisation in ``modes_below``. The pipeline counts on its 40-mode set; its frequency
check (``select_basis``, ``modal_convergence``) is handed what was carried and does not
count again. Every factorisation is seen by wrapping ``modes_below`` in wheeliso's own
module. The expected numbers are those of one direct ``beyond_the_modes`` call on the
same mode set (the factorisations the count needs), made independently of the path. The
case: the 7-beam long folds of tests/fe/test_overdamped_beyond.py (804 dofs), whose
seventh damped frequency at rest is the 41st mode's, so the set grows to 41 modes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from test_overdamped_beyond import _design

import wheeliso.models.overdamped as overdamped
from wheeliso.design.settings import AnalysisSettings
from wheeliso.models.modal_basis import modal_convergence, mode_set
from wheeliso.models.overdamped import Carried, beyond_the_modes, carrying
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import basis_check_speeds, choose_basis, speed_grid
from wheeliso.pipeline.stages import design_model
from wheeliso.study.fe_basis import NominalBasis, reduce_fe

RAYLEIGH = (1e-4, 1e-4)  # the example's aa [1/s], bb [s]


@pytest.fixture(scope="module")
def case() -> tuple[Any, Any, np.ndarray]:
    design = _design()
    full = design_model(design)
    return design, full, speed_grid(design, AnalysisSettings())


@pytest.fixture
def counted(monkeypatch) -> list[float]:
    """The shifts of every factorisation ``modes_below`` makes while a test runs."""
    shifts: list[float] = []
    real: Callable[..., Any] = overdamped.modes_below

    def counting(system: Any, x: float, *args: Any) -> Any:
        shifts.append(float(x))
        return real(system, x, *args)

    monkeypatch.setattr(overdamped, "modes_below", counting)
    return shifts


def _needed(full: Any, n_modes: int, n: int, counted: list[float]) -> int:
    """The factorisations one count on the ``n_modes`` lowest modes needs (one direct
    call), ``counted`` emptied after it."""
    beyond_the_modes(full, mode_set(full, n_modes).w2, n, RAYLEIGH)
    k = len(counted)
    counted.clear()
    return k


def test_the_pipeline_counts_once_and_its_checks_do_not_again(case, counted) -> None:
    design, full, speeds = case
    need = _needed(full, 40, 7, counted)
    assert need >= 1  # the set stops short of 2 / bb: the count factorises
    chosen = choose_basis(design, full, speeds)
    assert chosen.n_modes == 41  # grown: the count was made and carried
    assert len(counted) == need  # before the record, the checks would count again


def test_a_carried_set_is_not_counted_again_by_modal_convergence(case, counted) -> None:
    _, full, speeds = case
    modes = mode_set(full, 40)
    carried = carrying(modes, 7, RAYLEIGH, (8, 40))
    assert isinstance(carried, Carried) and carried.candidates == (41,)
    made = len(counted)
    assert made >= 1
    conv = modal_convergence(full, list(carried.candidates), basis_check_speeds(speeds),
                             n_compare=7, modes=carried, rayleigh=RAYLEIGH)
    assert len(counted) == made and conv.n_modes == (41,)
    # a record of another count (six frequencies) is no record of this one: its set is
    # counted for seven, as a plain set is
    other = Carried(modes, (8, 40), 6, RAYLEIGH)
    again = carrying(other, 7, RAYLEIGH, other.candidates)
    assert len(counted) == 2 * made and again.candidates == (41,) and again.n == 7


def test_the_same_set_given_again_is_counted_again(case, counted) -> None:
    # no state is kept between calls: a plain mode set is counted every time
    _, full, _ = case
    modes = mode_set(full, 40)
    first = carrying(modes, 7, RAYLEIGH, (8,))
    k = len(counted)
    second = carrying(modes, 7, RAYLEIGH, (8,))
    assert len(counted) == 2 * k and first.candidates == second.candidates == (41,)


def test_a_studys_per_design_check_counts_each_of_its_two_sets_once(case, counted) -> None:
    # the per-design check counts on its 10-mode set; the full check it then gives the
    # design counts on the pipeline's 40-mode set (another set, another count)
    design, full, speeds = case
    need = _needed(full, 10, 7, counted) + _needed(full, 40, 7, counted)
    red = reduce_fe(design, full, speeds, NominalBasis(n_modes=8, n_compare=7))
    assert red.full_check and red.n_modes == 41
    assert len(counted) == need


def test_the_papers_platform_per_design_check_counts_once(counted) -> None:
    # nothing is carried there; the per-design count on the 10-mode set, which stops
    # short of 2 / bb, needs its factorisations, made once (the check passes, so the
    # pipeline's own count is not made)
    design = zhou_li_2012_platform()
    full = design_model(design)
    need = _needed(full, 10, 7, counted)
    assert need >= 1
    red = reduce_fe(design, full, speed_grid(design, AnalysisSettings()),
                    NominalBasis(n_modes=8, n_compare=7))
    assert not red.full_check and len(counted) == need
