"""A study's per-design check counts the nearly overdamped modes without solving them.

``study.fe_basis.reduce_fe`` sends a design whose lowest damped frequencies include
nearly overdamped modes above its mode set to the pipeline's full check, which solves its
own mode set. It used to ask ``models.overdamped.carrying``, which also solved the grown
set that nothing then read (an ARPACK run of 34 modes for 7 % of the benchmark's
variants); ``fe_basis._carried`` takes the same count and the same refusal without it.
The case: tests/fe/test_overdamped_beyond.py's design (804 dofs), whose seventh lowest
damped frequency at rest is the 41st mode's (LAPACK's ``eigh`` of the dense ``(K, M)``
there). The decision and the refusal must be ``carrying``'s own, on both sides of the
limit where it refuses.
"""

from __future__ import annotations

from typing import Any

import pytest
from test_overdamped_beyond import _design

import wheeliso.models.overdamped as overdamped
from carried_checks import counting, grows_as_carrying, refuses_as_carrying
from wheeliso.design.settings import AnalysisSettings
from wheeliso.models.modal_basis import mode_set
from wheeliso.models.overdamped import carrying
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import speed_grid
from wheeliso.pipeline.stages import design_model
from wheeliso.study import fe_basis
from wheeliso.study.fe_basis import NominalBasis, reduce_fe

RAYLEIGH = (1e-4, 1e-4)  # the design's aa [1/s], bb [s]
#: The modes below 2 / bb the case's basis must hold (its seventh damped frequency's).
NEEDED = 41


@pytest.fixture(scope="module")
def case() -> tuple[Any, Any]:
    design = _design()
    return design, design_model(design)


def _limit(monkeypatch: pytest.MonkeyPatch, most: int) -> None:
    """The reference space set so that at most ``most`` modes are verified (the 8 load
    shapes' three blocks take 24 of its vectors); both counts read it through
    ``overdamped.carried_limit``."""
    monkeypatch.setattr(overdamped, "REFERENCE_MAX_VECTORS", most + 24)


def test_the_count_is_carryings_on_a_design_that_carries(case) -> None:
    _, full = case
    modes = mode_set(full, 10)
    grown = carrying(modes, 7, RAYLEIGH, ())
    assert grown.modes is not modes and grown.candidates == (NEEDED,)
    assert fe_basis._carried(modes, 7, RAYLEIGH)


def test_the_count_is_carryings_on_a_design_that_does_not() -> None:
    # the paper's platform: its seven lowest damped frequencies are its own lowest modes'
    full = design_model(zhou_li_2012_platform())
    modes = mode_set(full, 10)
    assert carrying(modes, 7, RAYLEIGH, ()).modes is modes
    assert not fe_basis._carried(modes, 7, RAYLEIGH)


@pytest.mark.parametrize("most", [NEEDED, NEEDED - 1])
def test_the_refusal_is_carryings_on_both_sides_of_its_limit(case, monkeypatch, most) -> None:
    _, full = case
    _limit(monkeypatch, most)
    modes = mode_set(full, 10)
    if most >= NEEDED:  # carrying grows the set: the count says so, solving none
        assert grows_as_carrying(monkeypatch, modes, 7, RAYLEIGH) == (NEEDED,)
        return
    assert f"verifies at most {most} " in refuses_as_carrying(modes, 7, RAYLEIGH)


def test_the_grown_set_is_solved_once_by_the_full_check(case, monkeypatch) -> None:
    # the set carrying grows is made by modal_basis.mode_set (imported when it grows);
    # the full check grows its own 40-mode set to the 41 once; the per-design count
    # used to grow its 10-mode set to 41 too, a second ARPACK run nothing read
    design, full = case
    grown = counting(monkeypatch)
    speeds = speed_grid(design, AnalysisSettings())
    red = reduce_fe(design, full, speeds, NominalBasis(n_modes=8, n_compare=7))
    assert red.full_check and red.n_modes == NEEDED
    assert grown == [NEEDED]
