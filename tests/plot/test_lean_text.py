"""The report's cheaper text drawing (wheeliso.plot.lean_text, wheeliso.plot.lean_png's
canvas) checked against matplotlib's own drawing of the same figure, the independent
reference: the same pixels (``FigureCanvasAgg``) and the same SVG bytes, for texts of
every kind a report figure has (titles, rotated and multi-line labels, legends, log tick
labels, mathtext, a glyph DejaVu Sans lacks), drawn twice in one process (the second time
from what was kept) and again in a forked process, where matplotlib makes new font
objects."""

from __future__ import annotations

import multiprocessing
import sys

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from wheeliso.io.reports.figure_files import svg_bytes
from wheeliso.plot import lean_text
from wheeliso.plot.lean_png import LeanCanvasAgg
from wheeliso.plot.lean_text import shared_layouts


def _figure() -> Figure:
    fig = Figure(figsize=(5.0, 3.5), dpi=90)
    fig.suptitle("a suptitle over two panels\nof two lines", fontsize=11)
    ax, log = fig.subplots(1, 2)
    ax.plot([0.0, 1.0], [0.0, 2.0], label="a curve")
    ax.plot([0.0, 1.0], [1.0, 0.5], "--", label="moment at O (no moment input)")
    ax.legend(loc="best", title="a legend's title")
    ax.set_title("moment at O (no moment input at the wheel)", fontsize=9)
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("amplitude ratio [dB]")
    ax.text(0.2, 1.5, "rotated, $x^2$ math", rotation=30)
    ax.text(0.5, 0.2, "centred\nlines", ha="center", va="center", multialignment="right")
    ax.text(0.1, 0.8, "a glyph off DejaVu: \u2603 and \u2212\u00b9\u00b2")
    log.loglog([1.0, 1e3], [1e-3, 1.0])
    log.set_title("moment at O (no moment input at the wheel)", fontsize=9)  # a repeat
    log.set_xlabel("spin speed [rpm]")
    return fig


def _agg_pixels(fig: Figure, canvas: type) -> np.ndarray:
    c = canvas(fig)
    c.draw()
    return np.asarray(c.buffer_rgba()).copy()


def _svg(fig: Figure) -> bytes:
    return svg_bytes(fig, "a figure")  # the report's SVG: ids salted, no date


def _lean_pixels() -> np.ndarray:
    with shared_layouts():
        return _agg_pixels(_figure(), LeanCanvasAgg)


def test_same_pixels_as_matplotlib_first_and_from_what_was_kept() -> None:
    reference = _agg_pixels(_figure(), FigureCanvasAgg)
    lean_text._LAYOUTS.clear()
    lean_text._GLYPHS.clear()
    first = _lean_pixels()
    assert lean_text._LAYOUTS and lean_text._GLYPHS  # something was kept
    again = _lean_pixels()  # every text's layout and glyphs from the first drawing
    assert np.array_equal(first, reference)
    assert np.array_equal(again, reference)


def test_same_svg_bytes_as_matplotlib() -> None:
    reference = _svg(_figure())
    with shared_layouts():
        first, again = _svg(_figure()), _svg(_figure())
    assert first == reference and again == reference


def test_layouts_shared_only_within_the_block() -> None:
    original = lean_text._ORIGINAL_LAYOUT
    from matplotlib.text import Text

    with shared_layouts():
        with shared_layouts():  # nested: still shared, restored at the outer end only
            assert Text._get_layout is not original
        assert Text._get_layout is not original
    assert Text._get_layout is original


def _fonts_kept() -> set[int]:
    return {id(f) for font, glyphs in lean_text._GLYPHS.values()
            for f in (font, *(g[0] for g in glyphs))}


def _child(send, parents: set[int]) -> None:  # noqa: ANN001  (a Connection)
    pixels = _lean_pixels()
    send.send((pixels, bool(_fonts_kept() & parents)))
    send.close()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork: Linux only")
def test_same_pixels_in_a_forked_process_after_the_parent_drew() -> None:
    """The report's drawers are forks: the parent's kept glyphs (its font objects) must
    not be drawn with in the child, whose fonts matplotlib makes anew (drawn with them,
    a glyph now and then landed in the wrong place in a report's figure)."""
    reference = _agg_pixels(_figure(), FigureCanvasAgg)
    _lean_pixels()  # the parent keeps its layouts and glyphs
    parents = _fonts_kept()
    assert parents
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, parents))
    proc.start()
    send.close()
    child, holds_parents_fonts = recv.recv()
    proc.join()
    assert np.array_equal(child, reference)
    assert not holds_parents_fonts  # the glitch was flaky: checked where it came from


def _repeats() -> Figure:
    """One string ten times, each a whole number of pixels (and a sub-pixel part in
    turn) from the last, upright and turned a quarter."""
    fig = Figure(figsize=(4.0, 4.0), dpi=100)  # 400 x 400 px
    for k in range(10):
        x = (20 + 17 * k + (k % 3) / 3) / 400  # whole pixels apart, now and then not
        fig.text(x, 0.1 + 0.035 * k, "repeated 0.125 text", fontsize=8)
        fig.text(0.7 + 0.02 * k, x, "turned 10\u00b3", rotation=90, fontsize=8)
    return fig


def test_a_glyph_kept_by_its_sub_pixel_place_is_drawn_as_freetype_renders_it() -> None:
    reference = _agg_pixels(_repeats(), FigureCanvasAgg)
    lean_text._BITMAPS.clear()
    with shared_layouts():
        lean = _agg_pixels(_repeats(), LeanCanvasAgg)
    glyphs = 10 * (len("repeated 0.125 text") + len("turned 10\u00b3"))
    assert len(lean_text._BITMAPS) < glyphs / 2  # most glyphs were drawn from a kept one
    assert np.array_equal(lean, reference)


@pytest.mark.filterwarnings("ignore:Glyph 9731")  # the snowman: not in DejaVu Serif
def test_a_layout_kept_is_not_used_once_the_font_settings_change() -> None:
    from matplotlib import rc_context

    with shared_layouts():
        _lean_pixels()  # layouts kept with DejaVu Sans as the sans-serif font
    with rc_context({"font.sans-serif": ["DejaVu Serif"], "font.family": "sans-serif"}):
        reference = _agg_pixels(_figure(), FigureCanvasAgg)
        assert np.array_equal(_lean_pixels(), reference)
