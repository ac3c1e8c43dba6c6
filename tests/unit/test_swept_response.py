"""The pipeline's responses on the chosen basis read from the basis check's sweep
(analysis/basis_sweep.py ``swept_response``) against solving them again
(``disturbance_response`` on the whole grid, the path before): the same systems, speeds
and loads by the same operations, so every array must be equal bit for bit, with none,
one or several speeds off the sweep's grid (the critical speeds the pipeline adds), for
the imbalances and a harmonic table of three orders. Where the sweep is not of that
system or load, everything is solved."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pytest

from wheeliso.analysis import basis_sweep
from wheeliso.analysis.basis_sweep import sweep, swept_response
from wheeliso.analysis.response import DisturbanceResponse, disturbance_response
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import HarmonicTable, Imbalance
from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import analyze_design, design_model, speed_grid
from wheeliso.pipeline import platform as platform_stage

TABLE = HarmonicTable(
    orders=(1.0, 2.0, 5.3), radial_force=(1e-6, 5e-7, 2e-7), axial_force=(1e-6, 5e-7, 2e-7),
    radial_torque=(1e-7, 5e-8, 2e-8), radial_force_phase=(0.0, 0.3, 1.0),
    axial_force_phase=(0.0, 0.5, 2.0), radial_torque_phase=(0.1, 0.2, 0.3))
LOADS = (Imbalance("static"), Imbalance("combined"), TABLE)


def _small_design():  # type: ignore[no-untyped-def]
    d = replace(zhou_li_2012_platform(), reference=None)
    pd = d.platform
    assert pd is not None
    return replace(d, platform=replace(pd, platform=pd.platform.with_elements_per_segment(2)))


DESIGN = _small_design()
SETTINGS = AnalysisSettings(n_speeds=121)


def _equal(a: DisturbanceResponse, b: DisturbanceResponse) -> None:
    assert (a.name, a.description, a.orders, a.input_names, a.output_names) == (
        b.name, b.description, b.orders, b.input_names, b.output_names)
    np.testing.assert_array_equal(a.speeds, b.speeds)
    for g, w in zip(a.harmonics, b.harmonics, strict=True):
        for field in ("speeds", "frequencies", "inputs", "dofs", "outputs"):
            np.testing.assert_array_equal(getattr(g, field), getattr(w, field))
        assert (g.input_names, g.output_names) == (w.input_names, w.output_names)


@pytest.mark.parametrize("off", [0, 1, 2, 3])
def test_rows_read_from_the_sweep_equal_the_rows_solved_again(off: int) -> None:
    speeds = speed_grid(DESIGN, SETTINGS)
    red = mode_set(design_model(DESIGN), 40).reduction(8)
    swept = sweep(red, DESIGN.wheel, LOADS, speeds)
    extra = (0.37 * speeds[1:-1:13] + 0.63 * speeds[2::13])[:off]  # off the grid
    grid = np.union1d(speeds, extra)
    for dist in LOADS:
        _equal(swept_response(swept, red, DESIGN.wheel, dist, grid),
               disturbance_response(red, DESIGN.wheel, dist, grid))


def test_a_sweep_of_another_system_or_load_is_not_read(
        count_solves: Callable[[object], list[int]]) -> None:
    speeds = speed_grid(DESIGN, SETTINGS)
    ms = mode_set(design_model(DESIGN), 40)
    red = ms.reduction(8)
    swept = sweep(red, DESIGN.wheel, LOADS[:1], speeds)
    real = basis_sweep.disturbance_response
    solved = count_solves(basis_sweep)
    for system, dist in ((red, LOADS[0]), (ms.reduction(10), LOADS[0]), (red, LOADS[1]),
                         (red, Imbalance("static"))):  # equal, but not the load swept
        solved.clear()
        got = swept_response(swept, system, DESIGN.wheel, dist, speeds)
        _equal(got, real(system, DESIGN.wheel, dist, speeds))
        assert solved == ([] if system is red and dist is LOADS[0] else [speeds.size])


def test_the_pipeline_reads_the_check_s_sweep(
        monkeypatch: pytest.MonkeyPatch, count_solves: Callable[[object], list[int]]) -> None:
    """``analyze_design`` on an FE design: its responses equal those of the same run
    given no sweep (every speed solved again), with only the critical speeds off the grid
    solved."""
    solved = count_solves(basis_sweep)
    new = analyze_design(DESIGN, SETTINGS)
    reused = list(solved)
    solved.clear()
    stage = platform_stage.select_basis_stage
    monkeypatch.setattr(platform_stage, "select_basis_stage",
                        lambda *a, **kw: replace(stage(*a, **kw), swept=None))
    old = analyze_design(DESIGN, SETTINGS)
    n = len(DESIGN.disturbances)
    # the reduced model beside solves its whole grid in both runs; the FE basis only its
    # critical speeds off the grid (a lone one twice: a batch) where it reads the sweep
    assert len([k for k in reused if k > 4]) == n and 0 < len(reused) - n <= n
    assert len([k for k in solved if k > 4]) == 2 * n
    assert list(new.responses) == list(old.responses)
    for name in new.responses:
        _equal(new.responses[name], old.responses[name])
        _equal(new.rigid_mount[name], old.rigid_mount[name])
