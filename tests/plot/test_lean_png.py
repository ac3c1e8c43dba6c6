"""The report's PNG writer (wheeliso.plot.lean_png.png_bytes), read back by Pillow (the
independent decoder): the same pixels, RGB where every pixel is opaque and RGBA
otherwise, the resolution and text chunks matplotlib's PNG has; a figure saved through
LeanCanvasAgg shows the pixels matplotlib's own PNG shows."""

from __future__ import annotations

from io import BytesIO

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from wheeliso.plot.lean_png import LeanCanvasAgg, png_bytes


def _decoded(data: bytes) -> Image.Image:
    image = Image.open(BytesIO(data))
    image.load()
    return image


def _random_rgba(opaque: bool) -> np.ndarray:
    rng = np.random.default_rng(28)
    rgba = rng.integers(0, 256, size=(37, 53, 4), dtype=np.uint8)
    if opaque:
        rgba[:, :, 3] = 255
    return rgba


def test_opaque_image_written_as_rgb_with_the_same_pixels() -> None:
    rgba = _random_rgba(opaque=True)
    image = _decoded(png_bytes(rgba, 130.0, {"Software": "wheeliso test"}))
    assert image.mode == "RGB"
    assert np.array_equal(np.asarray(image), rgba[:, :, :3])
    assert image.info["Software"] == "wheeliso test"
    # pHYs: int(130 / 0.0254 + 0.5) = 5118 pixels per metre, read back as 129.9972 dpi
    assert image.info["dpi"] == pytest.approx((5118 * 0.0254, 5118 * 0.0254), abs=1e-3)


def test_image_with_transparency_written_as_rgba() -> None:
    rgba = _random_rgba(opaque=False)
    image = _decoded(png_bytes(rgba, 72.0))
    assert image.mode == "RGBA"
    assert np.array_equal(np.asarray(image), rgba)


def test_refuses_what_is_not_an_rgba_byte_image() -> None:
    with pytest.raises(ValueError, match=r"shape \(4, 4, 3\).*allowed: \(height, width, 4\)"):
        png_bytes(np.zeros((4, 4, 3), dtype=np.uint8), 72.0)


def _figure() -> Figure:
    fig = Figure(figsize=(3.0, 2.0))
    ax = fig.subplots()
    ax.semilogy([1.0, 2.0, 3.0], [1.0, 30.0, 2.0], label="a curve")
    ax.set_title("a title")
    ax.legend()
    return fig


def test_figure_saved_through_the_lean_canvas_shows_matplotlibs_pixels() -> None:
    reference, lean = BytesIO(), BytesIO()
    _figure().savefig(reference, format="png", dpi=80)
    fig = _figure()
    LeanCanvasAgg(fig)
    fig.savefig(lean, format="png", dpi=80, metadata={"Author": "a test"})
    a, b = _decoded(reference.getvalue()), _decoded(lean.getvalue())
    assert b.mode == "RGB" and a.size == b.size
    assert np.array_equal(np.asarray(a.convert("RGB")), np.asarray(b))
    assert np.asarray(a)[:, :, 3].min() == 255  # matplotlib's own: opaque, as RGBA
    assert b.info["Author"] == "a test"
    assert b.info["Software"] == a.info["Software"] and b.info["dpi"] == a.info["dpi"]


@pytest.mark.parametrize("shape", [(0, 5, 4), (5, 0, 4), (0, 0, 4)])
def test_refuses_an_empty_image_as_matplotlib_does(shape: tuple[int, int, int]) -> None:
    # the PNG specification (IHDR): width and height are 1 to 2^31 - 1; matplotlib's own
    # writer (Pillow) raises ValueError "cannot write empty image" for a figure of size 0
    with pytest.raises(ValueError, match=r"cannot write empty image; allowed: height and"):
        png_bytes(np.zeros(shape, dtype=np.uint8), 72.0)
    fig = Figure(figsize=(0.0, 2.0))
    LeanCanvasAgg(fig)
    with pytest.raises(ValueError, match="cannot write empty image"):
        fig.savefig(BytesIO(), format="png", dpi=80)
