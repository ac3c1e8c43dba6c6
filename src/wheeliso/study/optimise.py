"""The ``optimise`` study kind: minimise a metric subject to every criterion's margin >= 0.

``[study.optimise]`` names the ``objective`` (a metric column, default ``peak_Fx_out_N``:
the peak transmitted force at O over the working speed range), the ``constraints``
(margin columns, default every ``margin_<criterion>`` of the table: each must be >=
``min_margin``, default 0) and the budget; the parameters' ``lower``/``upper`` bound the
search.

Method: :func:`scipy.optimize.differential_evolution` with ``vectorized=True`` (so
``updating="deferred"``): each generation's trial population goes to the study's
:data:`~wheeliso.study.seam.PointEvaluator` as **one batch**, which the runner splits into
chunks on its executor (serial or Dask). The margins are a
:class:`~scipy.optimize.NonlinearConstraint` with ``lb = min_margin``: scipy's feasibility rules
(Lampinen 2002) prefer a feasible point to an infeasible one and, between infeasible ones,
the smaller summed violation; the normalised margins of :mod:`wheeliso.study.metrics`
make that sum comparable across criteria. A point's objective and constraints share one
evaluation (:class:`_Memo`). A margin that is NaN (a criterion the model cannot evaluate,
e.g. the seventh frequency of a 6-DOF model) does not constrain, as in ``passes_all``; a
design that cannot be evaluated (an error row) is infeasible.

The base design (every parameter's ``nominal``) starts in the initial population when it
lies within the bounds, so the optimum is never worse than a feasible base design and the
report compares the two. The random generator is the study's (``[study] seed``): a rerun
asks for the same points, which the runner serves from the results file, so an interrupted
optimisation resumes and gives the same history and optimum.

Polish (``polish = true``): scipy's ``trust-constr`` from the optimum, off by default: it
differentiates by finite steps, one design per call (no batch), and the peak over a speed
grid is only piecewise smooth (the peak's speed jumps between grid points and range ends),
so it mostly spends designs; it is kept only if it ends feasible and lower.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import NonlinearConstraint, OptimizeResult, differential_evolution

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_STUDY_DESIGNS
from wheeliso.io.designfile.values import check_keys, kind_of, read_flag, read_number, read_whole
from wheeliso.study.kind_tools import check_metric, read_metric
from wheeliso.study.optimise_memo import Memo
from wheeliso.study.optimise_tables import feasible_mask, history_table, pareto_front
from wheeliso.study.seam import (
    POINT_COLUMN,
    Parameter,
    PointEvaluator,
    StudyOutcome,
)

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["MAX_GENERATIONS", "MAX_POLISH_ITERATIONS", "MAX_POPSIZE", "OPTIMISE",
           "OptimiseKind", "OptimiseSettings", "Optimisation", "optimise", "pareto_front"]

#: Most generations (``maxiter``): a generation is one batch of ``popsize * n_parameters``
#: designs; 1000 of them is already two orders above what a 2-4 parameter problem needs.
MAX_GENERATIONS = 1000
#: Largest population multiplier (``popsize``; the population is ``popsize`` times the
#: number of parameters): scipy's default is 15, and past 100 a generation is a sample study.
MAX_POPSIZE = 100
#: Most trust-constr iterations of the polish (each differentiates by finite steps: one
#: design per parameter and one more); 100 is past its usual convergence on a few parameters.
MAX_POLISH_ITERATIONS = 100
_KEYS = {"objective", "constraints", "min_margin", "maxiter", "popsize", "tol", "polish",
         "pareto"}
_WHERE = "study.optimise"


@dataclass(frozen=True)
class OptimiseSettings:
    """``[study.optimise]``.

    ``objective``: the metric column minimised. ``constraints``: the margin columns that
    must be >= ``min_margin`` (``None``: every ``margin_*`` column; ``min_margin`` 0 by
    default, e.g. 0.02 keeps every normalised margin 2 % clear of its limit, for the
    tolerances of a built platform). ``maxiter``: most generations after
    the initial population; ``popsize``: population = ``popsize * n_parameters``;
    ``tol``: scipy's relative convergence tolerance of the population's objectives;
    ``polish``: a local ``trust-constr`` step at the end; ``pareto``: a second metric
    column (e.g. ``platform_beam_mass_kg``) for the front of non-dominated feasible
    designs among all evaluated.
    """

    objective: str = "peak_Fx_out_N"
    constraints: tuple[str, ...] | None = None
    min_margin: float = 0.0
    maxiter: int = 30
    popsize: int = 10
    tol: float = 0.01
    polish: bool = False
    pareto: str | None = None


@dataclass(frozen=True)
class Optimisation:
    """What :func:`optimise` found.

    ``table``: every design evaluated, in the order first asked for, with a
    ``generation`` column (0: the initial population; ``maxiter + 1``: the polish).
    ``history``: one row per generation (``generation``, ``designs`` evaluated in it,
    ``designs_total``, ``best_<objective>`` so far among feasible designs (NaN before the
    first), ``feasible_fraction`` of the generation's designs). ``best``: parameter values
    of the optimum, ``None`` when no evaluated design is feasible (``closest`` then holds
    the least-violating design, reported as such). ``best_row``: the optimum's (or the
    closest design's) table row. ``base_row``: the base design's row (``None`` when outside
    the bounds). ``pareto``: the front (``None`` without ``pareto``).
    """

    settings: OptimiseSettings
    constraints: tuple[str, ...]
    table: pd.DataFrame
    history: pd.DataFrame
    best: Mapping[str, float] | None
    closest: Mapping[str, float] | None
    best_row: pd.Series
    base_row: pd.Series | None
    message: str
    generations: int
    pareto: pd.DataFrame | None = None

    @property
    def feasible(self) -> bool:
        """Whether a design meeting every constraint was found."""
        return self.best is not None


def optimise(settings: OptimiseSettings, parameters: Sequence[Parameter],
             evaluate: PointEvaluator, rng: np.random.Generator) -> Optimisation:
    """Minimise ``settings.objective`` over the parameters' bounds, margins >= min_margin.

    Every design goes through ``evaluate`` (a trial population per call); ``rng`` drives
    the initial Latin hypercube and the mutations, so the same generator state gives the
    same points.
    """
    columns = _constraint_columns(settings, evaluate, len(parameters))
    memo = Memo(evaluate, settings.objective, columns)
    lower = np.array([p.bounds[0] for p in parameters])
    upper = np.array([p.bounds[1] for p in parameters])
    base = np.array([p.nominal for p in parameters], dtype=float)
    in_bounds = bool(np.all((base >= lower) & (base <= upper)))

    def next_generation(intermediate_result: OptimizeResult) -> None:
        memo.generation = int(intermediate_result.nit) + 1

    result = differential_evolution(
        memo.objective, list(zip(lower, upper, strict=True)),
        constraints=NonlinearConstraint(memo.margins, settings.min_margin, np.inf),
        maxiter=settings.maxiter, popsize=settings.popsize, tol=settings.tol,
        polish=False, rng=rng, vectorized=True, updating="deferred",
        x0=base if in_bounds else None, callback=next_generation)
    x = np.asarray(result.x, dtype=float)
    if settings.polish:
        x = _polished(memo, x, lower, upper, settings)
    table = memo.table()
    row = _row(table, parameters, x)
    feasible = _feasible(row, columns, settings.min_margin)
    point = {p.key: float(v) for p, v in zip(parameters, x, strict=True)}
    return Optimisation(
        settings=settings, constraints=columns, table=table,
        history=history_table(table, settings.objective, columns, settings.min_margin),
        best=point if feasible else None, closest=None if feasible else point,
        best_row=row, base_row=_row(table, parameters, base) if in_bounds else None,
        message=str(result.message), generations=int(result.nit),
        pareto=None if settings.pareto is None else pareto_front(
            table, settings.objective, settings.pareto, columns, settings.min_margin))


def _constraint_columns(settings: OptimiseSettings, evaluate: PointEvaluator,
                        n: int) -> tuple[str, ...]:
    """The margin columns constrained, checked against the evaluator's columns."""
    check_metric(evaluate, n, settings.objective, f"{_WHERE}.objective")
    if settings.pareto is not None:
        check_metric(evaluate, n, settings.pareto, f"{_WHERE}.pareto")
    if settings.constraints is not None:
        for c in settings.constraints:
            check_metric(evaluate, n, c, f"{_WHERE}.constraints")
        return settings.constraints
    empty = evaluate(np.empty((0, n)))
    columns = tuple(str(c) for c in empty.columns if str(c).startswith("margin_"))
    if not columns:
        raise InputError(f"{_WHERE}: the study's table has no margin_<criterion> column "
                         "to constrain; add \"criteria\" to study.metrics")
    return columns


def _polished(memo: Memo, x: np.ndarray, lower: np.ndarray, upper: np.ndarray,
              settings: OptimiseSettings) -> np.ndarray:
    """scipy's trust-constr polish from ``x``; kept only if feasible and lower."""
    from scipy.optimize import Bounds, minimize

    memo.generation = settings.maxiter + 1
    start = float(memo.objective(x))
    with warnings.catch_warnings():
        # its quasi-Newton update warns on constraints linear in the parameters: harmless
        warnings.filterwarnings("ignore", message="delta_grad == 0.0", category=UserWarning)
        res = minimize(memo.objective, x, method="trust-constr",
                       bounds=Bounds(lower, upper, keep_feasible=True),
                       constraints=NonlinearConstraint(memo.margins, settings.min_margin,
                                                       np.inf),
                       options={"maxiter": MAX_POLISH_ITERATIONS})
    y = np.clip(np.asarray(res.x, dtype=float), lower, upper)
    ok = (bool(np.all(memo.margins(y) >= settings.min_margin))
          and float(memo.objective(y)) < start)
    return y if ok else x


def _row(table: pd.DataFrame, parameters: Sequence[Parameter], x: np.ndarray) -> pd.Series:
    """The first row of ``table`` at the point ``x``: bit for bit (scipy's optimum is a
    point it evaluated), else within round-off (the base design: scipy scales it to the
    unit cube and back, which may move it by an ulp)."""
    values = table[[p.key for p in parameters]].to_numpy(dtype=float)
    hit = np.all(values == x, axis=1)
    if not hit.any():
        hit = np.all(np.isclose(values, x, rtol=1e-12, atol=0.0), axis=1)
    return table[hit].iloc[0]


def _feasible(row: pd.Series, constraints: Sequence[str], floor: float) -> bool:
    return bool(feasible_mask(row.to_frame().T, constraints, floor)[0])


class OptimiseKind:
    """Differential evolution under the criteria; see the module docstring."""

    name = "optimise"
    parameter_keys = frozenset({"lower", "upper"})

    def named_columns(self, settings: OptimiseSettings) -> dict[str, str]:
        named = {f"{_WHERE}.objective": settings.objective}
        if settings.pareto is not None:
            named[f"{_WHERE}.pareto"] = settings.pareto
        for i, c in enumerate(settings.constraints or ()):
            named[f"{_WHERE}.constraints[{i}]"] = c
        return named

    def parse(self, section: Mapping[str, Any],
              parameters: Sequence[Parameter]) -> OptimiseSettings:
        table = dict(section)
        check_keys(table, _KEYS, f"{_WHERE}.")
        for p in parameters:
            if p.lower is None or p.upper is None or not p.lower < p.upper:
                raise InputError(f"study.parameters {p.key}: an optimisation needs lower < "
                                 f"upper, got lower = {p.lower!r}, upper = {p.upper!r}")
        d = OptimiseSettings()
        settings = OptimiseSettings(
            objective=read_metric(table, "objective", _WHERE, d.objective),
            constraints=_read_constraints(table),
            min_margin=read_number(table, "min_margin", _WHERE, d.min_margin, lo=0.0, hi=1.0,
                                   why="a normalised margin: 1 is 100 % clear of the limit"),
            maxiter=read_whole(table, "maxiter", _WHERE, d.maxiter, lo=0, hi=MAX_GENERATIONS,
                               why="MAX_GENERATIONS"),
            popsize=read_whole(table, "popsize", _WHERE, d.popsize, lo=5, hi=MAX_POPSIZE,
                               why="MAX_POPSIZE; fewer than 5 members per parameter "
                               "lose the population's diversity"),
            tol=read_number(table, "tol", _WHERE, d.tol, lo=0.0, hi=1.0),
            polish=read_flag(table, "polish", _WHERE, d.polish),
            pareto=(read_metric(table, "pareto", _WHERE, "") if "pareto" in table else None),
        )
        most = (settings.maxiter + 1) * max(5, settings.popsize * len(parameters))
        if most > MAX_STUDY_DESIGNS:
            raise InputError(f"{_WHERE}: (maxiter + 1) x popsize x {len(parameters)} "
                             f"parameters = {most} designs at most, more than "
                             f"MAX_STUDY_DESIGNS = {MAX_STUDY_DESIGNS}; lower maxiter or popsize")
        return settings

    def run(self, settings: OptimiseSettings, parameters: Sequence[Parameter],
            evaluate: PointEvaluator, rng: np.random.Generator) -> StudyOutcome:
        found = optimise(settings, parameters, evaluate, rng)
        return _outcome(self.name, found, parameters)


def _read_constraints(table: Mapping[str, Any]) -> tuple[str, ...] | None:
    v = table.get("constraints")
    if v is None:
        return None
    if (not isinstance(v, list) or not v
            or any(not isinstance(c, str) or not c.startswith("margin_") for c in v)):
        raise InputError(f"{_WHERE}.constraints must be a non-empty list of margin columns "
                         f"(\"margin_<criterion>\"), got {kind_of(v)}: {v!r}")
    if len(set(v)) != len(v):
        raise InputError(f"{_WHERE}.constraints must not repeat a column, got {v!r}")
    return tuple(v)


def _outcome(kind: str, found: Optimisation,
             parameters: Sequence[Parameter]) -> StudyOutcome:
    """The study report's view of an optimisation: numbers, tables, notes, best design."""
    import pandas as pd

    s, obj, row = found.settings, found.settings.objective, found.best_row
    numbers: dict[str, float] = {
        "generations": float(found.generations), "designs evaluated": float(len(found.table)),
        "feasible design found": float(found.feasible)}
    if found.base_row is not None:
        numbers[f"base design {obj}"] = float(found.base_row[obj])
    numbers[f"{'optimum' if found.feasible else 'closest design'} {obj}"] = float(row[obj])
    design = pd.DataFrame({
        "parameter": [p.key for p in parameters],
        "lower": [p.bounds[0] for p in parameters], "upper": [p.bounds[1] for p in parameters],
        "base": [p.nominal for p in parameters],
        "optimum" if found.feasible else "closest": [float(row[p.key]) for p in parameters]})
    margins = pd.DataFrame({
        "constraint": list(found.constraints),
        "margin": [float(row[c]) for c in found.constraints],
        "base_margin": [float(found.base_row[c]) if found.base_row is not None else np.nan
                        for c in found.constraints]})
    tables = {"history": found.history, "optimum": design, "margins": margins}
    if found.pareto is not None:
        tables["pareto"] = found.pareto[[POINT_COLUMN, *[p.key for p in parameters], obj,
                                         str(s.pareto)]]
    return StudyOutcome(
        kind=kind, table=found.table, numbers=numbers, tables=tables, best=found.best,
        best_label="optimum", notes=_notes(found), figure=kind,
        plot_settings={"objective": obj, "history": found.history, "optimum": design,
                       "feasible": found.feasible, "pareto": s.pareto,
                       "feasible_rows": feasible_mask(found.table, found.constraints,
                                                       s.min_margin)})


def _notes(found: Optimisation) -> tuple[str, ...]:
    s = found.settings
    notes = [f"scipy differential_evolution: minimise {s.objective} subject to "
             f"{', '.join(found.constraints)} >= {s.min_margin:g} (NaN: the criterion does "
             f"not apply); population {s.popsize} x parameters, {found.generations} "
             f"generations of at most {s.maxiter}: {found.message}"]
    if not found.feasible:
        notes.append("no evaluated design meets every constraint: there is no optimum; the "
                     "closest design (least summed violation) is reported, and no design "
                     "file is written")
    if found.base_row is None:
        notes.append("the base design lies outside the bounds: it is not in the initial "
                     "population")
    if s.polish:
        notes.append("polish: scipy trust-constr from the best design (generation "
                     f"{s.maxiter + 1} of the table), kept only if feasible and lower")
    return tuple(notes)


OPTIMISE = OptimiseKind()
