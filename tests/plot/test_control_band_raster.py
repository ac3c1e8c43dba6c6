"""The impulse figure's band of the largest |Va| (plot/control._actuator_voltages): a
polygon of every sample, rasterized in the vector formats (an image in the SVG, not a
path of 2 x 20 001 vertices), drawn in the PNG as it was as a polygon (the same bytes
as the same figure with the band left vector)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from wheeliso.control.study.results import ControlledResponse
from wheeliso.io.reports.figure_files import FigureWriter
from wheeliso.plot.control import MAX_VOLTAGE_LINES, plot_response

pytest.importorskip("matplotlib")

N = 20_001  # the samples of an example's impulse record


def _figure():
    """An impulse record with more distinct loops than MAX_VOLTAGE_LINES: the band."""
    t = np.linspace(0.0, 5.0, N)
    va = {f"Va_b{k}_s2": (k + 1) * np.exp(-t) * np.sin(2 * np.pi * 14 * t + k)
          for k in range(4)}
    va |= {f"Va_b{k}_s4": 0.5 * np.exp(-t) * np.cos(2 * np.pi * 14 * t + k)
           for k in range(4)}
    assert len(va) > MAX_VOLTAGE_LINES
    y = np.exp(-t) * np.sin(2 * np.pi * 14 * t)
    rec = ControlledResponse(name="impulse_x", description="band", t=t, speed=0.0,
                             input={}, open_loop={"Fx_out": y, "x": y},
                             closed_loop={"Fx_out": 0.5 * y, "x": 0.5 * y, **va},
                             frequencies_hz=np.linspace(0.0, 100.0, 101),
                             spectra_open={"Fx_out": np.ones(101)},
                             spectra_closed={"Fx_out": np.ones(101)})
    return plot_response(rec)


def test_band_is_an_image_in_the_svg_and_the_same_pixels_in_the_png(tmp_path: Path) -> None:
    fig = _figure()
    (band,) = fig.get_axes()[-1].collections
    assert band.get_rasterized() and len(band.get_paths()[0].vertices) >= 2 * N
    FigureWriter(("png", "svg")).save(fig, tmp_path / "raster")
    svg = (tmp_path / "raster.svg").read_text()
    assert svg.count("<image") == 1
    longest = max(len(re.findall(r"[ML] ", d)) for d in re.findall(r' d="([^"]*)"', svg))
    assert longest < N  # no path holds the band's 2 N vertices (a line: simplified)

    vector = _figure()
    vector.get_axes()[-1].collections[0].set_rasterized(False)
    FigureWriter(("png",)).save(vector, tmp_path / "vector")
    assert (tmp_path / "vector.png").read_bytes() == (tmp_path / "raster.png").read_bytes()
