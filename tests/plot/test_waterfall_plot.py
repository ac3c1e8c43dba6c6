"""The waterfall's markers (:func:`wheeliso.plot.waterfall.plot_waterfall`): where the
speeds are denser than the markers, each harmonic keeps its largest amplitude of each
stretch of speeds (:func:`~wheeliso.plot.waterfall.peak_per_bin`). Expected indices are
worked out by hand from the bin edges; the peaks from the synthetic amplitudes' own
construction."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.figure import Figure

from wheeliso.plot.waterfall import MARKER_STEP_PT, peak_per_bin, plot_waterfall


def test_peak_per_bin_by_hand():
    speeds = np.arange(10.0)  # bins of [0, 3), [3, 6), [6, 9]: speeds 0-2, 3-5, 6-9
    amps = np.array([[5, 1, 2, 0, 7, 1, 1, 1, 9, 1],
                     [0, 0, 3, 8, 0, 0, 1, 2, 3, 4]], dtype=float)
    assert peak_per_bin(speeds, amps, 3).tolist() == [[0, 4, 8], [2, 3, 9]]


def test_no_binning_with_no_more_speeds_than_bins():
    amps = np.ones((2, 4))
    assert peak_per_bin(np.arange(4.0), amps, 4).tolist() == [[0, 1, 2, 3]] * 2


def _response(n: int):
    """Orders 1 and 2 over ``n`` speeds up to 6000 rpm; order 1 peaks sharply at one
    speed (a resonance between two grid speeds would be lost by plain thinning)."""
    speeds = np.linspace(0.0, 6000.0, n) * np.pi / 30.0
    peak = n // 3 + 1
    one = np.full(n, 1e-3)
    one[peak] = 2.0
    two = np.linspace(1e-4, 1e-2, n)
    amps = {"Fx_out": np.vstack([one, two]), "Fy_out": np.vstack([one, two]) / 2,
            "Fz_out": np.zeros((2, n))}
    return SimpleNamespace(speeds=speeds, orders=(1, 2),
                           amplitudes=lambda name: amps[name]), peak


@pytest.mark.parametrize("n", [5000, 40])
def test_waterfall_keeps_every_peak_and_the_colour_scale(n):
    resp, peak = _response(n)
    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot()
    plot_waterfall(resp, ax)
    scatter = ax.collections[0]
    xy, colour = scatter.get_offsets(), scatter.get_array()
    width_pt = 6.0 * 72.0 * fig.subplotpars.right - 6.0 * 72.0 * fig.subplotpars.left
    bins = int(width_pt / MARKER_STEP_PT)
    assert len(colour) == 2 * min(n, bins)  # a marker a bin and harmonic (or a speed)
    rpm_peak = 6000.0 * peak / (n - 1)
    i = int(np.argmax(colour))
    assert colour[i] == 2.0 and xy[i].tolist() == pytest.approx([rpm_peak, rpm_peak / 60])
    # the second order's points lie on f = 2 rpm / 60, its largest kept at the top speed
    second = np.isclose(xy[:, 1], 2.0 * xy[:, 0] / 60.0) & (xy[:, 0] > 0)
    assert colour[second].max() == pytest.approx(1e-2)
    assert fig.axes[-1].get_ylabel() == "largest of force Fx, Fy, Fz at O [N]"  # colour bar
    norm = scatter.norm  # the colour scale of all the points, not only of those drawn
    assert (norm.vmin, norm.vmax) == pytest.approx((max(1e-4, 2.0 * 1e-6), 2.0))


def test_with_a_campbell_diagram_the_frequency_axis_is_log_from_half_the_lowest_mode():
    """Branches at 3 Hz falling to 1.5 Hz and at 10 Hz: the axis runs from
    WATERFALL_FLOOR x 1.5 Hz (the lowest natural frequency anywhere) to 1.2 x the top
    harmonic frequency (order 2 at 6000 rpm: 200 Hz), logarithmic."""
    from wheeliso.plot.waterfall import WATERFALL_FLOOR

    resp, _ = _response(40)
    speeds = resp.speeds
    branches = np.column_stack([np.linspace(3.0, 1.5, speeds.size), np.full(speeds.size, 10.0)])
    diagram = SimpleNamespace(speeds=speeds, frequencies_hz=branches)
    ax = plot_waterfall(resp, Figure().add_subplot(), campbell=diagram)
    assert ax.get_yscale() == "log"
    assert ax.get_ylim() == pytest.approx((WATERFALL_FLOOR * 1.5, 1.2 * 200.0))
    assert ax.get_xlabel() == "spin speed [rpm]"


def test_harmonics_below_the_modes_keep_a_linear_axis_that_shows_them():
    """A sweep to 600 rpm (order 2: 20 Hz at most) under a 100 Hz mode: a log axis from
    50 Hz would be upside down, with every point out of view; the axis stays linear and
    reaches both the harmonics and the mode."""
    resp, _ = _response(40)
    slow = SimpleNamespace(speeds=resp.speeds / 10.0, orders=resp.orders,
                           amplitudes=resp.amplitudes)
    diagram = SimpleNamespace(speeds=slow.speeds, frequencies_hz=np.full((40, 1), 100.0))
    ax = plot_waterfall(slow, Figure().add_subplot(), campbell=diagram)
    assert ax.get_yscale() == "linear"
    assert ax.get_ylim() == pytest.approx((0.0, 105.0))
    assert ax.collections[0].get_offsets()[:, 1].max() == pytest.approx(20.0)


def test_a_negative_order_is_drawn_at_its_positive_frequency():
    """A backward harmonic (order -2) turns against the spin: its frequency is |h| W."""
    resp, _ = _response(40)
    back = SimpleNamespace(speeds=resp.speeds, orders=(1, -2), amplitudes=resp.amplitudes)
    ax = plot_waterfall(back, Figure().add_subplot())
    f = ax.collections[0].get_offsets()[:, 1]
    assert f.min() >= 0.0 and f.max() == pytest.approx(2 * 6000.0 / 60.0)
