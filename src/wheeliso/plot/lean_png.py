"""PNG files of the report's figures, the same pixels written for less: what
:class:`wheeliso.io.reports.figure_files.FigureWriter` saves a PNG with (issue 28,
"Drawing, restated").

matplotlib hands its Agg buffer (RGBA) to Pillow, whose PNG encoder tries five row
filters on every row and keeps the best: a tenth of a report figure's drawing time,
where the figure itself, black on white, compresses as well without any filter.
:func:`png_bytes` writes the buffer without a row filter (filter type 0), compressed by
zlib at :data:`ZLIB_LEVEL`, as RGB where every pixel is opaque (a figure on its opaque
face: the alpha channel says nothing) and as RGBA otherwise, with the chunks
matplotlib's PNG has (the ``Software`` text, the resolution). A viewer shows the same
pixels (tests/plot/test_lean_png.py decodes both and compares them).
:class:`LeanCanvasAgg` is matplotlib's Agg canvas writing its PNG so (the drawing is
matplotlib's own).
"""

from __future__ import annotations

import struct
import zlib
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

__all__ = ["LeanCanvasAgg", "ZLIB_LEVEL", "png_bytes"]

#: zlib level of the PNG data: 3 (as the files before), about as small as Pillow's
#: filtered level 3 on the report's figures and two to three times faster to write.
ZLIB_LEVEL = 3
_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return (struct.pack(">I", len(data)) + kind + data
            + struct.pack(">I", zlib.crc32(kind + data)))


def png_bytes(rgba: Any, dpi: float, text: dict[str, str] | None = None) -> bytes:
    """An ``(height, width, 4)`` uint8 RGBA image as PNG bytes: RGB where it is opaque
    everywhere, RGBA otherwise, rows unfiltered, zlib at :data:`ZLIB_LEVEL`; ``dpi`` as
    its ``pHYs`` resolution (pixels per metre, rounded as Pillow rounds) and ``text`` as
    ``tEXt`` chunks (latin-1). An empty image (height or width 0, which the PNG format
    forbids) is refused with a ValueError, as matplotlib (Pillow) refuses it."""
    image = np.asarray(rgba)
    if image.ndim != 3 or image.shape[2] != 4 or image.dtype != np.uint8:
        raise ValueError(f"png_bytes: image of shape {image.shape} and type {image.dtype}; "
                         "allowed: (height, width, 4) uint8")
    if image.shape[0] == 0 or image.shape[1] == 0:  # the PNG format: at least 1 x 1
        raise ValueError(f"png_bytes: image of shape {image.shape}: cannot write empty "
                         "image; allowed: height and width >= 1 (as matplotlib refuses it)")
    height, width, _ = image.shape
    opaque = bool((image[:, :, 3] == 255).all())
    channels = 3 if opaque else 4
    rows = np.empty((height, 1 + width * channels), dtype=np.uint8)
    rows[:, 0] = 0  # filter type 0 (none) on every row
    pixels = rows[:, 1:].reshape(height, width, channels)
    for c in range(channels):  # a channel at a time: 8x faster than copying RGB of RGBA
        pixels[:, :, c] = image[:, :, c]
    colour = 2 if opaque else 6  # truecolour, truecolour with alpha
    per_metre = int(dpi / 0.0254 + 0.5)
    parts = [_SIGNATURE,
             _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0))]
    parts += [_chunk(b"tEXt", k.encode("latin-1") + b"\0" + v.encode("latin-1"))
              for k, v in (text or {}).items()]
    parts += [_chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
              _chunk(b"IDAT", zlib.compress(rows.data, ZLIB_LEVEL)),
              _chunk(b"IEND", b"")]
    return b"".join(parts)


class LeanCanvasAgg(FigureCanvasAgg):
    """matplotlib's Agg canvas writing its PNG with :func:`png_bytes` (metadata as
    matplotlib writes it: its ``Software`` text unless given, ``None`` values left out)."""

    def print_png(self, filename_or_obj: Any, *, metadata: dict[str, Any] | None = None,
                  pil_kwargs: dict[str, Any] | None = None, **_: Any) -> None:
        import matplotlib as mpl
        from matplotlib import cbook

        FigureCanvasAgg.draw(self)
        text = {"Software": f"Matplotlib version{mpl.__version__}, https://matplotlib.org/",
                **(metadata or {})}
        data = png_bytes(np.asarray(self.buffer_rgba()), self.figure.dpi,
                         {k: v for k, v in text.items() if v is not None})
        with cbook.open_file_cm(filename_or_obj, "wb") as fh:
            fh.write(data)
