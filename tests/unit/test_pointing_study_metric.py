"""The line of sight as study metrics (issue 26, section 2: "studies (the payload metrics
below as study metrics: the optimiser can minimise the line-of-sight jitter)", section 3:
"the studies' passes_all").

The design is the stiff clamped bus of tests/unit/test_coupled_pipeline.py: the paper's
MWA on its support on a rigid body on six springs, a one-axis LOS ``tip = 2 rx + 3e-3 uy``
at the payload. Expected values come from the pipeline's own analysis of that design
(``wheeliso analyze``'s numbers, which its tests check against hand solves) read through
their definitions here: the largest line amplitude, the budget's margin over its limit,
the verdict's pass.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from test_coupled_pipeline import _design_on  # the stiff bus's design file

from wheeliso.analysis.pointing_budget import PointingBudget, requirement
from wheeliso.io.designfile.config import load_design
from wheeliso.pipeline import analyze_design
from wheeliso.study.evaluate import evaluate
from wheeliso.study.metrics import DEFAULT_METRICS, METRICS

COLUMNS = METRICS["pointing"].columns


@pytest.fixture(scope="module")
def on_bus(tmp_path_factory):
    design, settings = load_design(_design_on(tmp_path_factory.mktemp("bus"), 2e3))
    return design, settings, analyze_design(design, settings)


def test_the_pointing_columns_are_the_analysis_line_of_sight_in_urad(on_bus):
    design, settings, a = on_bus
    (row,) = evaluate([design], ["pointing"], settings=settings)
    assert row.ok, row.error
    p = a.coupled.pointing
    # the largest |A| of one line per speed (one harmonic, one LOS axis)
    peak = max(abs(x.amplitudes[0, 0]) for x in p.lines)
    assert row.values["los_peak_urad"] == pytest.approx(peak * 1e6, rel=1e-9)
    assert row.values["los_rms_speed_averaged_urad"] == pytest.approx(
        p.speed_averaged_rms()[0] * 1e6, rel=1e-9)
    assert math.isnan(row.values["los_random_rms_urad"])  # no broadband PSD
    (v,) = p.verdicts.verdicts
    assert row.values["margin_pointing"] == pytest.approx((v.limit - v.value) / v.limit,
                                                          rel=1e-9)


def test_passes_all_counts_the_pointing_budget(on_bus):
    design, settings, a = on_bus
    worst = a.coupled.pointing.worst()[0][0]
    tight = replace(design, pointing=replace(design.pointing, budget=PointingBudget(
        (requirement("APE", limit_urad=0.5 * worst * 1e6),))))
    loose, strict = evaluate([design, tight], ["criteria", "pointing"], settings=settings)
    assert loose.values["passes_all"] == 1.0 and a.verdict.passes
    # the rigid-mount criteria are the same: only the budget fails the tight design
    assert strict.values["passes_all"] == 0.0
    assert strict.values["margin_pointing"] == pytest.approx(-1.0, rel=1e-6)
    # without the pointing metric the verdict still counts the budget (as analyze does)
    (only,) = evaluate([tight], ["criteria"], settings=settings)
    assert only.values["passes_all"] == 0.0


def test_a_design_without_a_structure_has_no_pointing_values(on_bus):
    design, settings, _ = on_bus
    bare = replace(design, structure=None, pointing=None)
    (row,) = evaluate([bare], ["pointing"], settings=settings)
    assert row.ok
    assert all(np.isnan(row.values[c]) for c in COLUMNS)
    assert "pointing" in DEFAULT_METRICS


def test_a_study_never_computes_the_coupled_eigen_analyses(on_bus, monkeypatch):
    """Issue 28, "no work done twice": the metric runs the LOS stage only. With the
    coupled Campbell diagram and critical speeds made to raise, the row is the same as
    without (the LOS numbers of the analysis, first test), while the pipeline, which
    runs the eigen stage, fails: the patches reach that stage."""
    from wheeliso.pipeline import coupled

    design, settings, _ = on_bus
    (free,) = evaluate([design], ["criteria", "pointing"], settings=settings)

    def never(*args, **kwargs):
        raise AssertionError("the coupled eigen analyses were computed")

    for name in ("campbell", "wheels_critical_speeds", "coupled_eigen_stage"):
        monkeypatch.setattr(coupled, name, never)
    (row,) = evaluate([design], ["criteria", "pointing"], settings=settings)
    assert row.ok, row.error
    assert row.values == free.values
    assert not math.isnan(row.values["los_peak_urad"])
    with pytest.raises(AssertionError, match="eigen analyses"):
        analyze_design(design, settings)
