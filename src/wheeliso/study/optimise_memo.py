"""The optimiser's memo (:mod:`wheeliso.study.optimise`): the objective and the margins of
each point, evaluated once, and the history table of every evaluated row."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wheeliso.study.seam import ERROR_COLUMN, POINT_COLUMN, PointEvaluator

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["ERROR_MARGIN", "NA_MARGIN", "Memo"]

#: The margin a design that could not be evaluated is given for every constraint: the
#: normalised margins are of order 1, so it is infeasible beyond any evaluated design.
ERROR_MARGIN = -1.0e6
#: The margin a criterion that does not apply (NaN) is given: clear of any limit, so it
#: never constrains (scipy's violation is ``max(0 - margin, 0)``; NaN or inf would spoil it).
NA_MARGIN = 1.0e6

class Memo:
    """The objective and the margins of points, one evaluation per point.

    scipy asks for the constraints of a whole trial population (one batch here), then for
    the objective of its feasible members (served from this memo); every evaluated row is
    kept with the generation that first asked for it.
    """

    def __init__(self, evaluate: PointEvaluator, objective: str,
                 constraints: tuple[str, ...]) -> None:
        self._evaluate = evaluate
        self._objective = objective
        self._constraints = constraints
        self._values: dict[bytes, tuple[float, np.ndarray]] = {}
        self.frames: list[pd.DataFrame] = []
        self.generation = 0

    def _lookup(self, x: np.ndarray) -> list[tuple[float, np.ndarray]]:
        points = np.atleast_2d(np.asarray(x, dtype=float).T)  # scipy: (N, S) or (N,)
        keys = [p.tobytes() for p in points]
        new = [i for i, k in enumerate(keys) if k not in self._values]
        new = [i for j, i in enumerate(new) if keys[i] not in {keys[n] for n in new[:j]}]
        if new:
            rows = self._evaluate(points[new]).reset_index(drop=True)
            rows.insert(len(rows.columns), "generation", self.generation)
            self.frames.append(rows)
            for i, (_, row) in zip(new, rows.iterrows(), strict=True):
                self._values[keys[i]] = self._numbers(row)
        return [self._values[k] for k in keys]

    def _numbers(self, row: pd.Series) -> tuple[float, np.ndarray]:
        if row[ERROR_COLUMN]:
            return np.inf, np.full(len(self._constraints), ERROR_MARGIN)
        margins = row[list(self._constraints)].to_numpy(dtype=float)
        objective = float(row[self._objective])
        # NaN margin: the criterion does not apply to this model (passes_all's rule)
        return (objective if np.isfinite(objective) else np.inf,
                np.where(np.isnan(margins), NA_MARGIN, margins))

    def objective(self, x: np.ndarray) -> np.ndarray | float:
        values = np.array([v[0] for v in self._lookup(x)])
        return values if np.ndim(x) == 2 else float(values[0])

    def margins(self, x: np.ndarray) -> np.ndarray:
        values = np.array([v[1] for v in self._lookup(x)])  # (S, M)
        if np.ndim(x) == 2 and self.generation == 0:
            # scipy's first population-wide call: the initial population is in; what
            # follows is generation 1 (the callback numbers the next ones)
            self.generation = 1
        return values.T if np.ndim(x) == 2 else values[0]

    def table(self) -> pd.DataFrame:
        import pandas as pd

        return pd.concat(self.frames, ignore_index=True).sort_values(
            POINT_COLUMN, kind="mergesort").reset_index(drop=True)
