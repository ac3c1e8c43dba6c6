"""What each figure of the report shows and how it was computed: one caption per figure.

The HTML report prints these under the figures. Each caption is the ``caption`` of its
figure's row in ``FIGURES`` of :mod:`wheeliso.io.reports.figures`; adding a figure to the report
adds its caption there.
"""

from __future__ import annotations

from wheeliso.io.reports.figures import FIGURES

__all__ = ["FIGURE_CAPTIONS", "caption"]

# The caption of every figure the report can write, by stem.
FIGURE_CAPTIONS: dict[str, str] = {f.stem: f.caption for f in FIGURES}


def caption(stem: str) -> str:
    """The caption of the figure ``stem`` (``"campbell"``); a KeyError names a figure that
    has none (every row of the figure table has one)."""
    return FIGURE_CAPTIONS[stem]
