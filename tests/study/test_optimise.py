"""The ``optimise`` study kind on closed-form problems through a fake point evaluator.

The fake evaluator stands in for the study runner's: it numbers points in the order first
asked for, serves a point it already holds from its store (the results file of a resumed
run) and evaluates the others with a closed-form objective and margins.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest

from wheeliso.errors import InputError
from wheeliso.study.optimise import (
    MAX_GENERATIONS,
    OPTIMISE,
    OptimiseSettings,
    optimise,
    pareto_front,
)
from wheeliso.study.seam import Parameter

Metrics = Callable[[float, float], dict[str, float]]

X, Y = "platform.a_m", "platform.b_m"
PARAMS = (Parameter(X, nominal=0.5, lower=0.0, upper=3.0),
          Parameter(Y, nominal=0.5, lower=0.0, upper=3.0))


def quadratic(x: float, y: float) -> dict[str, float]:
    """f = (x - 2)^2 + (y - 1)^2 with x + y <= 2 (margin 2 - x - y >= 0).

    The free minimum (2, 1) violates the constraint, so the optimum lies on x + y = 2:
    the projection of (2, 1) onto it, (2, 1) - (3 - 2)/2 (1, 1) = (1.5, 0.5), f = 0.5.
    """
    return {"objective_N": (x - 2.0) ** 2 + (y - 1.0) ** 2, "mass_kg": x + 2.0 * y,
            "margin_sum": 2.0 - x - y, "margin_na": np.nan}


class FakeEvaluator:
    """A PointEvaluator: one row per point, ``point`` index by first request; raises after
    ``stop_after`` batches with new points (an interrupted run)."""

    def __init__(self, metrics: Metrics = quadratic, store: dict[bytes, dict] | None = None,
                 stop_after: int | None = None, fail: Callable[[float, float], bool] | None = None
                 ) -> None:
        self.metrics, self.fail = metrics, fail
        self.store = {} if store is None else store
        self.stop_after = stop_after
        self.batches: list[int] = []  # new points evaluated per call
        self.calls = 0

    def columns(self) -> list[str]:
        return ["point", X, Y, *self.metrics(0.0, 0.0), "passes_all", "error"]

    def _row(self, index: int, x: float, y: float) -> dict:
        if self.fail is not None and self.fail(x, y):
            values = dict.fromkeys(self.metrics(0.0, 0.0), np.nan)
            return {"point": index, X: x, Y: y, **values, "passes_all": np.nan,
                    "error": "strips clash"}
        m = self.metrics(x, y)
        ok = all(not v < 0 for k, v in m.items() if k.startswith("margin_"))
        return {"point": index, X: x, Y: y, **m, "passes_all": float(ok), "error": ""}

    def __call__(self, points: np.ndarray) -> pd.DataFrame:
        self.calls += 1
        new = 0
        rows = []
        for p in points:
            key = p.tobytes()
            if key not in self.store:
                new += 1
                self.store[key] = self._row(len(self.store), float(p[0]), float(p[1]))
            rows.append(self.store[key])
        if new:
            if self.stop_after is not None and len(self.batches) >= self.stop_after:
                raise KeyboardInterrupt("interrupted")
            self.batches.append(new)
        return pd.DataFrame(rows, columns=self.columns())


def run(settings: OptimiseSettings, evaluator: FakeEvaluator, seed: int = 3):
    return optimise(settings, PARAMS, evaluator, np.random.default_rng(seed))


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_constrained_quadratic_reaches_the_analytic_optimum():
    found = run(OptimiseSettings(objective="objective_N", maxiter=80, popsize=15,
                                 tol=1e-8), FakeEvaluator())
    assert found.feasible
    # closed form (quadratic docstring): (1.5, 0.5), f = 0.5; DE alone stops when the
    # population's spread is below tol, a few 1e-3 from the optimum on this problem
    assert found.best[X] == pytest.approx(1.5, abs=5e-3)
    assert found.best[Y] == pytest.approx(0.5, abs=5e-3)
    assert found.best_row["objective_N"] == pytest.approx(0.5, abs=2e-3)
    assert found.best_row["margin_sum"] >= 0.0  # feasible: on the constraint's safe side
    assert found.constraints == ("margin_sum", "margin_na")  # every margin column


def test_polish_lands_on_the_optimum():
    found = run(OptimiseSettings(objective="objective_N", maxiter=20, popsize=10,
                                 polish=True), FakeEvaluator())
    # trust-constr from DE's best on a smooth problem: to its own tolerance (1e-8 in
    # the step), well inside 1e-4 of the closed-form (1.5, 0.5)
    assert found.best[X] == pytest.approx(1.5, abs=1e-4)
    assert found.best[Y] == pytest.approx(0.5, abs=1e-4)
    assert found.table["generation"].max() == 21  # the polish's designs are tagged maxiter+1


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_the_unconstrained_problem_finds_the_free_minimum():
    # the same objective with only the n/a (NaN) margin: nothing constrains, so DE must go
    # to the free minimum (2, 1) -- catches a NaN margin read as a violation
    found = run(OptimiseSettings(objective="objective_N", constraints=("margin_na",),
                                 maxiter=80, popsize=15, tol=1e-8), FakeEvaluator())
    assert found.best[X] == pytest.approx(2.0, abs=5e-3)
    assert found.best[Y] == pytest.approx(1.0, abs=5e-3)


def test_each_generation_is_one_batch_and_the_base_design_comes_first():
    ev = FakeEvaluator()
    found = run(OptimiseSettings(objective="objective_N", maxiter=6, popsize=5), ev)
    n_pop = 5 * len(PARAMS)
    # scipy sizes its constraint from the best member (the base design: 1 point), then
    # the initial population (the base already known), then one batch per generation
    assert ev.batches[0] == 1
    assert ev.batches[1] == n_pop - 1
    assert all(b <= n_pop for b in ev.batches[2:])
    assert len(ev.batches) == found.generations + 2
    first = found.table.iloc[0]
    assert (first[X], first[Y]) == (0.5, 0.5)  # the nominals
    assert found.base_row["objective_N"] == pytest.approx(1.5 ** 2 + 0.5 ** 2)
    h = found.history
    assert list(h["generation"]) == list(range(found.generations + 1))
    assert h["designs"].sum() == len(found.table)
    best = h["best_objective_N"].to_numpy()
    assert np.all(np.diff(best) <= 0)  # the best feasible so far never rises
    assert best[-1] == found.best_row["objective_N"]


def test_same_seed_same_table_other_seed_other_points():
    s = OptimiseSettings(objective="objective_N", maxiter=5, popsize=5)
    a, b = run(s, FakeEvaluator(), seed=11), run(s, FakeEvaluator(), seed=11)
    pd.testing.assert_frame_equal(a.table, b.table)
    pd.testing.assert_frame_equal(a.history, b.history)
    c = run(s, FakeEvaluator(), seed=12)
    assert not np.array_equal(a.table[X].to_numpy()[1:6], c.table[X].to_numpy()[1:6])


def test_resumed_run_gives_the_identical_history():
    s = OptimiseSettings(objective="objective_N", maxiter=8, popsize=5)
    whole = run(s, FakeEvaluator())
    store: dict[bytes, dict] = {}
    with pytest.raises(KeyboardInterrupt):
        run(s, FakeEvaluator(store=store, stop_after=4))
    done = len(store)
    again = FakeEvaluator(store=store)
    resumed = run(s, again)
    pd.testing.assert_frame_equal(resumed.table, whole.table)
    pd.testing.assert_frame_equal(resumed.history, whole.history)
    assert resumed.best == whole.best
    # the designs of the interrupted run are served, not evaluated again
    assert sum(again.batches) == len(whole.table) - done


def test_no_feasible_design_is_reported_as_such():
    def impossible(x: float, y: float) -> dict[str, float]:
        return {"objective_N": x + y, "margin_sum": -1.0 - x}  # < 0 everywhere

    found = run(OptimiseSettings(objective="objective_N", maxiter=10, popsize=5),
                FakeEvaluator(metrics=impossible))
    assert not found.feasible and found.best is None
    # the closest design: least violation 1 + x, at x = 0 (DE gets near it)
    assert found.closest[X] == pytest.approx(0.0, abs=0.05)
    assert np.isnan(found.history["best_objective_N"]).all()
    outcome = OPTIMISE.run(OptimiseSettings(objective="objective_N", maxiter=3, popsize=5),
                           PARAMS, FakeEvaluator(metrics=impossible),
                           np.random.default_rng(1))
    assert outcome.best is None
    assert outcome.numbers["feasible design found"] == 0.0
    assert any("no evaluated design meets every constraint" in n for n in outcome.notes)


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_designs_that_fail_are_never_the_optimum():
    # every design with x > 1.4 cannot be evaluated: the optimum moves to the feasible,
    # evaluable part of x + y <= 2, i.e. the closest point of x <= 1.4 to (2, 1) on
    # x + y <= 2: x = 1.4, y = 0.6 (f = 0.36 + 0.16 = 0.52)
    found = run(OptimiseSettings(objective="objective_N", maxiter=80, popsize=15,
                                 tol=1e-8), FakeEvaluator(fail=lambda x, y: x > 1.4))
    assert found.best[X] <= 1.4
    assert found.best_row["error"] == ""
    assert found.best_row["objective_N"] == pytest.approx(0.52, abs=5e-3)


def test_pareto_front_keeps_the_non_dominated_feasible_designs():
    table = pd.DataFrame({
        "point": range(6), "f": [1.0, 2.0, 3.0, 4.0, 2.0, 0.0],
        "g": [5.0, 3.0, 4.0, 1.0, 3.0, 0.0],
        "margin_a": [0.1, 0.2, 0.3, 0.0, 0.5, -0.1],  # point 5 beats all but is infeasible
        "error": [""] * 6})
    front = pareto_front(table, "f", "g", ("margin_a",))
    # by hand: (3, 4) is dominated by (2, 3); point 4 repeats point 1 (first kept)
    assert list(front["point"]) == [0, 1, 3]


def test_outcome_carries_the_optimum_its_margins_and_the_history():
    outcome = OPTIMISE.run(OptimiseSettings(objective="objective_N", maxiter=40,
                                            popsize=10, pareto="mass_kg"),
                           PARAMS, FakeEvaluator(), np.random.default_rng(5))
    assert outcome.best_label == "optimum" and outcome.figure == "optimise"
    assert set(outcome.best) == {X, Y}
    opt = outcome.tables["optimum"].set_index("parameter")
    assert opt.loc[X, "optimum"] == outcome.best[X]
    assert opt.loc[X, "base"] == 0.5
    margins = outcome.tables["margins"].set_index("constraint")
    assert margins.loc["margin_sum", "margin"] == pytest.approx(
        2.0 - outcome.best[X] - outcome.best[Y])
    assert margins.loc["margin_sum", "base_margin"] == pytest.approx(1.0)  # 2 - 0.5 - 0.5
    assert outcome.numbers["base design objective_N"] == pytest.approx(2.5)
    assert outcome.numbers["optimum objective_N"] < 2.5
    assert len(outcome.tables["pareto"]) >= 2


def test_parse_reads_the_settings_and_refuses_bad_ones():
    s = OPTIMISE.parse({"objective": "objective_N", "maxiter": 12, "popsize": 6,
                        "constraints": ["margin_sum"], "polish": True,
                        "pareto": "mass_kg"}, PARAMS)
    assert s == OptimiseSettings(objective="objective_N", constraints=("margin_sum",),
                                 maxiter=12, popsize=6, polish=True, pareto="mass_kg")
    assert OPTIMISE.parse({}, PARAMS) == OptimiseSettings()
    with pytest.raises(InputError, match=r"study\.optimise\.maxiters"):
        OPTIMISE.parse({"maxiters": 3}, PARAMS)
    with pytest.raises(InputError, match="MAX_GENERATIONS"):
        OPTIMISE.parse({"maxiter": MAX_GENERATIONS + 1}, PARAMS)
    with pytest.raises(InputError, match=r"study\.optimise\.popsize.*got 4"):
        OPTIMISE.parse({"popsize": 4}, PARAMS)
    with pytest.raises(InputError, match=r"study\.optimise\.constraints"):
        OPTIMISE.parse({"constraints": ["first_six_below_limit"]}, PARAMS)
    with pytest.raises(InputError, match="platform.a_m: an optimisation needs lower < upper"):
        OPTIMISE.parse({}, (Parameter(X, nominal=0.5),))
    # (1000 + 1) x 100 x 20 parameters = 2 002 000 designs > MAX_STUDY_DESIGNS (1e6)
    many = tuple(Parameter(f"platform.p{i}_m", nominal=1.0, lower=0.0, upper=2.0)
                 for i in range(20))
    with pytest.raises(InputError, match="2002000 designs at most.*MAX_STUDY_DESIGNS"):
        OPTIMISE.parse({"maxiter": 1000, "popsize": 100}, many)


def test_an_unknown_objective_is_refused_before_any_design():
    ev = FakeEvaluator()
    with pytest.raises(InputError, match="study.optimise.objective = 'peak_Fx_N'"):
        run(OptimiseSettings(objective="peak_Fx_N"), ev)
    assert ev.batches == []


@pytest.mark.parametrize("pareto", [None, "mass_kg"])
def test_figure_draws_the_history_and_the_optimum_within_its_bounds(pareto):
    from wheeliso.plot.study_optimise import plot_optimise

    outcome = OPTIMISE.run(OptimiseSettings(objective="objective_N", maxiter=6, popsize=5,
                                            pareto=pareto),
                           PARAMS, FakeEvaluator(), np.random.default_rng(5))
    fig = plot_optimise(outcome, PARAMS)
    axes = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in axes] == ["convergence", "optimum within the bounds",
                                               *(["trade-off"] if pareto else [])]
    history = outcome.tables["history"]
    line = next(ln for ln in axes[0].get_lines() if ln.get_label().startswith("best"))
    np.testing.assert_array_equal(line.get_ydata(), history["best_objective_N"])
    best = next(ln for ln in axes[1].get_lines() if ln.get_label() == "optimum")
    # positions within the bounds [0, 3]: (value - 0) / 3, first parameter on top
    np.testing.assert_allclose(best.get_xdata(), [outcome.best[X] / 3.0, outcome.best[Y] / 3.0])
    labels = {t.get_text(): t.get_position()[1] for t in axes[1].texts}
    # Parameter.label (the key's words, its metres in mm), first on top
    assert labels["a [mm]"] > labels["b [mm]"] > 0.0
    assert labels["0 .. 3000"] > 0.0  # the bounds 0 .. 3 m in mm, as the label says


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_min_margin_moves_the_optimum_inside_the_constraint():
    # margin 2 - x - y >= 0.2: the optimum is the projection of (2, 1) onto x + y = 1.8,
    # (2, 1) - (3 - 1.8)/2 (1, 1) = (1.4, 0.4), f = 0.36 + 0.36 = 0.72
    found = run(OptimiseSettings(objective="objective_N", min_margin=0.2, maxiter=200,
                                 popsize=15, tol=1e-8), FakeEvaluator())
    assert found.best[X] == pytest.approx(1.4, abs=5e-3)
    assert found.best[Y] == pytest.approx(0.4, abs=5e-3)
    assert found.best_row["margin_sum"] >= 0.2


def test_base_design_is_found_when_scipy_moves_it_by_an_ulp():
    # scipy maps x0 to the unit cube and back: for these bounds the nominal comes back
    # one ulp lower (found by trying random bounds), so the row is matched within 1e-12
    lo, nominal, hi = 0.011462627397470726, 1.9978722209646325, 2.5313530483320803
    params = (Parameter(X, nominal=nominal, lower=lo, upper=hi),
              Parameter(Y, nominal=0.5, lower=0.0, upper=3.0))
    found = optimise(OptimiseSettings(objective="objective_N", maxiter=1, popsize=5), params,
                     FakeEvaluator(), np.random.default_rng(1))
    first = found.table.iloc[0]
    assert first[X] != nominal and first[X] == pytest.approx(nominal, rel=1e-15)
    assert found.base_row["point"] == 0
