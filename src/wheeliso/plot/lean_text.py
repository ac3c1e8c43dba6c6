"""Cheaper text in a finished figure's drawing, with the same pixels and the same SVG: what
:class:`wheeliso.io.reports.figure_files.FigureWriter` draws with (issue 28, "Drawing,
restated").

In matplotlib 3.11 a third of a report figure's drawing is text, most of it in Python:

- **Layout, again and again.** ``Text._get_layout`` finds the font, reads two of its
  tables and measures every line each time a text is drawn or measured (a legend's text
  three times a drawing), and again for every other text of the same string and style: a
  figure's tick labels, axis labels and legend entries repeat from panel to panel.
  :func:`shared_layouts` keeps each layout while the figures are saved, keyed by
  everything it is computed from (the string, the font, the alignment, rotation and line
  spacing, the figure's dpi, the renderer's kind and dpi, the font and hinting settings
  as the block starts), so a repeat is a dictionary look-up.
- **Glyph by glyph in Python.** The Agg renderer lays a string out again to draw it,
  computes the same rotation matrix with numpy for each glyph and has FreeType render
  every glyph anew. :class:`LeanRendererAgg` keeps each string's glyph layout, computes
  the matrix once a string, and keeps each rendered glyph by the sub-pixel part of its
  place (1/64 px): FreeType renders a glyph into the pixel-aligned box of its outline,
  so the same glyph a whole number of pixels away is the same bitmap moved by those
  pixels (a third of a report's glyphs come again so). Each glyph is blended by the same
  Agg call with the same bitmap and place as matplotlib's.

Both leave the pictures as they were (tests/plot/test_lean_text.py compares the pixels and
the SVG bytes with matplotlib's own drawing). They read a few private names of
matplotlib (``Text._get_layout``, ``RendererAgg._prepare_font``, ``FT2Font._layout``,
``_set_transform``, ``_render_glyph``), all present in matplotlib 3.11; where one is
missing the drawing is matplotlib's own.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from matplotlib import rcParams
from matplotlib.backends.backend_agg import RendererAgg, get_hinting_flag
from matplotlib.text import Text

__all__ = ["LeanRendererAgg", "shared_layouts"]

#: Layouts kept at most (a report's figures hold a few thousand texts).
MAX_KEPT = 50_000
_LAYOUTS: dict[tuple[Any, ...], Any] = {}
#: A string's glyphs by the font object drawing it (the object held, so its id stays
#: its own), its size and the layout's settings.
_GLYPHS: dict[tuple[Any, ...], tuple[Any, list[tuple[Any, int, float, float]]]] = {}
#: A rendered glyph by its font object (held), its index, the sub-pixel part of its
#: place (1/64 px), the rotation, size, dpi and hinting: (font, bitmap, left, top), the
#: bitmap's corner less the whole pixels of its place.
_BITMAPS: dict[tuple[Any, ...], tuple[Any, Any, int, int]] = {}
_ORIGINAL_LAYOUT: Any = getattr(Text, "_get_layout", None)
_DEPTH = [0]


def _forget_glyphs() -> None:
    """A forked process gets new font objects from matplotlib (its font cache is cleared
    in the child): the glyphs kept with the parent's objects are dropped (drawn with them,
    a glyph could land in the wrong place). The layouts, plain numbers, stay."""
    _GLYPHS.clear()
    _BITMAPS.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_glyphs)


def _font_key(fp: Any) -> tuple[Any, ...]:
    """What a ``FontProperties`` hashes and compares by (matplotlib's own text caches)."""
    return (tuple(fp.get_family()), fp.get_slant(), fp.get_variant(), fp.get_weight(),
            fp.get_stretch(), fp.get_size_in_points(), fp.get_file(),
            fp.get_math_fontfamily())


def _renderer_key(renderer: Any) -> tuple[Any, ...]:
    """The renderer's kind and resolution: what its text metrics depend on. A
    ``MixedModeRenderer`` (SVG, PDF) measures with the renderer it currently draws with."""
    inner = getattr(renderer, "_renderer", renderer)
    return (type(renderer), type(inner), getattr(inner, "dpi", None), _FONT_SETTINGS[0])


def _font_settings() -> tuple[Any, ...]:
    """The settings a font is found and measured by (a family such as ``sans-serif`` is a
    list of names in ``rcParams``): read as a block starts, part of each layout's key."""
    return tuple((k, str(rcParams[k])) for k in sorted(rcParams)
                 if k.startswith(("font.", "mathtext.")) or k in _TEXT_SETTINGS)


_TEXT_SETTINGS = ("text.hinting", "text.hinting_factor", "text.kerning_factor")
_FONT_SETTINGS: list[tuple[Any, ...]] = [()]


def _layout_key(text: Any, renderer: Any) -> tuple[Any, ...] | None:
    """Everything ``Text._get_layout`` reads, or ``None`` for a text it would lay out
    from more (TeX, wrapped, mathtext: left to matplotlib)."""
    if text.get_usetex() or text.get_wrap():
        return None
    s = text.get_text()
    if text.get_parse_math() and "$" in s:
        return None
    return (s, _font_key(text._fontproperties), text._linespacing,
            text._get_multialignment(), text.get_rotation(), text.get_rotation_mode(),
            text._horizontalalignment, text._verticalalignment,
            text.get_figure(root=True).dpi, _renderer_key(renderer))


def _shared_layout(text: Any, renderer: Any) -> Any:
    key = _layout_key(text, renderer)
    if key is None:
        return _ORIGINAL_LAYOUT(text, renderer)
    layout = _LAYOUTS.get(key)
    if layout is None:
        if len(_LAYOUTS) >= MAX_KEPT:
            _LAYOUTS.clear()
        layout = _LAYOUTS[key] = _ORIGINAL_LAYOUT(text, renderer)
    return layout


@contextmanager
def shared_layouts() -> Iterator[None]:
    """Within the block, a text's layout is computed once for all texts of the same
    string and style drawn with the same kind of renderer (module docstring); outside it
    matplotlib lays out as before. The layouts are kept from one block to the next."""
    if _ORIGINAL_LAYOUT is None:  # another matplotlib: its own layout
        yield
        return
    if _DEPTH[0] == 0:
        _FONT_SETTINGS[0] = _font_settings()
        Text._get_layout = _shared_layout  # type: ignore[attr-defined]
    _DEPTH[0] += 1
    try:
        yield
    finally:
        _DEPTH[0] -= 1
        if _DEPTH[0] == 0:
            Text._get_layout = _ORIGINAL_LAYOUT  # type: ignore[attr-defined]


class LeanRendererAgg(RendererAgg):
    """matplotlib's Agg renderer with plain text drawn from a kept glyph layout and one
    rotation matrix a string (module docstring): the same FreeType and Agg calls with the
    same arguments as ``RendererAgg.draw_text``, so the same pixels."""

    def draw_text(self, gc: Any, x: float, y: float, s: str, prop: Any, angle: float,
                  ismath: Any = False, mtext: Any = None) -> None:
        if ismath:
            return super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
        flags = get_hinting_flag()
        features = mtext.get_fontfeatures() if mtext is not None else None
        language = mtext.get_language() if mtext is not None else None
        font = self._prepare_font(prop)  # as matplotlib: cleared, sized
        key = (id(font), s, prop.get_size_in_points(), self.dpi, flags, features, language)
        kept = _GLYPHS.get(key)
        if kept is None or kept[0] is not font:
            if len(_GLYPHS) >= MAX_KEPT:
                _GLYPHS.clear()
            kept = _GLYPHS[key] = (font, [
                (item.ft_object, item.glyph_index, item.x, item.y)
                for item in font._layout(s, flags=flags, features=features,
                                         language=language)])
        glyphs = kept[1]
        self._draw_glyphs(gc, x, y, angle, prop.get_size_in_points(), flags, glyphs)
        return None

    def _draw_glyphs(self, gc: Any, x: float, y: float, angle: float, size: float,
                     flags: Any, glyphs: list[tuple[Any, int, float, float]]) -> None:
        """``RendererAgg._draw_text_glyphs_and_boxes`` for glyphs without slant or
        stretch and no boxes, its per-glyph constants computed once."""
        from matplotlib.ft2font import RenderMode

        cos = math.cos(math.radians(angle))
        sin = math.sin(math.radians(angle))
        extend, slant = 1, 0
        matrix = (0x10000 * np.array([[cos, -sin], [sin, cos]])
                  @ [[extend, extend * slant], [0, 1]]).round().astype(int)
        antialiased = gc.get_antialiased()
        mode = RenderMode.NORMAL if antialiased else RenderMode.MONO
        height, dpi = self.height, self.dpi
        turn = (*matrix.ravel().tolist(), size, dpi, flags)
        for font, glyph_index, dx, dy in glyphs:  # dy is upwards
            px = round(0x40 * (x + dx * cos - dy * sin))
            py = round(0x40 * (height - y + dx * sin + dy * cos))  # FreeType's y is upwards
            # the same glyph a whole number of pixels away: the same bitmap, moved
            key = (id(font), glyph_index, px & 63, py & 63, *turn)
            kept = _BITMAPS.get(key) if antialiased else None
            if kept is not None and kept[0] is font:
                _, buffer, left, top = kept
                left, top = left + (px >> 6), top + (py >> 6)
            else:
                font.set_size(size, dpi)
                font._set_transform(matrix, [px, py])
                bitmap = font._render_glyph(glyph_index, flags, mode)
                buffer, left, top = bitmap.buffer, bitmap.left, bitmap.top
                if not antialiased:
                    buffer *= 0xff
                elif len(_BITMAPS) < MAX_KEPT:
                    _BITMAPS[key] = (font, buffer, left - (px >> 6), top - (py >> 6))
            # draw_text_image's y is downwards & the bitmap bottom side
            self._renderer.draw_text_image(
                buffer, left, int(height) - top + buffer.shape[0], 0, gc)
