"""A legend measured once per drawing (:mod:`wheeliso.plot.lean_legend`): the same
pixels and the same SVG as matplotlib's own drawing of the same figure (the independent
reference), with each of the legend's boxes measured at most once per drawing."""

from __future__ import annotations

from io import BytesIO

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread
from matplotlib.offsetbox import TextArea

from wheeliso.io.reports.figure_files import svg_bytes
from wheeliso.plot.lean import lean_figure
from wheeliso.plot.lean_legend import _boxes, measure_once


def _figure(loc: str) -> Figure:
    """Two panels with legends of every kind of row: titled, two columns, a two-line
    label, markers, a filled band; and a figure legend."""
    fig = Figure(figsize=(5.0, 3.0))
    ax, other = fig.subplots(1, 2)
    x = np.linspace(0.0, 1.0, 50)
    ax.plot(x, x ** 2, label="a line")
    ax.plot(x, 1.0 - x, "o", ms=3, label="markers\non two lines")
    ax.fill_between(x, 0.2 * x, 0.4 * x, alpha=0.3, label="a band")
    ax.legend(loc=loc, title="the note", title_fontsize=7, fontsize=8, ncols=2)
    other.semilogy(x, 1.0 + x, label="log")
    other.legend(loc=loc, fontsize=6)
    fig.legend(["figure legend"], loc="lower center", fontsize=7)
    return fig


def _png(fig: Figure, dpi: float) -> np.ndarray:
    buf = BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    buf.seek(0)
    return imread(buf)


@pytest.mark.parametrize("loc", ["best", "upper right"])
def test_same_pixels_and_svg_as_matplotlib(loc):
    default, lean = _figure(loc), _figure(loc)
    for legend in [*lean.legends, *(ax.get_legend() for ax in lean.axes)]:
        measure_once(legend)
    # a PNG, then an SVG at another resolution (each drawing measures anew), as saved
    assert np.array_equal(_png(default, 60), _png(lean, 60))
    assert svg_bytes(default, "f") == svg_bytes(lean, "f")
    assert np.array_equal(_png(default, 90), _png(lean, 90))


def test_each_box_measured_once_per_drawing():
    fig = _figure("best")
    legend = fig.axes[0].get_legend()
    texts = [b for b in _boxes(legend._legend_box) if isinstance(b, TextArea)]
    assert len(texts) == 4  # the title and three labels
    calls = {id(t): 0 for t in texts}

    def counted(box):
        measure = box.get_bbox

        def get_bbox(renderer):
            calls[id(box)] += 1
            return measure(renderer)
        box.get_bbox = get_bbox

    for t in texts:
        counted(t)
    _png(fig, 60)  # matplotlib's drawing: a label measured at each level of boxes
    assert max(calls.values()) >= 4
    calls.update(dict.fromkeys(calls, 0))
    lean_figure(fig)  # measure_once on every legend
    _png(fig, 60)
    assert set(calls.values()) == {1}
    svg_bytes(fig, "f")  # a second drawing measures again, once
    assert set(calls.values()) == {2}
