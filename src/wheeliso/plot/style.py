"""Line styles per mode type, shared by the figures."""

from __future__ import annotations

from typing import Any

#: (colour, line style, legend label) per mode type.
MODE_STYLE: dict[str, tuple[str, str | tuple[int, tuple[int, int]], str]] = {
    "forward": ("tab:red", "-", "forward whirl"),
    "backward": ("tab:blue", "--", "backward whirl"),
    "radial": ("tab:gray", "-", "radial (no whirl sense)"),
    "axial": ("tab:green", ":", "axial translation"),
    "torsional": ("tab:purple", "-.", "axial rotation"),
    "local": ("tab:brown", (0, (1, 1)), "local (platform)"),
}


def new_axes(ax: Any, figsize: tuple[float, float] = (7.0, 4.5)) -> Any:
    """Return ``ax`` or a fresh axes on a new figure (no pyplot state)."""
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot()
