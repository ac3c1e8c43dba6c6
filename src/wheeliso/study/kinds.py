"""The study kinds: ``KINDS`` maps a ``[study] kind`` name to its kind object.

The seam (contract, also used by the ``optimise`` kind):

- :class:`~wheeliso.study.seam.Parameter`: a varied design-file key, its nominal, bounds,
  grid, tolerance and distribution, in the key's unit;
- :data:`~wheeliso.study.seam.PointEvaluator`: points ``(n, n_parameters)`` -> a DataFrame
  of ``n`` rows in order (``point``, parameter columns, metric columns, ``error``),
  memoised in the results file (resume) and evaluated in chunks on the executor;
- :class:`~wheeliso.study.seam.StudyKind`: ``name``, ``parameter_keys`` (the parameter
  keys it reads), ``parse(section, parameters)`` of the ``[study.<name>]`` table,
  ``named_columns(settings)`` (the columns its settings name, checked before any design),
  ``run(settings, parameters, evaluate, rng) -> StudyOutcome``;
- :class:`~wheeliso.study.seam.StudyOutcome`: the table, the kind's numbers and tables for
  ``study.md``, the best or nominal point (written as a design file), notes, the figure.

How to add a kind: a module in ``wheeliso/study/`` importing the seam from
``wheeliso.study.seam`` (not from here: this module imports the kinds), a figure function
in ``wheeliso.plot.study.FIGURES`` under the kind's name, and one row below.
"""

from __future__ import annotations

from wheeliso.study.grid import GRID
from wheeliso.study.optimise import OPTIMISE
from wheeliso.study.sample import SAMPLE
from wheeliso.study.seam import (
    DISTRIBUTIONS,
    ERROR_COLUMN,
    PASSES_ALL,
    POINT_COLUMN,
    Parameter,
    PointEvaluator,
    StudyKind,
    StudyOutcome,
    key_unit,
    margin_columns,
)
from wheeliso.study.tolerance import TOLERANCE

__all__ = [
    "DISTRIBUTIONS", "ERROR_COLUMN", "KINDS", "PASSES_ALL", "POINT_COLUMN", "Parameter",
    "PointEvaluator", "StudyKind", "StudyOutcome", "key_unit", "margin_columns",
]

#: Study kinds by name (``[study] kind``).
KINDS: dict[str, StudyKind] = {
    GRID.name: GRID,
    SAMPLE.name: SAMPLE,
    TOLERANCE.name: TOLERANCE,
    OPTIMISE.name: OPTIMISE,
}
