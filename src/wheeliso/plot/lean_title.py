"""Where an axes' title goes without measuring its tick labels: what
:func:`wheeliso.plot.lean.lean_figure` decides for each 2-D axes of a finished figure.

Before drawing, matplotlib measures an axes' x axis (tick labels, label, offset text) to
lift its title above them where its ticks are on top or of mixed sides (``"unknown"``:
e.g. the tick labels of an upper panel hidden under a shared x axis), and its y axis'
offset text (``1e-5``). Where nothing of the x axis sits above the axes (no tick label on
top, the label below, no offset text) and the y axis has no offset text, no twin, child
or aligned title, the title stays where it is drawn anyway (y = 1, the axes' top) and is
placed without the measuring (``Axes._autotitlepos`` false, as ``set_title(..., y=1)``
sets it, without resetting the title's font). It reads ``Axes._twinned_axes`` and
``Figure._align_label_groups``; tests/plot/test_lean.py compares the titles' places with
matplotlib's.
"""

from __future__ import annotations

from typing import Any

__all__ = ["fixed_title"]


def _no_offset(axis: Any) -> bool:
    """Whether ``axis`` draws no offset text (``1e-5``) at its major ticks."""
    formatter = axis.get_major_formatter()
    if axis.get_scale() == "log" or not axis.offsetText.get_visible():
        return True
    if not hasattr(formatter, "get_offset"):
        return False
    formatter.set_locs(axis.get_major_locator()())
    return not formatter.get_offset()


def fixed_title(ax: Any) -> bool:
    """Whether ``ax``'s title can stay at y = 1 without measuring its tick labels."""
    if ax.child_axes or len(ax._twinned_axes.get_siblings(ax)) > 1:
        return False
    titles = getattr(ax.figure, "_align_label_groups", {}).get("title")  # matplotlib 3.9+
    if titles is not None and len(titles.get_siblings(ax)) > 1:
        return False
    xaxis = ax.xaxis
    if xaxis.get_label_position() != "bottom":
        return False
    position = xaxis.get_ticks_position()
    if position == "unknown":  # matplotlib measures the x axis: is anything on top?
        ticks = (xaxis.majorTicks[0], xaxis.minorTicks[0])
        if any(t.label2.get_visible() for t in ticks) or not _no_offset(xaxis):
            return False
    elif position != "bottom":
        return False
    return _no_offset(ax.yaxis)
