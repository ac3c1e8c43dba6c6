"""The ``sample`` study kind: Latin hypercube or Sobol samples over the parameters' bounds.

``[study.sample]``: ``method`` (``"lhs"``, default, or ``"sobol"``, scrambled; a power of
2 samples), ``samples`` and ``metric``. The points come from ``scipy.stats.qmc`` seeded
by the study's recorded seed, scaled to each parameter's ``[lower, upper]``. The outcome
is the table, the share meeting every criterion and the passing design with the lowest
``metric`` (``best_design.toml``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import qmc

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_STUDY_DESIGNS
from wheeliso.io.designfile.values import check_keys, read_whole
from wheeliso.study.kind_tools import (
    best_passing,
    check_bounds,
    check_metric,
    point_of,
    read_choice,
    read_metric,
)
from wheeliso.study.seam import ERROR_COLUMN, PASSES_ALL, Parameter, PointEvaluator, StudyOutcome

__all__ = ["SAMPLE", "SampleKind", "SampleSettings", "sample_points"]

_KEYS = {"method", "samples", "metric"}
METHODS = ("lhs", "sobol")


@dataclass(frozen=True)
class SampleSettings:
    """``[study.sample]``, validated."""

    method: str = "lhs"
    samples: int = 64
    metric: str = "peak_Fx_out_N"


def sample_points(settings: SampleSettings, parameters: Sequence[Parameter],
                  rng: np.random.Generator) -> np.ndarray:
    """``samples`` points in the parameters' bounds, (samples, n_parameters)."""
    d = len(parameters)
    engine: qmc.QMCEngine
    if settings.method == "sobol":
        engine = qmc.Sobol(d, scramble=True, rng=rng)
    else:
        engine = qmc.LatinHypercube(d, rng=rng)
    unit = engine.random(settings.samples)
    lo = np.array([p.bounds[0] for p in parameters])
    hi = np.array([p.bounds[1] for p in parameters])
    return np.asarray(qmc.scale(unit, lo, hi), dtype=float)


class SampleKind:
    """Space-filling samples; see the module docstring."""

    name = "sample"
    parameter_keys = frozenset({"lower", "upper"})

    def named_columns(self, settings: SampleSettings) -> dict[str, str]:
        return {"study.sample.metric": settings.metric}

    def parse(self, section: Mapping[str, Any],
              parameters: Sequence[Parameter]) -> SampleSettings:
        check_keys(dict(section), _KEYS, "study.sample.")
        check_bounds(parameters, "a sample study")
        method = read_choice(section, "method", "study.sample", METHODS, SampleSettings.method)
        n = read_whole(dict(section), "samples", "study.sample", SampleSettings.samples, lo=1,
                       hi=MAX_STUDY_DESIGNS, why="MAX_STUDY_DESIGNS")
        if method == "sobol" and n & (n - 1):
            raise InputError(f"study.sample.samples must be a power of 2 for method = "
                             f"\"sobol\" (its balance properties need it), got {n}")
        return SampleSettings(method=method, samples=n,
                              metric=read_metric(section, "metric", "study.sample",
                                                 SampleSettings.metric))

    def run(self, settings: SampleSettings, parameters: Sequence[Parameter],
            evaluate: PointEvaluator, rng: np.random.Generator) -> StudyOutcome:
        check_metric(evaluate, len(parameters), settings.metric, "study.sample.metric")
        table = evaluate(sample_points(settings, parameters, rng))
        row = best_passing(table, settings.metric)
        numbers: dict[str, float] = {
            "designs": len(table),
            "designs meeting every criterion": int((table[PASSES_ALL] == 1.0).sum()),
            "designs that could not be evaluated": int((table[ERROR_COLUMN] != "").sum()),
        }
        if row is not None:
            numbers[f"best {settings.metric}"] = float(row[settings.metric])
        method = "Latin hypercube" if settings.method == "lhs" else "scrambled Sobol"
        notes = (f"{settings.samples} {method} samples (scipy.stats.qmc) over the bounds",
                 "best: the design meeting every criterion with the lowest "
                 f"{settings.metric}" + ("" if row is not None else
                                         "; no sampled design meets every criterion"))
        return StudyOutcome(kind=self.name, table=table, numbers=numbers,
                            best=None if row is None else point_of(row, parameters),
                            best_label="best", notes=notes,
                            plot_settings={"metric": settings.metric})


SAMPLE = SampleKind()
