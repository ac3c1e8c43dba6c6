"""The peaks metric read from the basis check's sweep (study/peak_metric.py) against the
old path that solved the same reduced model again (``disturbance_response`` on the grid's
speeds inside the working range): the same systems, speeds and loads by the same
operations, so the rows must be equal bit for bit."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pytest

from wheeliso.analysis import basis_check
from wheeliso.analysis.basis_check import FullSolves, response_error
from wheeliso.analysis.response import disturbance_response
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import Imbalance, check_disturbances
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import choose_basis, design_model, speed_grid
from wheeliso.spec import Design
from wheeliso.study import evaluate as evaluate_module
from wheeliso.study import fe_basis, peak_metric
from wheeliso.study.evaluate import evaluate
from wheeliso.study.fe_basis import nominal_basis, reduce_fe

SETTINGS = AnalysisSettings(n_speeds=241)
DESIGN = replace(zhou_li_2012_platform(), reference=None)


def _variant(f: float) -> Design:
    pd = DESIGN.platform
    assert pd is not None
    p = replace(pd.platform, thickness=pd.platform.thickness * f)
    return replace(DESIGN, platform=replace(pd, platform=p))


def test_rows_read_from_the_check_equal_the_rows_solved_again(
        monkeypatch: pytest.MonkeyPatch, count_solves: Callable[[object], list[int]]) -> None:
    designs = [_variant(f) for f in (0.97, 1.0, 1.04)]
    nb = nominal_basis(DESIGN, SETTINGS)
    solved = count_solves(peak_metric)
    new = evaluate(designs, ["peaks"], settings=SETTINGS, nominal=nb)
    reused = list(solved)
    solved.clear()
    # the old path: no sweep handed on, every speed inside the range solved again
    monkeypatch.setattr(evaluate_module, "reduce_fe",
                        lambda *a: replace(reduce_fe(*a), swept=None))
    old = evaluate(designs, ["peaks"], settings=SETTINGS, nominal=nb)
    assert sum(reused) < sum(solved) and sum(solved) >= len(designs) * 10
    for a, b in zip(new, old, strict=True):
        assert a.ok and b.ok
        assert list(a.values) == list(b.values)
        np.testing.assert_array_equal(list(a.values.values()), list(b.values.values()))


def test_speeds_off_the_grid_are_solved_and_the_rest_read() -> None:
    full = design_model(DESIGN)
    speeds = speed_grid(DESIGN, SETTINGS)
    red = reduce_fe(DESIGN, full, speeds, nominal_basis(DESIGN, SETTINGS))
    assert red.swept is not None and red.swept.system is red.system
    lo, hi = DESIGN.wheel.abs_speed_range
    on = speeds[(speeds >= lo) & (speeds <= hi)]
    inside = np.sort(np.concatenate([on, 0.5 * (on[:3] + on[1:4])]))  # three off the grid
    dist = Imbalance("combined")
    got = peak_metric._read_swept(DESIGN, red.system, speeds, inside, red.swept, dist)
    want = disturbance_response(red.system, DESIGN.wheel, dist, inside)
    assert got is not None and got.orders == want.orders
    for g, w in zip(got.harmonics, want.harmonics, strict=True):
        np.testing.assert_array_equal(g.speeds, w.speeds)
        np.testing.assert_array_equal(g.inputs, w.inputs)
        np.testing.assert_array_equal(g.outputs, w.outputs)
    kept = red.swept.only(dist)  # what a job keeps: the same arrays
    assert kept is not None and kept.disturbances == (dist,)
    assert [(k, F is F0, Y is Y0) for (k, F, Y), (_, F0, Y0) in zip(
        kept.of(red.system, dist) or [], red.swept.of(red.system, dist) or [],
        strict=True)] == [(1.0, True, True)]
    assert red.swept.only(Imbalance("static")) is not None and kept.only(
        Imbalance("static")) is None
    # not the check's system, or a load it did not sweep: nothing read
    assert peak_metric._read_swept(DESIGN, full, speeds, inside, red.swept, dist) is None
    assert peak_metric._read_swept(DESIGN, red.system, speeds, inside, red.swept,
                                   Imbalance("static")) is not None
    other = replace(red.swept, disturbances=tuple(
        d for d in red.swept.disturbances if d != dist))
    assert peak_metric._read_swept(DESIGN, red.system, speeds, inside, other, dist) is None
    assert peak_metric._read_swept(DESIGN, red.system, speeds[::-1], inside, red.swept,
                                   dist) is None


def test_a_failed_check_hands_its_solves_to_the_full_check(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A design failing the nominal's response check gets the pipeline's full check on the
    direct solves and the factorisation already made: the same basis, errors and sweep as
    the full check from nothing, with fewer new factorisations."""
    full = design_model(DESIGN)
    speeds = speed_grid(DESIGN, SETTINGS)
    nb = nominal_basis(DESIGN, SETTINGS)
    handed: list[FullSolves] = []
    real = fe_basis.choose_basis

    def spy(*a, **kw):  # type: ignore[no-untyped-def]
        handed.append(kw["solves"])
        return real(*a, **kw)

    monkeypatch.setattr(fe_basis, "response_error", lambda *a: (
        response_error(*a)[0] + 1.0, ()))  # the nominal's size refused by its responses
    monkeypatch.setattr(fe_basis, "choose_basis", spy)
    factorised: list[int] = []
    splu = basis_check.spla.splu
    monkeypatch.setattr(basis_check.spla, "splu",
                        lambda A: (factorised.append(A.shape[0]), splu(A))[1])
    red = reduce_fe(DESIGN, full, speeds, nb)
    assert red.full_check and len(handed) == 1 and handed[0].transfer
    # each (order, speed) of both checks factorised once: the failed check's not again
    assert len(factorised) == len(handed[0].transfer)
    monkeypatch.undo()
    fresh = choose_basis(DESIGN, full, speeds)
    assert red.n_modes == fresh.n_modes
    assert red.response_error == fresh.response.error
    np.testing.assert_array_equal(red.system.K, fresh.system.K)
    assert red.swept is not None and red.swept.system is red.system
    assert check_disturbances(DESIGN.disturbances) == red.swept.disturbances
