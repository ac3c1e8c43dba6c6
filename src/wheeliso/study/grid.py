"""The ``grid`` study kind: a full-factorial grid over 1 to 4 parameters.

Each parameter gives its grid as ``values = [...]`` or ``lower``, ``upper`` and ``n``
(evenly spaced, both ends included). Points run in C order (the last parameter fastest).
The outcome: every design, the share meeting every criterion, and the design meeting
every criterion with the lowest ``[study.grid] metric`` (saved as ``best_design.toml``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_STUDY_DESIGNS
from wheeliso.io.designfile.values import check_keys
from wheeliso.study.kind_tools import best_passing, check_metric, point_of, read_metric
from wheeliso.study.seam import ERROR_COLUMN, PASSES_ALL, Parameter, PointEvaluator, StudyOutcome

__all__ = ["GRID", "GridKind", "GridSettings", "MAX_GRID_PARAMETERS", "grid_points"]

#: Most parameters of a grid: a full-factorial grid grows as n^d; beyond 4 use ``sample``.
MAX_GRID_PARAMETERS = 4
_KEYS = {"metric"}


@dataclass(frozen=True)
class GridSettings:
    """``[study.grid]``: ``metric`` is the column mapped in the figure and minimised for the
    best design (default ``peak_Fx_out_N``)."""

    metric: str = "peak_Fx_out_N"


def grid_values(p: Parameter) -> tuple[float, ...]:
    """The parameter's grid: its ``values``, else ``n`` points from ``lower`` to ``upper``."""
    if p.values is not None:
        return p.values
    if p.lower is None or p.upper is None or p.n is None:
        raise InputError(f"study.parameters {p.key}: a grid needs values = [...] or lower, "
                         "upper and n")
    if not p.lower < p.upper:
        raise InputError(f"study.parameters {p.key}: lower must be < upper, got "
                         f"{p.lower:g} and {p.upper:g} {p.unit}")
    return tuple(float(x) for x in np.linspace(p.lower, p.upper, p.n))


def grid_points(parameters: Sequence[Parameter]) -> np.ndarray:
    """Every combination of the parameters' grids, (n_points, n_parameters), C order."""
    axes = [grid_values(p) for p in parameters]
    return np.array(list(itertools.product(*axes)), dtype=float).reshape(-1, len(parameters))


class GridKind:
    """Full-factorial grid; see the module docstring."""

    name = "grid"
    parameter_keys = frozenset({"lower", "upper", "n", "values"})

    def named_columns(self, settings: GridSettings) -> dict[str, str]:
        return {"study.grid.metric": settings.metric}

    def parse(self, section: Mapping[str, Any], parameters: Sequence[Parameter]) -> GridSettings:
        check_keys(dict(section), _KEYS, "study.grid.")
        if not 1 <= len(parameters) <= MAX_GRID_PARAMETERS:
            raise InputError(f"a grid study takes 1 to {MAX_GRID_PARAMETERS} parameters "
                             f"(MAX_GRID_PARAMETERS), got {len(parameters)}; use kind = "
                             "\"sample\" for more")
        size = math.prod(len(grid_values(p)) for p in parameters)
        if size > MAX_STUDY_DESIGNS:
            raise InputError(f"the grid has {size} points (the product of the parameters' "
                             f"grid sizes); at most {MAX_STUDY_DESIGNS} (MAX_STUDY_DESIGNS)")
        return GridSettings(metric=read_metric(section, "metric", "study.grid",
                                               GridSettings.metric))

    def run(self, settings: GridSettings, parameters: Sequence[Parameter],
            evaluate: PointEvaluator, rng: np.random.Generator) -> StudyOutcome:
        check_metric(evaluate, len(parameters), settings.metric, "study.grid.metric")
        table = evaluate(grid_points(parameters))
        n = len(table)
        passing = int((table[PASSES_ALL] == 1.0).sum())
        failed = int((table[ERROR_COLUMN] != "").sum())
        row = best_passing(table, settings.metric)
        best = None if row is None else point_of(row, parameters)
        numbers: dict[str, float] = {"designs": n, "designs meeting every criterion": passing,
                                     "designs that could not be evaluated": failed}
        if row is not None:
            numbers[f"best {settings.metric}"] = float(row[settings.metric])
        notes = ("best: the design meeting every criterion with the lowest "
                 f"{settings.metric}" + ("" if best is not None else
                                         "; no design of the grid meets every criterion"),)
        return StudyOutcome(kind=self.name, table=table, numbers=numbers, best=best,
                            best_label="best", notes=notes,
                            plot_settings={"metric": settings.metric})


GRID = GridKind()
