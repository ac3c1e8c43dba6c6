"""Line styles per mode type, the fixed layout and plain-text log labels, shared by the
figures."""

from __future__ import annotations

from typing import Any

from wheeliso.analysis.modal import MODE_TYPE_NAMES

_LINES: dict[str, tuple[str, str | tuple[int, tuple[int, int]]]] = {
    "forward": ("tab:red", "-"),
    "backward": ("tab:blue", "--"),
    "radial": ("tab:gray", "-"),
    "axial_translation": ("tab:green", ":"),
    "axial_rotation": ("tab:purple", "-."),
    "local": ("tab:brown", (0, (1, 1))),
    # the wheel's own modes (two-body wheel): darker/lighter kin of the system's styles
    "wheel_rocking_forward": ("darkred", "-"),
    "wheel_rocking_backward": ("navy", "--"),
    "wheel_rocking": ("dimgray", "-"),
    "wheel_radial_forward": ("lightcoral", "-."),
    "wheel_radial_backward": ("cornflowerblue", "-."),
    "wheel_radial": ("silver", "-."),
    "wheel_axial": ("olive", ":"),
}
#: What a legend adds to a mode type's display name.
_LEGEND_NOTE = {"radial": " (no whirl sense)", "local": " (platform)",
                "wheel_rocking": " (no whirl sense)", "wheel_radial": " (no whirl sense)"}

#: (colour, line style, legend label) per mode type; labels from ``MODE_TYPE_NAMES``.
MODE_STYLE: dict[str, tuple[str, str | tuple[int, tuple[int, int]], str]] = {
    t: (colour, style, MODE_TYPE_NAMES[t] + _LEGEND_NOTE.get(t, ""))
    for t, (colour, style) in _LINES.items()
}


def new_axes(ax: Any, figsize: tuple[float, float] = (7.0, 4.5)) -> Any:
    """Return ``ax`` or a fresh axes on a new figure (no pyplot state)."""
    if ax is not None:
        return ax
    return fixed_figure(figsize, top=0.5).add_subplot()


def fixed_figure(figsize: tuple[float, float], *, left: float = 0.8, right: float = 0.25,
                 bottom: float = 0.6, top: float = 0.75, wspace: float = 0.25,
                 hspace: float = 0.45) -> Any:
    """A new figure with a fixed layout: margins in inches (``top`` holds the axes titles
    and a one-line ``suptitle``), gaps ``wspace``/``hspace`` as fractions of an axes.

    Cheaper than ``layout="constrained"``, which draws every figure several times to place
    its axes (most of the report's drawing time).
    """
    from matplotlib.figure import Figure

    w, h = figsize
    fig = Figure(figsize=figsize)
    fig.subplots_adjust(left=left / w, right=1.0 - right / w, bottom=bottom / h,
                        top=1.0 - top / h, wspace=wspace, hspace=hspace)
    return fig


def fixed_suptitle(fig: Any, text: str, width: int = 110, *,
                   axes_titles: bool = True) -> None:
    """``text`` wrapped at ``width`` characters as the figure's title, with the top margin
    of the fixed layout grown to hold its lines (and the axes titles below it)."""
    import textwrap

    lines = textwrap.fill(text, width)
    fig.suptitle(lines, y=1.0 - 0.08 / fig.get_figheight(), va="top")
    n = lines.count("\n") + 1
    top = 0.12 + 0.24 * n + (0.32 if axes_titles else 0.05)
    fig.subplots_adjust(top=1.0 - top / fig.get_figheight())


#: Digits and minus sign as Unicode superscripts (DejaVu Sans, matplotlib's font, has them).
_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075"
                             "\u2076\u2077\u2078\u2079")


def legend_with_note(ax: Any, note: str | None, *, legend: bool = True,
                     fontsize: Any = 8, title_fontsize: Any = 7,
                     note_fontsize: Any = 8) -> None:
    """The legend of ``ax`` with ``note`` (e.g. the channels left out) as its title, so
    the legend's placement keeps it off the curves; with no legend (``legend`` false or
    nothing labelled), ``note`` as grey text in the lower-left corner instead."""
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=fontsize, loc="best", title=note, title_fontsize=title_fontsize)
    elif note:
        ax.text(0.02, 0.03, note, transform=ax.transAxes, fontsize=note_fontsize,
                color="0.3")


def power_label(x: float, base: float = 10.0) -> str:
    """``1e-3`` -> ``"10⁻³"``, ``3e-4`` -> ``"3×10⁻⁴"``: a positive number as a power of
    ``base`` in plain text (Unicode superscripts), the label of a log-axis tick."""
    import math

    fx = math.log(x) / math.log(base)
    exponent = round(fx)
    power = f"{base:g}{str(exponent).translate(_SUPERSCRIPT)}"
    if abs(fx - exponent) < 1e-10:
        return power
    exponent = math.floor(fx)
    coeff = x / base ** exponent
    return f"{coeff:.3g}\u00d7{base:g}{str(exponent).translate(_SUPERSCRIPT)}"


def plain_texts(fig: Any) -> None:
    """Draw every text of ``fig`` as it is written, without matplotlib's mathtext: a
    design's name, a line of sight's or a mode's come from the user's files, and a ``$``
    in them would be parsed (``"odd $\\frac$ name"`` fails the drawing). wheeliso's own
    labels use no mathtext (:func:`plain_log_labels`). An axis drawn by
    :func:`wheeliso.plot.lean.lean_ticks` has its label, offset text and the ticks it has
    made visited (its tick labels are copies of its first tick's): matplotlib's
    ``findobj`` would make a ``Tick`` for every location of its locators, about a quarter
    of a log-log panel's drawing time, only to set this flag."""
    from matplotlib.text import Text

    for t in _texts(fig, Text):
        t.set_parse_math(False)


def _texts(artist: Any, kind: type) -> Any:
    """The artists of type ``kind`` in ``artist``'s tree, as ``findobj`` finds them, but
    without making ticks on an axis drawn by ``lean_ticks`` (:func:`plain_texts`)."""
    from matplotlib.axis import Axis

    if isinstance(artist, Axis) and hasattr(artist, "_wheeliso_painter"):
        children = [artist.label, artist.offsetText, *artist.majorTicks,
                    *artist.minorTicks]
    else:
        children = artist.get_children()
    for child in children:
        yield from _texts(child, kind)
    if isinstance(artist, kind):
        yield artist


def plain_log_labels(fig: Any) -> None:
    """Label the log axes of ``fig`` (colour bars too) in plain text, ``10⁻³`` and
    ``3×10⁻⁴`` as :func:`power_label` writes them, instead of matplotlib's mathtext
    ``$10^{-3}$``: the same ticks and the same labels (minor ones where matplotlib
    labels them), without the mathtext parser, which took about a sixth of the report's
    drawing time."""
    from matplotlib.ticker import LogFormatter, LogFormatterSciNotation

    class _PowerFormatter(LogFormatter):
        def __init__(self, base: float, **kw: Any) -> None:
            super().__init__(base=base, **kw)
            self.power_base = float(base)

        def _num_to_string(self, x: float, vmin: float, vmax: float) -> str:
            return power_label(x, self.power_base)

    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() != "log":
                continue
            for old, setter in ((axis.get_major_formatter(), axis.set_major_formatter),
                                (axis.get_minor_formatter(), axis.set_minor_formatter)):
                if type(old) is LogFormatterSciNotation:  # matplotlib's default
                    setter(_PowerFormatter(base=axis.get_transform().base,
                                           labelOnlyBase=old.labelOnlyBase,
                                           minor_thresholds=old.minor_thresholds))
