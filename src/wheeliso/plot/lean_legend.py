"""Legends drawn for less, with the same picture: what :func:`wheeliso.plot.lean.lean_figure`
applies to the legends of a finished figure.

:func:`remember_best` (issue 11): a legend at ``loc="best"`` searches the data for the
emptiest corner each time it is drawn or measured; the first search's place, as a
fraction of its anchor box, serves the later drawings.

:func:`measure_once` (issue 28, "the control examples in seconds"): matplotlib lays a
legend out as nested boxes (a column of rows, each a handle and a text) and asks each box
its size again at every level while drawing it: the legend's extent, then each box's
draw, which measures its children anew, so a label was measured up to five times per
drawing (``TextArea.get_bbox``: the text's layout each time). Each box's size is kept
from its first measuring until the drawing ends (the figure is complete: nothing changes
a size while it is drawn); the next drawing (the SVG after the PNG, at another
resolution) measures again. The sizes are the same numbers, so the pixels are the same
(tests/plot/test_lean_legend.py compares them with matplotlib's drawing). Both read a
legend's ``_legend_box`` (``remember_best`` also its ``_loc`` and ``_findoffset``).
"""

from __future__ import annotations

from types import MethodType
from typing import Any

__all__ = ["measure_once", "remember_best"]


def _boxes(box: Any) -> list[Any]:
    """``box`` and the offset boxes below it."""
    from matplotlib.offsetbox import OffsetBox

    found = [box]
    for child in box.get_children():
        if isinstance(child, OffsetBox):
            found += _boxes(child)
    return found


class _Sizes:
    """The sizes (``get_bbox``) of a legend's boxes measured during one drawing."""

    def __init__(self) -> None:
        self.drawing = False
        self.memo: dict[int, Any] = {}

    def wrap(self, box: Any) -> None:
        measure = box.get_bbox  # the box's own method, bound
        key = id(box)

        def get_bbox(renderer: Any) -> Any:
            if not self.drawing:
                return measure(renderer)
            hit = self.memo.get(key)
            if hit is None or hit[0] is not renderer:
                hit = self.memo[key] = (renderer, measure(renderer))
            return hit[1]

        box.get_bbox = get_bbox


def measure_once(legend: Any) -> None:
    """Measure each box of ``legend`` once per drawing (module docstring); a legend
    already so treated, or with no laid-out box, is left as it is."""
    box = getattr(legend, "_legend_box", None)
    if box is None or hasattr(legend, "_wheeliso_sizes"):
        return
    sizes = legend._wheeliso_sizes = _Sizes()
    for part in _boxes(box):
        sizes.wrap(part)
    legend.draw = MethodType(_measured_draw, legend)


def _measured_draw(legend: Any, renderer: Any) -> None:
    """``Legend.draw`` (itself rasterizing as asked) with each box measured once."""
    sizes = legend._wheeliso_sizes
    sizes.memo.clear()
    sizes.drawing = True
    try:
        type(legend).draw(legend, renderer)
    finally:
        sizes.drawing = False
        sizes.memo.clear()


def remember_best(legend: Any) -> None:
    """Search the place of a ``loc="best"`` legend once: later drawings (or measurings)
    put it at the same fraction of its anchor box (the axes)."""
    box = getattr(legend, "_legend_box", None)
    find = getattr(legend, "_findoffset", None)
    if getattr(legend, "_loc", None) != 0 or box is None or find is None:  # 0: "best"
        return
    memo: list[tuple[float, float]] = []

    def offset(width: float, height: float, xdescent: float, ydescent: float,
               renderer: Any) -> tuple[float, float]:
        a = legend.get_bbox_to_anchor()
        if not memo:
            x, y = find(width, height, xdescent, ydescent, renderer)
            memo.append(((x - xdescent - a.x0) / a.width, (y - ydescent - a.y0) / a.height))
            return x, y
        fx, fy = memo[0]
        return a.x0 + a.width * fx + xdescent, a.y0 + a.height * fy + ydescent

    box.set_offset(offset)
