"""The Campbell figure: the legend lists what each view shows; branches carry short names."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import campbell, rpm
from wheeliso.plot.campbell import branch_short_labels, plot_campbell
from wheeliso.plot.style import MODE_STYLE

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def diagram(paper_system):
    return campbell(paper_system, rpm(np.linspace(0.0, 6000.0, 301)))


def _legend(ax):
    return ax.get_legend_handles_labels()[1]


def test_full_view_lists_the_working_range_and_every_type(diagram):
    ax = plot_campbell(diagram, speed_range=(rpm(3600.0), rpm(6000.0)), legend=None)
    labels = _legend(ax)
    assert "working speed range" in labels
    assert {MODE_STYLE[t][2] for t in diagram.labels} <= set(labels)


def test_local_view_lists_only_what_is_in_it(diagram):
    """A view of 0-300 rpm and 0-12 Hz: the working range (3600-6000 rpm) and the axial
    translation branch (above 12 Hz over the whole view, checked on the data) are outside
    it and left out of its legend; the lowest branch is in it and listed."""
    x_max, f_max = rpm(300.0), 12.0
    in_view = diagram.speeds <= x_max
    axial = [b for b, t in enumerate(diagram.labels) if t == "axial_translation"]
    assert axial and all(diagram.frequencies_hz[in_view, b].min() > f_max for b in axial)
    ax = plot_campbell(diagram, speed_range=(rpm(3600.0), rpm(6000.0)), legend=None,
                       speed_max=x_max, frequency_max_hz=f_max)
    labels = _legend(ax)
    assert "working speed range" not in labels
    assert MODE_STYLE["axial_translation"][2] not in labels
    lowest = int(np.argmin(diagram.frequencies_hz[0]))
    assert MODE_STYLE[diagram.labels[lowest]][2] in labels


def test_branches_carry_short_names(diagram):
    assert branch_short_labels(["forward", "backward", "forward", "axial_translation",
                                "backward", "axial_rotation"]) == [
        "1F", "1B", "2F", "axial", "2B", "rotation"]
    assert branch_short_labels(["axial_translation", "axial_translation"]) == [
        "axial 1", "axial 2"]
    ax = plot_campbell(diagram, legend=None)
    names = {t.get_text() for t in ax.texts}
    assert {"1F", "1B"} <= names


def test_order_labels_never_overlap_and_the_legend_lists_every_order(diagram):
    """A harmonic table's orders crowd the top edge (Ithaco-like, 2 to 9): the labels
    drawn, measured by the renderer (not by the code's own estimate), do not overlap;
    the lowest order above 1 is labelled; the legend names every order."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    orders = (1, 2, 3, 3.88, 4.43, 5.4, 6.39, 7, 8, 9)
    ax = plot_campbell(diagram, orders=orders, legend=None, speed_max=rpm(1500.0),
                       frequency_max_hz=30.0)
    FigureCanvasAgg(ax.figure).draw()
    renderer = ax.figure.canvas.get_renderer()
    drawn = [t for t in ax.texts if t.get_text() in {f"{k:g}" for k in orders}]
    boxes = [t.get_window_extent(renderer) for t in drawn]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert not a.overlaps(b), [t.get_text() for t in drawn]
    labelled = {t.get_text() for t in drawn}
    assert "2" in labelled and len(labelled) < len(orders)  # some left out: crowded
    (entry,) = [lab for lab in _legend(ax) if lab.startswith("\u03c9 = k \u03a9")]
    assert entry == ("\u03c9 = k \u03a9, k = 2, 3, 3.88, 4.43,\n    5.4, 6.39, 7, 8,"
                     "\n    ... (9 orders)")


def test_at_the_top_right_corner_the_lowest_orders_are_labelled_first(diagram):
    """Orders 1.21, 1.25, 1.28 all leave a 0-1500 rpm x 0-30 Hz view through its top-right
    corner with 1 (1500 rpm is 25 Hz on omega = Omega): only some fit; the lowest are
    kept (the docstring's rule), and each corner label sits outside the frame."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    ax = plot_campbell(diagram, orders=(1, 1.21, 1.25, 1.28), legend=None,
                       speed_max=rpm(1500.0), frequency_max_hz=30.0)
    FigureCanvasAgg(ax.figure).draw()
    shown = [t for t in ax.texts if t.get_text() in {"1", "1.21", "1.25", "1.28"}]
    names = [t.get_text() for t in shown]
    assert names[:2] == ["1", "1.21"] and "1.28" not in names
    box = ax.get_window_extent()
    for t in shown:  # outside the frame when high, beside the right edge
        extent = t.get_window_extent(ax.figure.canvas.get_renderer())
        assert extent.x0 >= box.x1 - 1.0 or extent.y1 <= box.y1
