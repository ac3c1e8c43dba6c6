"""The clipped run-up figure's top axis: the spin speed of the run at each time."""

from __future__ import annotations

from io import BytesIO
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

from wheeliso.plot.limits import plot_clipped
from wheeliso.units import rpm

matplotlib.use("Agg")


def _run_up(start_rpm: float, end_rpm: float) -> SimpleNamespace:
    t = np.linspace(0.0, 2.0, 401)
    speeds = rpm(np.linspace(start_rpm, end_rpm, t.size))  # a linear ramp
    va = 40.0 * np.sin(2 * np.pi * 10 * t)[:, None]
    return SimpleNamespace(
        times=t, speeds=speeds, output=lambda name, clipped=True: np.sin(t),
        va_linear=va, va_applied=np.clip(va, -30.0, 30.0), limit=30.0,
        loop_names=("b0_s2",), law="velocity feedback", description="combined imbalance",
        saturated_fraction=0.3)


def test_top_axis_labels_only_speeds_the_run_had_at_their_times():
    # the ramp 614.6 -> 760 rpm over 2 s puts speed r at t = 2 (r - 614.6) / 145.4 s;
    # before the fix the locator's 600 rpm, clamped onto t = 0, was labelled beside 620
    fig = plot_clipped(_run_up(614.6, 760.0))
    fig.savefig(BytesIO(), format="png")  # draws: the top axis takes its limits
    (top,) = fig.axes[0].child_axes
    lo, hi = top.xaxis.get_view_interval()
    assert (lo, hi) == pytest.approx((614.6, 760.0))
    shown = [v for v in top.xaxis.get_majorticklocs() if lo - 1e-9 <= v <= hi + 1e-9]
    assert len(shown) >= 3
    forward, inverse = top._functions  # time -> rpm, rpm -> time
    assert inverse(np.array([600.0]))[0] == pytest.approx(2.0 * (600.0 - 614.6) / 145.4)
    np.testing.assert_allclose(inverse(np.array([687.3])), [2.0 * (687.3 - 614.6) / 145.4])
    np.testing.assert_allclose(forward(np.array([1.0, 2.5])), [687.3, 760.0 + 145.4 / 4])


def test_the_panels_name_the_output_and_the_loop_in_plain_words():
    fig = plot_clipped(_run_up(614.6, 760.0))
    assert fig.axes[0].get_ylabel() == "force Fx at O [N]"
    panel = fig.axes[1]
    assert panel.get_ylabel() == "actuator voltage Va [V]"
    assert panel.get_legend().get_title().get_text() == "fold 1, first vertical beam lv1"


def test_speed_axis_map_is_scipys_linear_interpolation_bit_for_bit():
    # The top axis's maps (plot.limits._linear_map) replace scipy's interp1d(kind
    # "linear", fill_value="extrapolate") so that drawing does not import
    # scipy.interpolate; the reference is scipy's own interp1d, inside the run, on its
    # samples and continued beyond both ends, on an uneven grid, to the bit.
    from scipy.interpolate import interp1d

    from wheeliso.plot.limits import _linear_map

    rng = np.random.default_rng(28)
    x = np.cumsum(rng.uniform(0.1, 2.0, 300))
    y = 600.0 + np.cumsum(rng.uniform(0.0, 3.0, 300))
    for a, b in ((x, y), (y, x)):
        ref = interp1d(a, b, fill_value="extrapolate", assume_sorted=True)
        mine = _linear_map(a, b)
        span = a[-1] - a[0]
        for v in (rng.uniform(a[0] - 2 * span, a[-1] + 2 * span, 20_000), a,
                  np.array(a[7]), np.array([[a[0], a[-1]]]), np.array([])):
            got, want = mine(v), ref(v)
            assert got.shape == want.shape
            assert got.tobytes() == want.tobytes()
