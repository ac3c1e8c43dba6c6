"""What a reproduced paper hands the report: rows of printed vs computed values, tables."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.design.criteria import ModelCriteria

if TYPE_CHECKING:  # the pipeline calls these; papers sit below it
    from wheeliso.models.support import ElasticSupport
    from wheeliso.pipeline import DesignAnalysis
    from wheeliso.spec import Design
    from wheeliso.wheel import Wheel

__all__ = ["PaperRow", "StudyTable", "PaperComparison", "Reference", "Cell",
           "input_differences"]

#: A table cell: plain JSON-like values only (numbers in the table's stated units).
Cell = str | int | float | bool | None | tuple[float, ...]


def input_differences(ours: Any, paper: Any, path: str, *,
                      ignore: frozenset[str] = frozenset(), rtol: float = 1e-9
                      ) -> list[tuple[str, Any, Any]]:
    """``(dotted field, ours, paper)`` for each input where ``ours`` differs from
    ``paper``: fields of frozen dataclasses compared one by one (recursively), numbers and
    arrays to ``rtol``, anything else by ``==``. Fields named in ``ignore`` (at any depth)
    are skipped; two dataclasses of different types are one difference (their types)."""
    if dataclasses.is_dataclass(ours) and dataclasses.is_dataclass(paper):
        if type(ours) is not type(paper):
            return [(path, type(ours).__name__, type(paper).__name__)]
        out: list[tuple[str, Any, Any]] = []
        for f in dataclasses.fields(ours):
            if f.name not in ignore:
                out += input_differences(getattr(ours, f.name), getattr(paper, f.name),
                                         f"{path}.{f.name}", ignore=ignore, rtol=rtol)
        return out
    if ours is None or paper is None or isinstance(ours, str) or isinstance(paper, str):
        return [] if ours == paper else [(path, ours, paper)]
    try:
        a, b = np.asarray(ours, dtype=float), np.asarray(paper, dtype=float)
    except (TypeError, ValueError):
        return [] if ours == paper else [(path, ours, paper)]
    same = a.shape == b.shape and bool(np.allclose(a, b, rtol=rtol, atol=0.0))
    return [] if same else [(path, ours, paper)]


@dataclass(frozen=True)
class PaperRow:
    """One printed value beside wheeliso's, both in ``unit``."""

    quantity: str
    unit: str
    paper: float
    wheeliso: float | None
    note: str = ""

    @property
    def difference(self) -> float | None:
        """``wheeliso - paper`` in ``unit``."""
        return None if self.wheeliso is None else self.wheeliso - self.paper

    @property
    def relative_difference(self) -> float | None:
        """``(wheeliso - paper) / paper``."""
        return None if self.wheeliso is None else (self.wheeliso - self.paper) / self.paper


@dataclass(frozen=True)
class StudyTable:
    """A paper study's results as a table the report prints as it is.

    ``columns`` maps each record key to its header (unit in it); every record has those
    keys.
    """

    key: str
    title: str
    note: str
    columns: tuple[tuple[str, str], ...]
    records: tuple[Mapping[str, Cell], ...]


@dataclass(frozen=True)
class PaperComparison:
    """A reproduced paper's printed values beside this analysis, and its studies.

    Attributes
    ----------
    reference : str
        The key of :data:`wheeliso.papers.REFERENCES`.
    title : str
        The paper, for a heading.
    note : str
        What the reader must know to read the rows (inconsistencies of the paper).
    rows : tuple of PaperRow
        Printed value, wheeliso's value, unit, difference, note.
    tables : tuple of StudyTable
        The paper's studies (e.g. layouts, mesh) as tables.
    studies : object
        The typed results of the paper's studies (one frozen type per paper).
    criteria : tuple of ModelCriteria
        The design criteria the paper's studies evaluated on models other than the
        design's (e.g. the wheel with its own modes): the design's verdict counts them
        (:func:`wheeliso.design.criteria.design_verdict`).
    """

    reference: str
    title: str
    note: str
    rows: tuple[PaperRow, ...]
    tables: tuple[StudyTable, ...] = ()
    studies: Any = field(default=None, compare=False)
    criteria: tuple[ModelCriteria, ...] = ()


def _no_wheels(design: Design) -> tuple[tuple[str, Wheel], ...]:
    return ()


@dataclass(frozen=True)
class Reference:
    """One reproduced paper: its studies and its comparison, as the pipeline runs them.

    ``studies(design, support, analysis)`` runs the paper's own studies (``support``: the
    design's, or the equivalent support of its platform; ``analysis``: the design's
    results, for studies that start from them); ``compare(analysis, studies)`` only
    reads results and returns the :class:`PaperComparison`. ``verdict_wheels(design)``
    names the wheels besides the design's (with their source) whose criteria, on the
    reduced model on the design's support, the design's verdict counts: the pipeline
    gets them from the studies (``PaperComparison.criteria``), a batch evaluation
    (:mod:`wheeliso.study.evaluate`) evaluates them itself.
    """

    name: str
    title: str
    studies: Callable[[Design, ElasticSupport, DesignAnalysis], Any]
    compare: Callable[[DesignAnalysis, Any], PaperComparison]
    verdict_wheels: Callable[[Design], tuple[tuple[str, Wheel], ...]] = _no_wheels
