"""The ``tolerance`` study kind: Monte Carlo over manufacturing tolerances.

Each parameter varies about its nominal (the base design's value) with its
``distribution``: ``normal`` with standard deviation ``tolerance / sigmas`` (default
``sigmas = 3``: the tolerance is the 3-sigma band of the process) or ``uniform`` on
``nominal +/- tolerance``. The draws are plain Monte Carlo from the study's recorded
seed (``numpy.random.Generator``), so the pass counts are binomial and their confidence
intervals exact: ``[study.tolerance] interval = "clopper-pearson"`` (default, the exact
interval, never narrower than its level) or ``"wilson"`` (score interval), both from
``scipy.stats.binomtest(...).proportion_ci`` at ``confidence`` (default 0.95).

Point 0 is the nominal design (saved as ``nominal_design.toml``); points 1..samples are
the Monte Carlo draws, and only they enter the probabilities. A draw that cannot be
evaluated (an invalid design, a singular model) counts as failing every criterion, and
their number is reported.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import binomtest

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_STUDY_DESIGNS
from wheeliso.io.designfile.values import check_keys, read_number, read_whole
from wheeliso.spec import PLATFORM_MODELS, WHEEL_MODELS
from wheeliso.study.kind_tools import read_choice
from wheeliso.study.metrics import MODEL_PASS_COLUMNS
from wheeliso.study.seam import (
    ERROR_COLUMN,
    PASSES_ALL,
    POINT_COLUMN,
    Parameter,
    PointEvaluator,
    StudyOutcome,
    margin_columns,
)

__all__ = ["TOLERANCE", "ToleranceKind", "ToleranceSettings", "draw_points",
           "pass_probabilities", "metric_distributions"]

_KEYS = {"samples", "confidence", "interval"}
INTERVALS = {"clopper-pearson": "exact", "wilson": "wilson"}


@dataclass(frozen=True)
class ToleranceSettings:
    """``[study.tolerance]``, validated."""

    samples: int = 200
    confidence: float = 0.95
    interval: str = "clopper-pearson"


def draw_points(settings: ToleranceSettings, parameters: Sequence[Parameter],
                rng: np.random.Generator) -> np.ndarray:
    """``samples`` Monte Carlo draws about the nominal, (samples, n_parameters)."""
    n, d = settings.samples, len(parameters)
    z = rng.standard_normal((n, d))
    u = rng.uniform(-1.0, 1.0, (n, d))
    out = np.empty((n, d))
    for j, p in enumerate(parameters):
        tol = 0.0 if p.tolerance is None else p.tolerance
        out[:, j] = p.nominal + (tol * u[:, j] if p.distribution == "uniform"
                                 else p.sigma * z[:, j])
    return out


def pass_probabilities(draws: pd.DataFrame, settings: ToleranceSettings) -> pd.DataFrame:
    """Per criterion (the design's model), for all of them on each model the verdict
    evaluated, and for the verdict: passed, samples, probability, interval.

    A draw passes a criterion when it was evaluated and its margin is not negative (NaN:
    the criterion does not apply to that design); a criterion that applies to no draw
    (a 6-DOF model has no seventh mode) and a model no draw has are left out.
    """
    ok = (draws[ERROR_COLUMN] == "").to_numpy()
    rows = []
    models = {c: f"all criteria on the {PLATFORM_MODELS[p]}, {WHEEL_MODELS[w]}"
              for (p, w), c in MODEL_PASS_COLUMNS.items() if c in draws.columns}
    for col in [*margin_columns(draws), *models, PASSES_ALL]:
        values = draws[col].to_numpy(dtype=float)
        if col != PASSES_ALL and not np.isfinite(values[ok]).any():
            continue
        flags = col == PASSES_ALL or col in models  # 1/0, else a margin
        passed = ok & (values == 1.0) if flags else ok & ~(values < 0.0)
        k, n = int(passed.sum()), len(draws)
        ci = binomtest(k, n).proportion_ci(settings.confidence, INTERVALS[settings.interval])
        name = ("all criteria" if col == PASSES_ALL
                else models.get(col, col.removeprefix("margin_")))
        rows.append({"criterion": name, "passed": k, "samples": n, "probability": k / n,
                     "ci_low": float(ci.low), "ci_high": float(ci.high)})
    return pd.DataFrame(rows)


def metric_distributions(table: pd.DataFrame, parameters: Sequence[Parameter]) -> pd.DataFrame:
    """Each metric's nominal value and its distribution over the evaluated draws (the
    criteria's limits, the same for every draw, are left out)."""
    skip = {POINT_COLUMN, ERROR_COLUMN, *(p.key for p in parameters)}
    nominal, draws = table.iloc[0], table.iloc[1:]
    draws = draws[draws[ERROR_COLUMN] == ""]
    rows = []
    for col in (c for c in table.columns if c not in skip and not c.startswith("limit_")):
        v = draws[col].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        stats = ({"mean": v.mean(), "std": v.std(ddof=1) if v.size > 1 else np.nan,
                  "min": v.min(), "p05": np.percentile(v, 5), "p50": np.percentile(v, 50),
                  "p95": np.percentile(v, 95), "max": v.max()} if v.size else {})
        rows.append({"metric": col, "nominal": float(nominal[col]), "evaluated": int(v.size),
                     **{k: float(x) for k, x in stats.items()}})
    return pd.DataFrame(rows)


class ToleranceKind:
    """Monte Carlo tolerance study; see the module docstring."""

    name = "tolerance"
    parameter_keys = frozenset({"tolerance", "tolerance_percent", "distribution", "sigmas"})

    def named_columns(self, settings: ToleranceSettings) -> dict[str, str]:
        return {}

    def parse(self, section: Mapping[str, Any],
              parameters: Sequence[Parameter]) -> ToleranceSettings:
        check_keys(dict(section), _KEYS, "study.tolerance.")
        for p in parameters:
            if p.tolerance is None:
                raise InputError(f"study.parameters {p.key}: a tolerance study needs "
                                 "tolerance or tolerance_percent")
        n = read_whole(dict(section), "samples", "study.tolerance", ToleranceSettings.samples,
                       lo=2, hi=MAX_STUDY_DESIGNS - 1, why="MAX_STUDY_DESIGNS, with the nominal")
        conf = read_number(dict(section), "confidence", "study.tolerance",
                           ToleranceSettings.confidence, lo=0.0, hi=1.0, lo_open=True)
        if conf >= 1.0:
            raise InputError(f"study.tolerance.confidence must be < 1, got {conf:g}")
        interval = read_choice(section, "interval", "study.tolerance", tuple(INTERVALS),
                               ToleranceSettings.interval)
        return ToleranceSettings(samples=n, confidence=conf, interval=interval)

    def run(self, settings: ToleranceSettings, parameters: Sequence[Parameter],
            evaluate: PointEvaluator, rng: np.random.Generator) -> StudyOutcome:
        nominal = np.array([[p.nominal for p in parameters]])
        table = pd.concat([evaluate(nominal), evaluate(draw_points(settings, parameters, rng))],
                          ignore_index=True)
        draws = table.iloc[1:]
        probs = pass_probabilities(draws, settings)
        every = probs.iloc[-1]
        level = f"{100 * settings.confidence:g} %"
        numbers = {"samples": float(settings.samples),
                   "pass probability, all criteria": float(every["probability"]),
                   f"{level} interval, low": float(every["ci_low"]),
                   f"{level} interval, high": float(every["ci_high"]),
                   "draws that could not be evaluated": float((draws[ERROR_COLUMN] != "").sum())}
        notes = (f"{settings.samples} Monte Carlo draws about the nominal design (point 0, "
                 "not counted)", f"{level} {settings.interval} interval of each pass "
                 "probability (scipy.stats.binomtest); a draw that could not be evaluated "
                 "counts as failing")
        return StudyOutcome(kind=self.name, table=table, numbers=numbers,
                            tables={"pass_probability": probs,
                                    "metric_distribution": metric_distributions(table,
                                                                                parameters)},
                            best={p.key: p.nominal for p in parameters}, best_label="nominal",
                            notes=notes)


TOLERANCE = ToleranceKind()
