"""What :func:`wheeliso.plot.lean.lean_figure` changes before a figure is saved, checked
against matplotlib's own drawing of the same figure (the independent reference): the same
ticks in view, the same title place, the same pixels; fewer minor ticks only on log axes
over more than ``DENSE_DECADES`` decades, kept at 2 and 5 times each power of ten (the
mantissas written out by hand)."""

from __future__ import annotations

import math
import re
from io import BytesIO

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

import wheeliso.plot.lean as lean_module
from wheeliso.io.reports.figure_files import svg_bytes
from wheeliso.plot.lean import DENSE_DECADES, lean_figure


def _log_figure(decades: float, *, title: str = "a title", offset: bool = False,
                secondary: bool = False) -> Figure:
    fig = Figure(figsize=(4.0, 3.0))
    ax, lin = fig.subplots(1, 2)
    ax.plot([0.0, 1.0], [10.0 ** -decades, 1.0])
    ax.set_yscale("log")
    ax.grid(True, which="both", lw=0.3)
    ax.set_title(title)
    lin.plot([0.0, 1.0], [1e-7, 3e-7] if offset else [0.0, 2.0])  # offset text "1e-7"
    lin.set_title("a long title over the offset text of the y axis")
    if secondary:
        ax.secondary_xaxis("top", functions=(lambda x: 2 * x, lambda x: x / 2))
    return fig


def _pixels(fig: Figure) -> np.ndarray:
    buf = BytesIO()
    fig.savefig(buf, format="png", dpi=60)
    buf.seek(0)
    return imread(buf)


def _in_view(axis, locs) -> list[float]:
    """matplotlib's rule for the ticks it draws: in the view, in the axis' scale."""
    lo, hi = sorted(axis.get_transform().transform(np.asarray(axis.get_view_interval())))
    t = axis.get_transform().transform(np.asarray(locs, dtype=float))
    return [float(x) for x, u in zip(locs, t, strict=True)
            if lo - 1e-10 * (hi - lo) <= u <= hi + 1e-10 * (hi - lo)]


def test_same_ticks_in_view_same_pixels_and_fewer_tick_objects():
    default, lean = _log_figure(2.0), _log_figure(2.0)
    lean_figure(lean)
    a, b = _pixels(default), _pixels(lean)
    assert np.array_equal(a, b)  # the picture is unchanged (2 decades: every minor tick)
    for ax_d, ax_l in zip(default.axes, lean.axes, strict=True):
        for d, ln in ((ax_d.yaxis, ax_l.yaxis), (ax_d.xaxis, ax_l.xaxis)):
            for minor in (False, True):
                assert list(ln.get_ticklocs(minor=minor)) == _in_view(
                    d, d.get_ticklocs(minor=minor))
    # matplotlib made a Tick object a location, a decade beyond the view too; lean
    # drawing keeps only the one holding the group's style (lean_ticks)
    y_d, y_l = default.axes[0].yaxis, lean.axes[0].yaxis
    assert len(y_l.minorTicks) == 1 < len(y_l.get_ticklocs(minor=True)) < len(y_d.minorTicks)


@pytest.mark.parametrize("decades", [DENSE_DECADES + 1.0, 6.0])
def test_many_decades_keep_minor_ticks_at_2_and_5(decades):
    default, fig = _log_figure(decades), _log_figure(decades)
    lean_figure(fig)
    locs = fig.axes[0].yaxis.get_ticklocs(minor=True)
    mantissas = {round(x / 10.0 ** math.floor(math.log10(x) + 1e-9), 6) for x in locs}
    assert mantissas == {2.0, 5.0}
    whole = _in_view(default.axes[0].yaxis, default.axes[0].yaxis.get_ticklocs(minor=True))
    assert set(locs) <= set(whole) and len(locs) == pytest.approx(len(whole) / 4, abs=2)


def test_few_decades_keep_every_minor_tick():
    fig = _log_figure(DENSE_DECADES - 0.5)
    lean_figure(fig)
    locs = fig.axes[0].yaxis.get_ticklocs(minor=True)
    mantissas = {round(x / 10.0 ** math.floor(math.log10(x) + 1e-9)) for x in locs}
    assert mantissas == set(range(2, 10))


def _same_title_places(default: Figure, lean: Figure) -> None:
    """``lean`` made lean, both drawn: every axes' title where matplotlib puts it."""
    lean_figure(lean)
    for fig in (default, lean):
        fig.draw_without_rendering()
    for ax_d, ax_l in zip(default.axes, lean.axes, strict=True):
        assert ax_l.title.get_window_extent().bounds == pytest.approx(
            ax_d.title.get_window_extent().bounds, abs=1e-6)


@pytest.mark.parametrize("kw", [{}, {"offset": True}, {"secondary": True}],
                         ids=["plain", "offset-text", "secondary-x-axis"])
def test_titles_stay_where_matplotlib_places_them(kw):
    default, lean = _log_figure(2.0, **kw), _log_figure(2.0, **kw)
    _same_title_places(default, lean)
    # where something sits above the axes matplotlib lifts the title, and so does lean
    if kw.get("secondary"):  # over the top tick labels
        assert default.axes[0].title.get_position()[1] > 1.0
    if kw.get("offset"):  # over the offset text "1e-7"
        assert default.axes[1].title.get_position()[1] > 1.0


def _shared_x_figure(kind: str) -> Figure:
    """Two panels on a shared x axis, titled, the upper one's x tick labels hidden (its
    ticks "unknown" to matplotlib: a tick mark without its label), with its x tick labels
    on top instead, or its offset text (``+1e5``) above it."""
    fig = Figure(figsize=(4.0, 4.0))
    top, bottom = fig.subplots(2, 1, sharex=True)
    for ax in (top, bottom):
        ax.plot([1e5 + 1.0, 1e5 + 3.0] if kind == "offset-on-top" else [0.0, 1.0],
                [0.0, 1.0])
        ax.set_title("a title")
    if kind == "offset-on-top":
        top.xaxis.set_ticks_position("top")
        top.tick_params(top=False, bottom=True, labeltop=False)
    top.tick_params(labelbottom=False, labeltop=kind == "labels-on-top")
    return fig


@pytest.mark.parametrize("kind", ["labels-hidden", "labels-on-top", "offset-on-top"])
def test_titles_over_hidden_tick_labels_stay_where_matplotlib_places_them(kind):
    default, lean = _shared_x_figure(kind), _shared_x_figure(kind)
    assert default.axes[0].xaxis.get_ticks_position() == "unknown"
    _same_title_places(default, lean)
    # over the tick labels on top matplotlib lifts the title
    assert (default.axes[0].title.get_position()[1] > 1.0) == (kind == "labels-on-top")
    # placed without measuring only where nothing of the x axis is on top; an offset
    # text there (which this matplotlib does not lift the title over) is left to it
    assert (lean.axes[0]._autotitlepos is False) == (kind == "labels-hidden")


def test_svg_has_text_as_text_and_is_reproducible():
    fig = _log_figure(2.0)
    one, two, other = svg_bytes(fig, "a"), svg_bytes(fig, "a"), svg_bytes(fig, "b")
    assert one == two and one != other  # ids salted by the figure name, no date
    text = one.decode()
    assert "a title</text>" in text and "<dc:date>" not in text
    assert "DejaVuSans-" not in text  # no glyph outlines (svg.fonttype "none")


def test_best_legend_searched_once_and_placed_where_matplotlib_places_it():
    figs = []
    for lean in (False, True):
        fig = Figure(figsize=(4.0, 3.0))
        ax = fig.add_subplot()
        ax.plot(np.linspace(0, 1, 200), np.linspace(0, 1, 200) ** 2, label="rising")
        legend = ax.legend(loc="best")
        searches = []
        inner = legend._find_best_position
        legend._find_best_position = lambda *a, inner=inner, s=searches: (
            s.append(1), inner(*a))[1]
        if lean:
            lean_figure(fig)
        for dpi in (130, 72):  # the PNG, then the SVG
            fig.savefig(BytesIO(), format="png", dpi=dpi)
        figs.append((legend, len(searches)))
    (default, n_default), (lean_legend, n_lean) = figs
    assert n_lean == 1 < n_default  # matplotlib searches at every drawing
    a, b = default.get_window_extent(), lean_legend.get_window_extent()
    assert b.bounds == pytest.approx(a.bounds, abs=0.5)  # the same corner, same pixels


def _every_kind_of_axis() -> Figure:
    """Axes whose ticks, tick labels, grid and axis labels take each path of the lean
    tick drawing: offset texts on both axes, minor grid dashed, ticks and labels on top
    and right (inward, rotated), a colour bar, category labels with big red inout ticks,
    a twin log axis, a coloured grid, minor ticks of their own length and colour, an
    axis label below long tick marks without tick labels."""
    fig = Figure(figsize=(9.0, 7.0))
    axs = fig.subplots(2, 3)
    a = axs[0, 0]
    a.plot([1.0, 2.0], [1e-7, 3e-7])
    a.plot([1e5 + 1.0, 1e5 + 3.0], [2e-7, 1e-7])
    a.grid(True, which="both", ls="--")
    a.minorticks_on()
    a.set_xlabel("offset x")
    b = axs[0, 1]
    b.semilogy([1.0, 2.0, 3.0], [1e-3, 1e2, 5.0])
    b.tick_params(top=True, labeltop=True, direction="in", which="both", labelrotation=30)
    b.yaxis.tick_right()
    b.yaxis.set_label_position("right")
    b.set_ylabel("right label")
    b.xaxis.set_label_position("top")
    b.set_xlabel("top label")
    c = axs[0, 2]
    fig.colorbar(c.imshow(np.arange(12.0).reshape(3, 4)), ax=c, label="colour bar")
    d = axs[1, 0]
    d.bar(["a", "bb", "ccc"], [1.0, 3.0, 2.0])
    d.tick_params(axis="x", direction="inout", length=8, width=2, colors="r", labelsize=14)
    d.set_ylabel("bars")
    e = axs[1, 1]
    e.plot([0.0, 1.0], [0.0, 1.0])
    twin = e.twinx()
    twin.plot([0.0, 1.0], [5.0, 1e3], "r")
    twin.set_yscale("log")
    twin.set_ylabel("twin")
    e.set_xlabel("x")
    e.grid(True, color="g", alpha=0.3, lw=2)
    f = axs[1, 2]
    f.loglog([1.0, 1e6], [1.0, 1e-9])
    f.grid(True, which="both")
    f.tick_params(which="minor", length=5, color="b")
    f.tick_params(axis="x", which="both", labelbottom=False, length=9)
    f.set_xlabel("many decades, below the tick marks")  # no tick labels to clear
    return fig


def _other_scales() -> Figure:
    """Dates with a concise formatter (its offset text), symlog and logit scales, an
    inverted axis of equal aspect with its ticks on top, padded and red-gridded."""
    import datetime

    from matplotlib import dates

    fig = Figure(figsize=(9.0, 6.0))
    axs = fig.subplots(2, 2)
    a = axs[0, 0]
    a.plot([datetime.datetime(2026, 1, 1) + datetime.timedelta(hours=6 * i)
            for i in range(40)], np.arange(40.0))
    locator = dates.AutoDateLocator()
    a.xaxis.set_major_locator(locator)
    a.xaxis.set_major_formatter(dates.ConciseDateFormatter(locator))
    b = axs[0, 1]
    b.plot(np.linspace(-100.0, 100.0, 50), np.linspace(-100.0, 100.0, 50))
    b.set_xscale("symlog")
    b.set_yscale("symlog")
    b.grid(True, which="both")
    c = axs[1, 0]
    c.plot([1e-3, 1.0], [0.01, 0.99])
    c.set_yscale("logit")
    c.set_xscale("log")
    c.minorticks_on()
    d = axs[1, 1]
    d.plot([0.0, 1.0], [0.0, 1.0])
    d.invert_yaxis()
    d.xaxis.tick_top()
    d.xaxis.set_label_position("top")
    d.set_xlabel("on top")
    d.set_aspect("equal")
    d.tick_params(labelsize=6, pad=10, grid_color="r", grid_alpha=0.5)
    d.grid(True)
    return fig


@pytest.mark.parametrize("make", [_every_kind_of_axis, _other_scales],
                         ids=["every-kind-of-axis", "other-scales"])
@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_lean_ticks_draw_the_pixels_matplotlib_draws(monkeypatch, make):
    """Every tick mark, tick label, grid line, axis label and offset text where
    matplotlib's own Tick objects put them (the reference: the same figure made lean
    except for the ticks)."""
    reference, lean = make(), make()
    with monkeypatch.context() as m:
        m.setattr(lean_module, "lean_ticks", lambda axis: None)
        lean_figure(reference)
    lean_figure(lean)
    assert all(hasattr(ax.xaxis, "_wheeliso_painter") for ax in lean.axes)
    assert not any(hasattr(ax.xaxis, "_wheeliso_painter") for ax in reference.axes)
    assert np.array_equal(_pixels(reference), _pixels(lean))
    for ax in lean.axes:  # one Tick a group (its style), not one a location
        assert len(ax.xaxis.majorTicks) == 1 and len(ax.yaxis.majorTicks) == 1
    texts = [sorted(t.strip() for t in re.findall(r">([^<>]*)</text>",
                                                  svg_bytes(fig, "f").decode()))
             for fig in (reference, lean)]
    assert texts[0] == texts[1] and len(texts[1]) > 20


def test_aligned_labels_keep_matplotlibs_tick_drawing():
    fig = Figure(figsize=(4.0, 5.0))
    top, bottom = fig.subplots(2, 1)
    top.plot([0.0, 1.0], [0.0, 1000.0])
    bottom.plot([0.0, 1.0], [0.0, 1.0])
    fig.align_ylabels(fig.axes)  # one column's y labels placed from both axes' ticks
    lean_figure(fig)
    assert not any(hasattr(ax.yaxis, "_wheeliso_painter") for ax in fig.axes)
    assert all(hasattr(ax.xaxis, "_wheeliso_painter") for ax in fig.axes)


def test_lean_ticks_alone_draw_only_the_ticks_in_view(monkeypatch):
    """Without lean_figure's in-view locators the log locators return a decade beyond
    the view each way: the painter draws only those matplotlib draws."""
    reference, lean = _log_figure(2.0), _log_figure(2.0)
    for ax in lean.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lean_module.lean_ticks(axis)
    assert np.array_equal(_pixels(reference), _pixels(lean))


def test_tick_groups_kept_between_drawings_and_located_again_when_the_view_changes(
        monkeypatch):
    """The PNG then the SVG of a complete figure: the second drawing reuses the tick
    locations and labels (each locator asked once); a changed view or size locates them
    again, with the pixels and the offset text matplotlib's own Ticks give (the
    reference: lean except for the ticks)."""
    reference, lean = _log_figure(2.0, offset=True), _log_figure(2.0, offset=True)
    with monkeypatch.context() as m:
        m.setattr(lean_module, "lean_ticks", lambda axis: None)
        lean_figure(reference)
    lean_figure(lean)
    painter = lean.axes[1].yaxis._wheeliso_painter
    calls = []
    group = painter._group
    monkeypatch.setattr(painter, "_group", lambda major: (calls.append(major),
                                                          group(major))[1])
    assert np.array_equal(_pixels(reference), _pixels(lean))
    n = len(calls)
    assert n == 2  # major and minor
    svg_bytes(lean, "f")  # the same state: nothing located again
    assert len(calls) == n
    for change in (lambda fig: fig.axes[1].set_ylim(1e-7, 5e-6),
                   lambda fig: fig.axes[0].set_xlim(0.2, 0.7),
                   lambda fig: fig.set_size_inches(6.0, 2.0)):
        change(reference)
        change(lean)
        assert np.array_equal(_pixels(reference), _pixels(lean))
        assert lean.axes[1].yaxis.offsetText.get_text() == (
            reference.axes[1].yaxis.offsetText.get_text())
    assert len(calls) == 3 * n  # the first and third changes are this axis'
    assert lean.axes[1].yaxis.offsetText.get_text() == "1e\u22126"
