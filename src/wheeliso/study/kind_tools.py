"""Small pieces the study kinds share: settings keys, the metric check, the best point."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.values import kind_of
from wheeliso.study.seam import (
    ERROR_COLUMN,
    PASSES_ALL,
    POINT_COLUMN,
    Parameter,
    PointEvaluator,
)

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["best_passing", "check_bounds", "check_metric", "point_of", "read_choice",
           "read_metric"]


def read_choice(section: Mapping[str, Any], key: str, where: str, choices: Sequence[str],
                default: str) -> str:
    """``where.key`` as one of ``choices`` (``default`` when absent)."""
    v = section.get(key, default)
    if not isinstance(v, str) or v not in choices:
        raise InputError(f"{where}.{key} must be one of {', '.join(map(repr, choices))}, "
                         f"got {kind_of(v)}")
    return v


def read_metric(section: Mapping[str, Any], key: str, where: str, default: str) -> str:
    """A metric column name (checked against the evaluator's columns by :func:`check_metric`)."""
    v = section.get(key, default)
    if not isinstance(v, str) or not v:
        raise InputError(f"{where}.{key} must be a metric column name, got {kind_of(v)}")
    return v


def check_metric(evaluate: PointEvaluator, n_parameters: int, metric: str, name: str) -> None:
    """Refuse a metric the evaluator does not compute, before any design is evaluated.

    An evaluator asked for no point returns the empty table with every column.
    """
    columns = [str(c) for c in evaluate(np.empty((0, n_parameters))).columns]
    if metric not in columns:
        raise InputError(f"{name} = {quoted(metric)} is not a column of the study's table; "
                         f"columns: {', '.join(columns)} (add the metric to study.metrics)")


def best_passing(table: pd.DataFrame, metric: str) -> pd.Series | None:
    """The row of the design meeting every criterion with the lowest ``metric``.

    Ties go to the lowest point index; ``None`` when no evaluated design passes.
    """
    ok = table[(table[ERROR_COLUMN] == "") & (table[PASSES_ALL] == 1.0)]
    ok = ok[np.isfinite(ok[metric].to_numpy(dtype=float))]
    if ok.empty:
        return None
    return ok.sort_values([metric, POINT_COLUMN], kind="mergesort").iloc[0]


def point_of(row: pd.Series, parameters: Sequence[Parameter]) -> dict[str, float]:
    """A row's parameter values, key -> value."""
    return {p.key: float(row[p.key]) for p in parameters}


def check_bounds(parameters: Sequence[Parameter], where: str) -> None:
    """Refuse a parameter without ``lower < upper`` (kinds needing bounds call it)."""
    for p in parameters:
        if p.lower is None or p.upper is None:
            raise InputError(f"study.parameters {p.key}: {where} needs lower and upper")
        if not p.lower < p.upper:
            raise InputError(f"study.parameters {p.key}: lower must be < upper, got "
                             f"{p.lower:g} and {p.upper:g} {p.unit}")
