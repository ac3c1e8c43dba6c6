"""What the lean tick painter's kept tick groups (``_TickPainter._located`` in
plot/lean.py) and the legends' per-drawing sizes (plot/lean_legend.py) must follow
between two drawings of the same figure: a ticker replaced with the view unchanged
locates the ticks anew, and a legend label changed between two drawings by one renderer
(an Agg canvas keeps its renderer for one size and dpi) is measured anew. The reference is
matplotlib's own drawing of the same figure after the same change (for the ticks: the
figure made lean except for the ticks, as tests/plot/test_lean.py does)."""

from __future__ import annotations

from io import BytesIO

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.image import imread
from matplotlib.ticker import AutoMinorLocator, FormatStrFormatter, MultipleLocator

import wheeliso.plot.lean as lean_module
from wheeliso.plot.lean import lean_figure


def _png(fig: Figure) -> np.ndarray:
    buf = BytesIO()
    fig.savefig(buf, format="png", dpi=60)
    buf.seek(0)
    return imread(buf)


def _figure() -> Figure:
    fig = Figure(figsize=(4.0, 3.0))
    ax = fig.add_subplot()
    ax.plot([0.0, 1.0], [0.0, 2.0])
    ax.xaxis.set_minor_locator(AutoMinorLocator(2))  # minor ticks at 0.1, 0.3, ...
    ax.grid(True, which="both", lw=0.3)
    return fig


#: Each replaces one ticker of the x axis, leaving its view and tick space as they are.
CHANGES = {
    "major locator": lambda ax: ax.xaxis.set_major_locator(MultipleLocator(0.25)),
    "minor locator": lambda ax: ax.xaxis.set_minor_locator(MultipleLocator(0.05)),
    "major formatter": lambda ax: ax.xaxis.set_major_formatter(FormatStrFormatter("%.3f")),
    "minor formatter": lambda ax: ax.xaxis.set_minor_formatter(FormatStrFormatter("%.1f")),
}


@pytest.mark.parametrize("name", list(CHANGES))
def test_a_ticker_replaced_between_drawings_is_drawn_as_matplotlib_draws_it(
        monkeypatch, name):
    reference, lean = _figure(), _figure()
    with monkeypatch.context() as m:
        m.setattr(lean_module, "lean_ticks", lambda axis: None)
        lean_figure(reference)
    lean_figure(lean)
    assert hasattr(lean.axes[0].xaxis, "_wheeliso_painter")
    before = _png(lean)
    assert np.array_equal(_png(reference), before)
    for fig in (reference, lean):
        CHANGES[name](fig.axes[0])
    after = _png(lean)
    assert not np.array_equal(before, after)  # the change shows
    assert np.array_equal(_png(reference), after)


def _legend_figure() -> Figure:
    fig = Figure(figsize=(4.0, 3.0))
    FigureCanvasAgg(fig)  # one canvas: both drawings at one dpi share its renderer
    ax = fig.add_subplot()
    ax.plot([0.0, 1.0], [0.0, 1.0], label="one")
    ax.plot([0.0, 1.0], [1.0, 0.0], label="two")
    ax.legend(loc="upper right", title="the note")
    return fig


def test_a_legend_changed_between_drawings_by_one_renderer_is_measured_anew():
    default, lean = _legend_figure(), _legend_figure()
    lean_figure(lean)
    assert np.array_equal(_png(default), _png(lean))
    for fig in (default, lean):
        fig.axes[0].get_legend().texts[0].set_text("a much longer label")
    after = _png(lean)
    assert lean.canvas.get_renderer() is lean.canvas.get_renderer()  # kept
    assert np.array_equal(_png(default), after)


#: Each changes what the x axis' major formatter writes without replacing a ticker: the
#: kept tick groups (keyed by view, scale, tick space and the tickers' identities) miss it.
IN_PLACE = {
    "set_powerlimits": lambda ax: ax.xaxis.get_major_formatter().set_powerlimits((-3, 3)),
    "set_useOffset": lambda ax: ax.yaxis.get_major_formatter().set_useOffset(False),
}


@pytest.mark.xfail(strict=True, reason="review2: _TickPainter._located keeps the labels "
                   "of a formatter changed in place (its key holds the formatter's identity)")
@pytest.mark.parametrize("name", list(IN_PLACE))
def test_a_formatter_changed_in_place_between_drawings_is_drawn_as_matplotlib_draws_it(
        monkeypatch, name):
    def make() -> Figure:
        fig = Figure(figsize=(4.0, 3.0))
        fig.add_subplot().plot([0.0, 20000.0], [1000.001, 1000.002])  # offsets on both
        return fig

    reference, lean = make(), make()
    with monkeypatch.context() as m:
        m.setattr(lean_module, "lean_ticks", lambda axis: None)
        lean_figure(reference)
    lean_figure(lean)
    before = _png(lean)
    assert np.array_equal(_png(reference), before)
    for fig in (reference, lean):
        IN_PLACE[name](fig.axes[0])
    assert not np.array_equal(before, _png(reference))  # the change shows
    assert np.array_equal(_png(reference), _png(lean))
