"""Reproduced papers: one row of :data:`REFERENCES` per paper.

Each paper is its own package (printed values, designs, studies, comparison). A design
names one with ``reference = "<name>"``; the pipeline runs its studies and comparison and
stores the typed :class:`PaperComparison` on the analysis, which the report only formats.
A second paper is a new package and a new row here.
"""

from __future__ import annotations

from typing import Any

from wheeliso.errors import InputError
from wheeliso.papers import zhou_li_2012 as _zhou_li_2012
from wheeliso.papers.types import PaperComparison, PaperRow, Reference, StudyTable

__all__ = ["LEGACY_REFERENCE", "REFERENCES", "WHEEL_PRESETS", "PaperComparison", "PaperRow",
           "Reference", "StudyTable", "reference"]

#: Every reproduced paper, by the name design files use.
REFERENCES: dict[str, Reference] = {
    _zhou_li_2012.REFERENCE: Reference(
        name=_zhou_li_2012.REFERENCE, title=_zhou_li_2012.TITLE,
        studies=_zhou_li_2012.run_studies, compare=_zhou_li_2012.compare,
        verdict_wheels=_zhou_li_2012.verdict_wheels),
}

#: Every paper's wheels as design-file presets (``wheel.preset``;
#: :mod:`wheeliso.io.designfile.presets` reads them like the preset data files), one entry
#: per paper.
WHEEL_PRESETS: tuple[dict[str, Any], ...] = (*_zhou_li_2012.WHEEL_PRESETS,)

#: The paper the deprecated design-file key ``compare_with_paper = true`` meant.
LEGACY_REFERENCE = _zhou_li_2012.REFERENCE


def reference(name: str, *, key: str = "reference") -> Reference:
    """The registered paper ``name``; an :class:`InputError` naming ``key`` otherwise."""
    if not isinstance(name, str) or name not in REFERENCES:
        raise InputError(f"{key} = {name!r} is not a known reference; known: "
                         f"{', '.join(repr(k) for k in REFERENCES)}")
    return REFERENCES[name]
