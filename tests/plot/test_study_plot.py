"""Study figures: the grid's pass/fail boundary sits on the cell edges between passing and
failing designs, failing cells are hatched, limits are drawn where they are; every kind
has a figure."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from wheeliso.study.kinds import KINDS, Parameter, StudyOutcome

pytest.importorskip("matplotlib")

X = Parameter("platform.strip_thickness_m", 2.0, values=(1.0, 2.0, 3.0))
Y = Parameter("platform.strip_width_m", 20.0, values=(10.0, 20.0))


def _grid_table(ok: np.ndarray) -> pd.DataFrame:
    rows = [{"point": i, X.key: x, Y.key: y, "m": x * y, "passes_all": float(ok[j, k]),
             "error": ""}
            for i, (j, k, x, y) in enumerate((j, k, x, y) for k, x in enumerate(X.values)
                                             for j, y in enumerate(Y.values))]
    return pd.DataFrame(rows)


def test_every_kind_has_a_figure():
    from wheeliso.plot.study import FIGURES

    assert set(KINDS) <= set(FIGURES)


def test_grid_boundary_and_hatching_follow_the_failing_cells():
    from matplotlib.patches import Rectangle

    ok = np.array([[0, 1, 1], [0, 0, 1]])  # rows: widths 10, 20; columns: t 1, 2, 3
    out = StudyOutcome(kind="grid", table=_grid_table(ok), best={X.key: 2.0, Y.key: 10.0},
                       plot_settings={"metric": "m"})
    fig = out.plot([X, Y])
    ax = fig.axes[0]
    hatched = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_hatch()
               and p.get_width() > 0]
    corners = sorted((p.get_x(), p.get_y()) for p in hatched)
    # cell edges at midpoints between the values: t 0.5|1.5|2.5|3.5, b 5|15|25 (the keys'
    # metres drawn in millimetres: x 1000)
    assert corners == [(500.0, 5000.0), (500.0, 15000.0), (1500.0, 15000.0)]
    lines = [ln for ln in ax.lines if len(ln.get_xdata()) == 2 and ln.get_color() == "white"]
    segs = sorted((tuple(ln.get_xdata()), tuple(ln.get_ydata())) for ln in lines)
    # between t 1 | 2 at b 10 (x = 1.5), between t 2 | 3 at b 20 (x = 2.5), and between
    # b 10 | 20 at t 2 (y = 15, x from 1.5 to 2.5)
    assert segs == [((1500.0, 1500.0), (5000.0, 15000.0)),
                    ((1500.0, 2500.0), (15000.0, 15000.0)),
                    ((2500.0, 2500.0), (15000.0, 25000.0))]
    star = [ln for ln in ax.lines if ln.get_marker() == "*"]
    assert (star[0].get_xdata()[0], star[0].get_ydata()[0]) == (2000.0, 10000.0)


def test_tolerance_limits_near_the_draws_are_lines_far_ones_named():
    rng = np.random.default_rng(0)
    v = 10.0 + rng.standard_normal(51)
    table = pd.DataFrame({"point": range(51), X.key: 1.0, "near_Hz": v,
                          "limit_near_Hz": 12.0, "margin_near": 1.0, "far_Hz": v,
                          "limit_far_Hz": 100.0, "margin_far": 1.0, "passes_all": 1.0,
                          "error": ""})
    out = StudyOutcome(kind="tolerance", table=table,
                       numbers={"pass probability, all criteria": 1.0})
    fig = out.plot([X])
    near, far = fig.axes
    assert [ln.get_xdata()[0] for ln in near.lines if ln.get_color() == "tab:red"] == [12.0]
    assert near.get_xlim()[1] > 12.0
    assert not [ln for ln in far.lines if ln.get_color() == "tab:red"]
    assert [t.get_text() for t in far.texts] == ["limit 100 Hz \u2192"]


def test_sample_figure_has_a_panel_per_parameter():
    table = pd.DataFrame({"point": range(4), X.key: [1.0, 2.0, 3.0, 1.5],
                          Y.key: [10.0, 12.0, 14.0, 16.0], "m": [1.0, 2.0, 3.0, math.nan],
                          "passes_all": [1.0, 0.0, 1.0, math.nan],
                          "error": ["", "", "", "failed"]})
    out = StudyOutcome(kind="sample", table=table, best={X.key: 1.0, Y.key: 10.0},
                       plot_settings={"metric": "m"})
    fig = out.plot([X, Y])
    assert [ax.get_xlabel() for ax in fig.axes] == [X.label, Y.label]
    green = [ln for ln in fig.axes[0].lines if ln.get_color() == "tab:green"]
    assert list(green[0].get_xdata()) == [1000.0, 3000.0]  # m drawn in mm


def test_study_figures_speak_words_in_display_units():
    # the keys' metres shown in mm, the metric columns in words with their unit
    thick = Parameter("platform.strip_thickness_m", 1.5e-3, values=(1.2e-3, 1.5e-3))
    width = Parameter("platform.strip_width_m", 1e-2, values=(8e-3, 1e-2))
    assert (thick.label, width.label) == ("strip thickness [mm]", "strip width [mm]")
    rows = [{"point": i, thick.key: t, width.key: b, "peak_Fx_out_N": 1e3 * t * b,
             "passes_all": 1.0, "error": ""}
            for i, (t, b) in enumerate((t, b) for t in thick.values for b in width.values)]
    out = StudyOutcome(kind="grid", table=pd.DataFrame(rows),
                       best={thick.key: 1.2e-3, width.key: 8e-3},
                       plot_settings={"metric": "peak_Fx_out_N"})
    fig = out.plot([thick, width])
    ax = fig.axes[0]
    assert fig._suptitle.get_text() == "Grid study: peak force Fx at O [N]"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("strip thickness [mm]", "strip width [mm]")
    assert fig.axes[1].get_ylabel() == "peak force Fx at O [N]"  # the colour bar
    star = next(ln for ln in ax.lines if ln.get_marker() == "*")
    np.testing.assert_allclose([star.get_xdata()[0], star.get_ydata()[0]], [1.2, 8.0],
                               rtol=1e-12)  # 1.2e-3 m = 1.2 mm, 8e-3 m = 8 mm


def test_metric_columns_and_keys_in_words():
    from wheeliso.study.metrics import (
        COLUMN_WORDS,
        METRICS,
        column_label,
        key_display,
        metric_columns,
    )

    assert column_label("peak_Fx_out_N") == "peak force Fx at O [N]"
    assert column_label("peak_M_radial_out_N_m") == "peak radial moment at O [N m]"
    assert column_label("margin_axial_rotation_above_limit") == (
        "margin of the axial rotation frequency, relative to its limit [-]")
    assert column_label("axial_rotation_above_limit_Hz") == "axial rotation frequency [Hz]"
    assert set(metric_columns(tuple(METRICS))) <= set(COLUMN_WORDS)  # every column has words
    assert key_display("platform.youngs_modulus_Pa") == (
        "Young's modulus of the strips", "GPa", 1e-9)
    assert key_display("support.stiffness_N_per_m[2]") == ("stiffness, entry 3", "N/m", 1.0)
