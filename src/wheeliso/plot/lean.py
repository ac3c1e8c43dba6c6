"""Cheaper drawing of a finished figure, with the same picture: what
:class:`wheeliso.io.reports.figure_files.FigureWriter` applies before saving (issue 11, "Faster
drawing").

Most of the report's drawing time went to matplotlib's tick machinery, not to the curves:

- **Ticks outside the view.** An axis makes one ``Tick`` (three lines, two texts) for
  every location its locator returns, also those outside the view, which it then does
  not draw; a log locator returns a decade beyond each end (16 minor ticks an axis).
  :class:`InViewLocator` returns only the locations in view, so the same ticks are drawn.
- **Dense minor ticks.** On a log axis spanning more than :data:`DENSE_DECADES` decades,
  minor ticks (and their grid lines) are kept at 2 and 5 times each power of ten only
  (:data:`SPARSE_SUBS`), instead of 2, 3, ..., 9: the grid still reads, with a quarter
  of the ticks. Spans up to :data:`DENSE_DECADES` keep every minor tick (they may carry
  labels).
- **Legends** (:mod:`wheeliso.plot.lean_legend`). A legend at ``loc="best"`` searches
  the data for the emptiest corner each time it is drawn or measured (four searches for
  a PNG and an SVG); the first search's place, as a fraction of the axes, serves the
  later ones. Each box of a legend is measured once per drawing.
- **A Tick object per location.** matplotlib makes a ``Tick`` (three lines, two texts,
  each styled property by property) for every tick location, then draws them one by
  one, and measures the spine and the tick labels again to place the axis label.
  :func:`lean_ticks` draws an axis' grid lines as one line a group (major, minor), its
  tick marks as one line of markers and its labels as texts kept between drawings, all
  styled once, when first drawn, as the group's first ``Tick`` (which holds the
  ``tick_params`` and ``grid`` settings), and places the axis label and offset text by
  matplotlib's rules from those labels: the same pixels, with a third of the drawing
  time of a log-log grid.
  It reads matplotlib's own rules from a few private attributes (``Axis._autolabelpos``,
  ``Axis._update_offset_text_position``, ``Figure._align_label_groups``,
  ``Spine._adjust_location``, ``Tick._size``, ``Tick._tickdir``), all present from
  matplotlib 3.8 to 3.11; tests/plot/test_lean.py compares its pixels with matplotlib's
  on every kind of axis, so a change there fails a test, not a figure.
- **Title placement** (:mod:`wheeliso.plot.lean_title`). Before drawing, matplotlib
  measures every tick label of an axes to lift its title above them, needed only where
  something sits above the axes. Elsewhere the title stays where it is drawn anyway
  (y = 1, the axes' top) and is placed without the measuring.
"""

from __future__ import annotations

import math
from types import MethodType
from typing import Any

import numpy as np
from matplotlib.artist import allow_rasterization
from matplotlib.ticker import Locator, LogLocator

__all__ = ["DENSE_DECADES", "SPARSE_SUBS", "InViewLocator", "lean_figure", "lean_ticks"]

#: Log axes spanning more decades than this get :data:`SPARSE_SUBS` minor ticks.
DENSE_DECADES = 3.0
#: Minor ticks of a log axis over many decades: 2 and 5 times each power of the base.
SPARSE_SUBS = (2.0, 5.0)


class InViewLocator(Locator):
    """The locations of ``inner`` that lie in the axis' view (both ends included, to a
    relative 1e-6 of the view in the axis' scale), optionally only those whose mantissa
    (``x / base**floor(log x)``) is 1 or in ``subs`` (a log axis' sparse minor ticks)."""

    def __init__(self, inner: Locator, subs: tuple[float, ...] | None = None,
                 base: float = 10.0) -> None:
        self.inner = inner
        self.subs = subs
        self.base = base

    def set_axis(self, axis: Any) -> None:
        super().set_axis(axis)
        self.inner.set_axis(axis)

    def __call__(self) -> Any:
        locs = np.asarray(self.inner(), dtype=float)
        axis: Any = self.axis  # an Axis (set_axis), not one of matplotlib's stand-ins
        if axis is None or locs.size == 0:
            return locs
        transform = axis.get_transform()
        lo, hi = sorted(transform.transform(np.asarray(axis.get_view_interval())))
        tol = 1e-6 * (hi - lo) if hi > lo else 1e-12
        with np.errstate(invalid="ignore", divide="ignore"):
            t = transform.transform(locs)
            keep = np.isfinite(t) & (t >= lo - tol) & (t <= hi + tol)
            if self.subs is not None:
                keep &= self._mantissa_kept(locs)
        return locs[keep]

    def _mantissa_kept(self, locs: Any) -> Any:
        with np.errstate(invalid="ignore", divide="ignore"):
            exponent = np.floor(np.log(locs) / math.log(self.base) + 1e-9)
            mantissa = locs / self.base ** exponent
        wanted = np.asarray((1.0, *(self.subs or ())))
        return np.isclose(mantissa[:, None], wanted[None, :], rtol=1e-6).any(axis=1)

    def tick_values(self, vmin: float, vmax: float) -> Any:
        return self.inner.tick_values(vmin, vmax)

    def nonsingular(self, v0: float, v1: float) -> tuple[float, float]:
        return self.inner.nonsingular(v0, v1)

    def view_limits(self, vmin: float, vmax: float) -> tuple[float, float]:
        return self.inner.view_limits(vmin, vmax)


def _decades(axis: Any) -> float:
    lo, hi = sorted(abs(v) for v in axis.get_view_interval())
    base = axis.get_transform().base
    if lo <= 0.0 or not math.isfinite(hi):
        return math.inf
    return math.log(hi / lo) / math.log(base)


def _lean_axis(axis: Any) -> None:
    """In-view (and on many decades sparse) tick locators of one 2-D axis."""
    major, minor = axis.get_major_locator(), axis.get_minor_locator()
    if not isinstance(major, InViewLocator):
        axis.set_major_locator(InViewLocator(major))
    if isinstance(minor, InViewLocator):
        return
    subs = None
    if axis.get_scale() == "log" and isinstance(minor, LogLocator):
        if _decades(axis) > DENSE_DECADES:
            subs = SPARSE_SUBS
        axis.set_minor_locator(InViewLocator(minor, subs, axis.get_transform().base))
    elif axis.get_scale() != "log":
        axis.set_minor_locator(InViewLocator(minor))


def lean_figure(fig: Any) -> None:
    """Make ``fig`` cheaper to draw without changing its picture beyond sparser minor
    ticks on log axes (colour bars too) over many decades (module docstring). 3-D axes
    are left as they are but for their legends. Call it once the figure is complete
    (limits and scales set): an axis' tick labels are kept from one drawing to the next
    while its view, scale, tick space and tickers are the same objects, so a ticker
    changed in place afterwards (``set_powerlimits``, a ``FuncFormatter`` reading other
    state, ``axes.unicode_minus`` changed, a category added at fixed limits) keeps the
    last drawing's labels (tests/plot/test_lean_tick_cache.py records it; the report
    changes nothing between a figure's PNG and its SVG)."""
    from wheeliso.plot.lean_legend import measure_once, remember_best
    from wheeliso.plot.lean_title import fixed_title

    for legend in [*fig.legends, *(ax.get_legend() for ax in fig.axes)]:
        if legend is not None:
            measure_once(legend)  # each box measured once per drawing
    for ax in fig.axes:
        if ax.name != "rectilinear":
            continue
        for axis in (ax.xaxis, ax.yaxis):
            _lean_axis(axis)
            lean_ticks(axis)
        if ax.get_legend() is not None:
            remember_best(ax.get_legend())
        if fixed_title(ax):
            # what ``set_title(..., y=1.0)`` sets, without resetting the title's font
            ax._autotitlepos = False


#: The parts of a ``Tick``, in matplotlib's drawing order.
_PARTS = ("gridline", "tick1line", "tick2line", "label1", "label2")


class _TickPainter:
    """Draws one 2-D axis' ticks, tick labels and grid lines without a ``Tick`` object per
    location (:func:`lean_ticks`): each group's (major, minor) grid lines are one line,
    its tick marks one line of markers, styled as the group's first ``Tick`` (which
    holds the ``tick_params`` and ``grid`` settings), and a label is a ``Text`` copied
    from that tick's label, kept between drawings (styled when first drawn: the figure
    is complete, :func:`lean_figure`). The axis label and the offset text are placed
    from these labels' extents as ``Axis.draw`` places them from its ticks'."""

    def __init__(self, axis: Any) -> None:
        self.axis = axis
        self.lines: dict[tuple[bool, str], Any] = {}
        self.texts: dict[tuple[bool, str], list[Any]] = {}
        #: (state, both groups, offset text) of the last drawing (:meth:`_located`).
        self.last: tuple[Any, Any, str] | None = None

    def _state(self) -> tuple[Any, ...]:
        """What the groups follow from: the axis' view, scale, tick space (its length in
        tick label sizes, what ``Auto``/``Log``/``MaxNLocator`` divide) and tickers."""
        axis = self.axis
        return (tuple(float(v) for v in axis.get_view_interval()), axis.get_scale(),
                axis.get_tick_space(), axis.get_major_locator(), axis.get_minor_locator(),
                axis.get_major_formatter(), axis.get_minor_formatter())

    def _located(self) -> tuple[tuple[Any, Any], str]:
        """Both groups (:meth:`_group`, major first) and the offset text the major
        formatter then gives, as the last drawing had them while the axis' state is the
        same (the SVG after the PNG of a complete figure), else located anew."""
        state = self._state()
        if self.last is None or self.last[0] != state:
            groups = (self._group(True), self._group(False))
            self.last = (state, groups, self.axis.major.formatter.get_offset())
        return self.last[1], self.last[2]

    def _group(self, major: bool) -> tuple[Any, Any] | None:
        """(locations in view, labels) of one group, or ``None`` when it draws nothing."""
        from matplotlib.ticker import NullLocator

        axis = self.axis
        locator = axis.get_major_locator() if major else axis.get_minor_locator()
        if isinstance(locator, NullLocator) or not any(
                getattr(self._proto(major), part).get_visible() for part in _PARTS):
            return None
        locs = np.asarray(axis.get_majorticklocs() if major else axis.get_minorticklocs(),
                          dtype=float)
        formatter = axis.major.formatter if major else axis.minor.formatter
        labels = formatter.format_ticks(locs)
        lo, hi = sorted(axis.get_view_interval())
        t_lo, t_hi = sorted(axis.get_transform().transform([lo, hi]))
        tol = (t_hi - t_lo) * 1e-10  # matplotlib's _interval_contains_close
        with np.errstate(invalid="ignore"):
            t = axis.get_transform().transform(locs)
            keep = (t >= t_lo - tol) & (t <= t_hi + tol)
        return locs[keep], [s for s, k in zip(labels, keep, strict=True) if k]

    def _proto(self, major: bool) -> Any:
        """The group's first ``Tick``: it holds the group's ``tick_params``/``grid``."""
        return (self.axis.majorTicks if major else self.axis.minorTicks)[0]

    def _line(self, key: tuple[bool, str], proto: Any, x: Any, y: Any) -> Any:
        from matplotlib.lines import Line2D

        line = self.lines.get(key)
        if line is None:  # styled once: the figure is complete (lean_figure)
            line = self.lines[key] = Line2D([], [])
            line.set_figure(proto.figure)  # no axes, as a Tick's lines
            line.update_from(proto)
        line.set_data(x, y)
        return line

    def _labels(self, key: tuple[bool, str], proto: Any, locs: Any, labels: list[str],
                renderer: Any) -> list[Any]:
        """Draw the non-empty labels at ``locs``; return every label's extent (an empty
        label's is its anchor point, as ``Text.get_window_extent`` gives it)."""
        from matplotlib.text import Text
        from matplotlib.transforms import Bbox

        pool = self.texts.setdefault(key, [])
        boxes: list[Any] = []
        along_x = self.axis.axis_name == "x"
        x0, y0 = proto.get_position()
        transform = proto.get_transform()
        used = 0
        for loc, text in zip(locs, labels, strict=True):
            xy = (loc, y0) if along_x else (x0, loc)
            if not text:
                px, py = transform.transform(xy)
                boxes.append(Bbox.from_bounds(px, py, 0.0, 0.0))
                continue
            if used == len(pool):  # styled once: the figure is complete (lean_figure)
                pool.append(Text())
                pool[-1].set_figure(proto.figure)
                pool[-1].update_from(proto)
            label = pool[used]
            used += 1
            label.set_parse_math(proto.get_parse_math())  # as the ticks' (plain_texts)
            label.set_position(xy)
            label.set_text(text)
            label.draw(renderer)
            if label.get_in_layout():
                boxes.append(label.get_window_extent(renderer))
        return boxes

    def draw(self, renderer: Any) -> None:
        axis = self.axis
        if not axis.get_visible():
            return
        renderer.open_group("matplotlib.axis", gid=axis.get_gid())
        along_x = axis.axis_name == "x"
        boxes: dict[int, list[Any]] = {1: [], 2: []}
        drawn: list[Any] = []  # a prototype tick of each group with a location in view
        groups, offset = self._located()
        for major, group in zip((True, False), groups, strict=True):
            if group is None:
                continue
            locs, labels = group
            proto = self._proto(major)
            if locs.size:
                drawn.append(proto)
            for name in ("gridline", "tick1line", "tick2line"):
                part = getattr(proto, name)
                if not part.get_visible() or locs.size == 0:
                    continue
                if name == "gridline":  # one segment a location, NaN between
                    across = np.tile([0.0, 1.0, np.nan], locs.size)
                    along = np.repeat(locs, 3)
                else:
                    across = np.full(locs.size, float(
                        (part.get_ydata() if along_x else part.get_xdata())[0]))
                    along = locs
                self._line((major, name), part, *((along, across) if along_x
                                                  else (across, along))).draw(renderer)
            for side in (1, 2):
                proto_label = getattr(proto, f"label{side}")
                if proto_label.get_visible():
                    boxes[side] += self._labels((major, f"label{side}"), proto_label,
                                                locs, labels, renderer)
        if axis._autolabelpos:
            self._place_label(boxes, drawn, renderer)
        axis.label.draw(renderer)
        axis._update_offset_text_position(boxes[1], boxes[2])
        axis.offsetText.set_text(offset)
        axis.offsetText.draw(renderer)
        renderer.close_group("matplotlib.axis")
        axis.stale = False

    def _place_label(self, boxes: dict[int, list[Any]], drawn: list[Any],
                     renderer: Any) -> None:
        """Where ``XAxis/YAxis._update_label_position`` puts the axis label: ``labelpad``
        points beyond the tick labels (and the spine) on the label's side."""
        from matplotlib.transforms import Bbox

        axis, ax = self.axis, self.axis.axes
        pad = axis.labelpad * axis.figure.dpi / 72
        x, y = axis.label.get_position()
        side = axis.label_position
        first = side in ("bottom", "left")
        spine = (_spine_extent(ax.spines[side], drawn, renderer) if side in ax.spines
                 else ax.get_window_extent())
        bbox = Bbox.union([*boxes[1 if first else 2], spine])
        if side == "bottom":
            axis.label.set_position((x, bbox.y0 - pad))
        elif side == "top":
            axis.label.set_position((x, bbox.y1 + pad))
        elif side == "left":
            axis.label.set_position((bbox.x0 - pad, y))
        else:
            axis.label.set_position((bbox.x1 + pad, y))


def _spine_extent(spine: Any, drawn: list[Any], renderer: Any) -> Any:
    """``Spine.get_window_extent`` (the spine and its tick marks) from the prototype
    ticks of the groups drawn, without the ``Tick`` per location it would make."""
    from matplotlib.patches import Patch
    from matplotlib.transforms import Bbox

    spine._adjust_location()
    bb = Patch.get_window_extent(spine, renderer)
    if spine.axis is None or not spine.axis.get_visible():
        return bb
    boxes = [bb]
    dpi = spine.figure.dpi
    for tick in drawn:
        bb0 = bb.frozen()
        share_out = {"out": 1.0, "in": 0.0}.get(tick._tickdir, 0.5)
        padout = share_out * tick._size / 72 * dpi
        padin = (1.0 - share_out) * tick._size / 72 * dpi
        kind = spine.spine_type
        if tick.tick1line.get_visible():
            if kind == "left":
                bb0.x0, bb0.x1 = bb0.x0 - padout, bb0.x1 + padin
            elif kind == "bottom":
                bb0.y0, bb0.y1 = bb0.y0 - padout, bb0.y1 + padin
        if tick.tick2line.get_visible():
            if kind == "right":
                bb0.x1, bb0.x0 = bb0.x1 + padout, bb0.x0 - padin
            elif kind == "top":  # as matplotlib 3.11 has it (padout, not padin, below)
                bb0.y1, bb0.y0 = bb0.y1 + padout, bb0.y0 - padout
        boxes.append(bb0)
    return Bbox.union(boxes)


def _aligned(axis: Any) -> bool:
    """Whether ``axis``' label is aligned with other axes' (``Figure.align_labels``)."""
    groups = axis.figure._align_label_groups
    grouper = groups.get(axis._get_axis_name())
    return grouper is not None and len(grouper.get_siblings(axis.axes)) > 1


def lean_ticks(axis: Any) -> None:
    """Draw ``axis`` with :class:`_TickPainter` instead of a ``Tick`` per location (the
    same marks, labels and grid lines). An axis whose label is aligned with other axes'
    keeps matplotlib's drawing."""
    if _aligned(axis) or hasattr(axis, "_wheeliso_painter"):
        return
    axis._wheeliso_painter = _TickPainter(axis)
    axis.draw = MethodType(_painted_draw, axis)


@allow_rasterization  # as Axis.draw: ends a rasterized artist's raster (vector formats)
def _painted_draw(axis: Any, renderer: Any) -> None:
    axis._wheeliso_painter.draw(renderer)
