"""An optimisation study through the study runner: the optimum of a closed form, the
optimum design file, and resume from the results file.

Metrics from ``study_fakes.fake_evaluate``: ``peak = 1e6 t b`` with ``margin_thick =
1e3 (t - T_MIN)`` (t the strip thickness, b its width). Minimising the peak over
``t in [1, 2] mm``, ``b in [6, 14] mm`` with ``t >= T_MIN``: the peak grows with both, so
the optimum is the corner ``t = T_MIN = 1.4 mm``, ``b = 6 mm``, peak ``1e6 * 1.4e-3 *
6e-3 = 8.4``.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from study_fakes import COLUMNS, T_MIN, fake_evaluate

from wheeliso.io.designfile.config import load_design
from wheeliso.study.results_file import RESULTS_FILE
from wheeliso.study.run import run_study
from wheeliso.study.study_file import load_study

OPTIMISE = """kind = "optimise"
seed = 7
chunk_size = 4
[[study.parameters]]
key = "platform.strip_thickness_m"
lower = 1.0e-3
upper = 2.0e-3
[[study.parameters]]
key = "platform.strip_width_m"
lower = 0.006
upper = 0.014
[study.optimise]
objective = "peak"
maxiter = MAXITER
popsize = 6
tol = 0.0
"""


def _run(path: Path, out: Path, **kw):
    return run_study(load_study(path), out, evaluate=fake_evaluate, metric_columns=COLUMNS,
                     figures=False, **kw)


@pytest.mark.slow  # an optimisation of FE designs: runs with --full
def test_optimise_study_finds_the_corner_and_writes_its_design(study_file, tmp_path):
    run = _run(study_file(OPTIMISE.replace("MAXITER", "25")), tmp_path / "o")
    best = run.outcome.best
    assert best is not None
    # the closed-form corner (module docstring); DE gets within 0.5 % of each bound
    assert best["platform.strip_thickness_m"] == pytest.approx(T_MIN, rel=5e-3)
    assert best["platform.strip_thickness_m"] >= T_MIN  # feasible side
    assert best["platform.strip_width_m"] == pytest.approx(0.006, rel=5e-3)
    assert run.outcome.numbers["optimum peak"] == pytest.approx(8.4, rel=1e-2)
    saved = tmp_path / "o" / "optimum_design.toml"
    design, _ = load_design(saved)  # `wheeliso analyze` reads it as it is
    assert design.platform.platform.thickness == best["platform.strip_thickness_m"]
    assert design.platform.platform.width == best["platform.strip_width_m"]
    history = pd.read_csv(tmp_path / "o" / "study_history.csv")
    assert history["best_peak"].iloc[-1] == pytest.approx(run.outcome.numbers["optimum peak"])


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_interrupted_optimisation_resumes_to_the_same_history(study_file, tmp_path):
    path = study_file(OPTIMISE.replace("MAXITER", "6"))
    whole = _run(path, tmp_path / "whole")

    class Stop(Exception):
        pass

    def stop_after_five(n: int) -> None:
        if n == 5:
            raise Stop

    with pytest.raises(Stop):
        _run(path, tmp_path / "cut", on_chunk=stop_after_five)
    done = len((tmp_path / "cut" / RESULTS_FILE).read_text().splitlines()) - 1
    assert 0 < done < len(whole.outcome.table)
    again = _run(path, tmp_path / "cut")
    # the same seed asks for the same points: those of the cut run are served, not redone
    assert (again.served, again.evaluated) == (done, len(whole.outcome.table) - done)
    pd.testing.assert_frame_equal(again.outcome.table, whole.outcome.table, check_exact=True)
    for name in ("history", "optimum", "margins"):
        pd.testing.assert_frame_equal(again.outcome.tables[name], whole.outcome.tables[name],
                                      check_exact=True)
    assert again.outcome.best == whole.outcome.best
