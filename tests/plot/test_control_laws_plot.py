"""The control-law force figure keeps coinciding laws visible and says they coincide.

Sources: the curves are made here (a resonance curve and copies shifted by known fractions
of its peak), so which pairs coincide follows from the stated tolerance alone."""

from __future__ import annotations

from types import SimpleNamespace

import matplotlib
import numpy as np

from wheeliso.plot.control_laws import COINCIDE_RTOL, coinciding, plot_law_forces

matplotlib.use("Agg")


def _curve(n: int = 50) -> np.ndarray:
    w = np.linspace(0.2, 3.0, n)
    return 1.0 / np.abs(1.0 - w**2 + 0.1j * w)


def test_coinciding_finds_the_first_earlier_curve_within_the_tolerance():
    a = _curve()
    peak = a.max()
    b = a + 1e-5 * peak          # 1e-5 of the peak apart: one line on the page
    c = a + 10 * COINCIDE_RTOL * peak  # ten times the tolerance: two lines
    d = c.copy()
    got = coinciding([a, b, c, d])
    assert got[0] is None and got[2] is None
    assert got[1] is not None and got[1][0] == 0
    assert np.isclose(got[1][1], 1e-5, rtol=1e-6)
    assert got[3] == (2, 0.0)


def _law(name: str, f: np.ndarray) -> SimpleNamespace:
    return SimpleNamespace(name=name, Fx_out_N=f, peak_Fx_out_N=float(f.max()))


def test_the_figure_draws_both_and_names_the_coincidence():
    a = _curve()
    cmp = SimpleNamespace(
        speeds=np.linspace(100.0, 200.0, a.size), passive_Fx_out_N=None,
        uncontrolled_Fx_out_N=2 * a, critical_speed=150.0, design_speed=150.0,
        imbalance="static",
        laws=(_law("velocity", 0.5 * a), _law("LQG", 0.3 * a),
              _law("H2", 0.3 * a * (1 + 1e-5))))
    fig = plot_law_forces(cmp)  # type: ignore[arg-type]
    ax = fig.axes[0]
    labels = [ln.get_label() for ln in ax.get_lines() if not ln.get_label().startswith("_")]
    h2 = next(t for t in labels if t.startswith("H2"))
    assert "on LQG" in h2 and "1e-05 of its peak" in h2
    assert not any("on " in t for t in labels if t.startswith(("velocity", "LQG")))
    lines = {ln.get_label().split(":")[0]: ln for ln in ax.get_lines()}
    assert lines["H2"].get_linestyle() != lines["LQG"].get_linestyle()
    assert lines["H2"].get_linewidth() > lines["LQG"].get_linewidth()
