"""The runner: designs from parameter values, error rows, the results file (exact
values, resume, refusal of another study), the study's files. Metrics come from
study_fakes.fake_evaluate (closed forms of the strip thickness and width)."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from study_fakes import COLUMNS, T_FAIL, T_MIN, fake_evaluate, metrics_of

from wheeliso.errors import InputError
from wheeliso.io.designfile.config import load_design
from wheeliso.study.design_points import apply_values, parse_point
from wheeliso.study.kinds import Parameter
from wheeliso.study.results_file import RESULTS_FILE, ResultsFile, holds_designs
from wheeliso.study.run import run_study
from wheeliso.study.study_file import load_study

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PLATFORM = EXAMPLES / "zhou_li_2012_platform.toml"

GRID = """kind = "grid"
chunk_size = 3
[[study.parameters]]
key = "platform.strip_thickness_m"
values = [0.0012, 0.0013, 0.0014, 0.0015, 0.0016, 0.0011]
[[study.parameters]]
key = "platform.strip_width_m"
values = [0.008, 0.010, 0.012]
[study.grid]
metric = "peak"
"""


def _run(path: Path, out: Path, **kw):
    return run_study(load_study(path), out, evaluate=fake_evaluate, metric_columns=COLUMNS,
                     figures=False, **kw)


def test_apply_values_sets_keys_and_list_items_in_a_copy():
    doc = tomllib.loads(PLATFORM.read_text("utf-8"))
    ps = [Parameter("platform.strip_thickness_m", 0.0015),
          Parameter("wheel.speed_range_rpm[0]", 3600.0), Parameter("platform.n_beams", 4)]
    new = apply_values(doc, ps, [0.0017, 3000.0, 6.0])
    assert new["platform"]["strip_thickness_m"] == 0.0017
    assert new["wheel"]["speed_range_rpm"] == [3000.0, 6000.0]
    assert new["platform"]["n_beams"] == 6 and isinstance(new["platform"]["n_beams"], int)
    assert doc["platform"]["strip_thickness_m"] == 0.0015  # the base is untouched
    assert doc["wheel"]["speed_range_rpm"] == [3600.0, 6000.0]
    with pytest.raises(InputError, match="platform.n_beams takes whole numbers"):
        apply_values(doc, ps, [0.0017, 3000.0, 4.5])


def test_a_point_is_the_design_file_with_the_values():
    doc = tomllib.loads(PLATFORM.read_text("utf-8"))
    ps = [Parameter("platform.strip_thickness_m", 0.0015),
          Parameter("wheel.static_imbalance_g_cm", 1.8)]
    design, _ = parse_point(doc, PLATFORM.parent, ps, [0.0017, 2.5])
    base, _ = load_design(PLATFORM)
    assert design.platform.platform.thickness == 0.0017
    assert design.wheel.static_imbalance == pytest.approx(2.5e-5, rel=1e-15)  # g cm -> kg m
    assert design.platform.platform.width == base.platform.platform.width


def test_grid_run_rows_errors_and_outputs(study_file, tmp_path):
    out = tmp_path / "out"
    run = _run(study_file(GRID), out)
    t = pd.read_parquet(out / "table.parquet")
    # 6 thicknesses x 3 widths
    assert len(t) == 18 and list(t.point) == list(range(18))
    for _, r in t.iterrows():
        th, b = r["platform.strip_thickness_m"], r["platform.strip_width_m"]
        if th == T_FAIL:  # the fake's failing evaluation
            assert r.error == "singular matrix" and math.isnan(r.peak)
        elif th > b:
            pytest.fail("no strip is thicker than wide here")
        else:
            assert r.error == "" and r.peak == metrics_of(th, b)["peak"]
    # the cheapest design with t >= T_MIN: t = 1.4 mm, b = 8 mm
    assert run.outcome.best == {"platform.strip_thickness_m": T_MIN,
                                "platform.strip_width_m": 0.008}
    best, _ = load_design(out / "best_design.toml")  # analyze reads it as it is
    assert (best.platform.platform.thickness, best.platform.platform.width) == (T_MIN, 0.008)
    csv = pd.read_csv(out / "table.csv", keep_default_na=False)
    assert list(csv.columns) == list(t.columns)
    np.testing.assert_array_equal(csv.point, t.point)
    md = (out / "study.md").read_text("utf-8")
    assert "| designs meeting every criterion | 9 |" in md  # t = 1.4, 1.5, 1.6 mm x 3


def test_a_design_that_fails_its_checks_is_an_error_row(study_file, tmp_path):
    body = GRID.replace("values = [0.008, 0.010, 0.012]", "values = [0.0012, 0.010]")
    t = _run(study_file(body), tmp_path / "out").outcome.table
    bad = t[(t["platform.strip_width_m"] == 0.0012) & (t["platform.strip_thickness_m"]
                                                        > 0.0012)]
    assert len(bad) == 4  # 1.3 .. 1.6 mm on a 1.2 mm wide strip
    assert bad.error.str.contains("must be <= platform.strip_width_m").all()
    assert bad.peak.isna().all()


def test_interrupted_study_resumes_to_the_uninterrupted_table(study_file, tmp_path):
    path = study_file(GRID)
    whole = _run(path, tmp_path / "whole").outcome.table

    class Stop(Exception):
        pass

    def stop_after_two(n: int) -> None:
        if n == 2:
            raise Stop

    with pytest.raises(Stop):
        _run(path, tmp_path / "cut", on_chunk=stop_after_two)
    lines = (tmp_path / "cut" / RESULTS_FILE).read_text().splitlines()
    assert len(lines) == 1 + 2 * 3  # header + two chunks of 3
    again = _run(path, tmp_path / "cut")
    assert (again.served, again.evaluated) == (6, 12)
    pd.testing.assert_frame_equal(again.outcome.table, whole, check_exact=True)
    third = _run(path, tmp_path / "cut")  # a finished study reruns from its file alone
    assert (third.served, third.evaluated) == (18, 0)


def test_a_cut_last_line_is_dropped_and_evaluated_again(study_file, tmp_path):
    path = study_file(GRID)
    whole = _run(path, tmp_path / "out").outcome.table
    f = tmp_path / "out" / RESULTS_FILE
    text = f.read_text()
    f.write_text(text[: len(text) - 25])  # a kill in the middle of the last row
    again = _run(path, tmp_path / "out")
    assert again.evaluated == 3 and again.served == 15  # its whole chunk runs again
    pd.testing.assert_frame_equal(again.outcome.table, whole, check_exact=True)


def test_another_study_file_in_the_same_folder_is_refused(study_file, tmp_path):
    _run(study_file(GRID), tmp_path / "out")
    with pytest.raises(InputError, match="holds the results of another study file"):
        _run(study_file(GRID.replace("chunk_size = 3", "chunk_size = 4")), tmp_path / "out")


def test_a_run_stopped_before_any_design_does_not_block_the_fixed_study(study_file,
                                                                          tmp_path):
    # A misspelt metric stops the run before its first chunk: the results file then holds
    # only its header. Fixing the study file (a new SHA-256) and running again must start
    # afresh, not be refused as "another study"; the CLI warns of kept designs only when
    # there are some.
    out = tmp_path / "out"
    with pytest.raises(InputError, match="is not a column of the study's table"):
        _run(study_file(GRID.replace('metric = "peak"', 'metric = "peek"')), out)
    assert not holds_designs(out / RESULTS_FILE)
    run = _run(study_file(GRID), out)
    assert run.evaluated == 18 and run.served == 0
    assert holds_designs(out / RESULTS_FILE)


def test_results_file_keeps_every_double_exactly(tmp_path):
    values = {"a": 0.1 + 0.2, "b": 1.0 / 3.0, "c": math.nan, "d": 5e-324, "e": -math.inf}
    point = (math.pi, 1e-300)
    f = ResultsFile(tmp_path / "r.jsonl", study_sha256="x", seed=3, columns=list(values))
    f.append([(point, values, "")])
    f.close()
    g = ResultsFile(tmp_path / "r.jsonl", study_sha256="x", seed=99, columns=list(values))
    got, err = g.rows[point]
    g.close()
    assert g.seed == 3 and err == ""  # the recorded seed wins
    for k, v in values.items():
        assert (math.isnan(got[k]) and math.isnan(v)) or got[k] == v


def test_drawn_seed_is_recorded_and_reused(study_file, tmp_path):
    body = ('kind = "sample"\nchunk_size = 4\n[[study.parameters]]\n'
            'key = "platform.strip_thickness_m"\nlower = 0.0012\nupper = 0.0016\n'
            '[study.sample]\nsamples = 8\nmetric = "peak"\n')
    path = study_file(body)
    first = _run(path, tmp_path / "out")
    header = json.loads((tmp_path / "out" / RESULTS_FILE).read_text().splitlines()[0])
    assert header["seed"] == first.seed
    again = _run(path, tmp_path / "out")
    assert again.seed == first.seed and again.evaluated == 0
    pd.testing.assert_frame_equal(again.outcome.table, first.outcome.table, check_exact=True)
    assert f"add `seed = {first.seed}`" in (tmp_path / "out" / "study.md").read_text()


def test_progress_logs_designs_done_and_rate(study_file, tmp_path, caplog):
    with caplog.at_level("INFO", logger="wheeliso.study"):
        _run(study_file(GRID), tmp_path / "out")
    last = [r.getMessage() for r in caplog.records if r.name == "wheeliso.study"
            and "designs evaluated" in r.getMessage()][-1]
    assert last.startswith("study: 18 designs evaluated, 0 from the results file, 0 pending")
    assert last.endswith("designs/s")


def test_fe_rows_equal_the_batch_evaluation_with_the_nominal_design(study_file, tmp_path):
    # the runner caches the nominal design's basis check per process; the rows must be
    # those of evaluate(designs, nominal=<the base design>), which runs the check itself
    from wheeliso.study.evaluate import evaluate

    body = ('kind = "grid"\nchunk_size = 1\nmetrics = ["frequencies", "peaks"]\n'
            '[[study.parameters]]\nkey = "platform.strip_thickness_m"\n'
            'values = [0.0014, 0.0016]\n[study.grid]\nmetric = "peak_Fx_out_N"\n')
    table = run_study(load_study(study_file(body)), tmp_path / "out",
                      figures=False).outcome.table
    base, settings = load_design(PLATFORM)
    doc = tomllib.loads(PLATFORM.read_text("utf-8"))
    p = [Parameter("platform.strip_thickness_m", 0.0015)]
    designs = [parse_point(doc, PLATFORM.parent, p, [t])[0] for t in (0.0014, 0.0016)]
    rows = evaluate(designs, ["frequencies", "peaks", "criteria"], settings=settings,
                    nominal=base)
    for i, r in enumerate(rows):
        for c, v in r.values.items():
            assert table[c].iloc[i] == v or (math.isnan(v) and math.isnan(table[c].iloc[i]))


def test_progress_gets_one_unit_per_design_and_the_stages(study_file, tmp_path, caplog):
    """run_study(progress=): the 6 x 3 grid is 18 designs, evaluated in chunks of 3; a
    second run reads them all from the results file: 18 units again, none evaluated."""
    calls: list[int] = []
    with caplog.at_level("INFO", logger="wheeliso.study"):
        run = _run(study_file(GRID), tmp_path / "out", progress=calls.append)
    assert calls == [3] * 6 and run.evaluated == 18
    logged = [r.getMessage() for r in caplog.records if r.name == "wheeliso.study"]
    assert "study: grid, 2 parameters ..." in logged
    again: list[int] = []
    rerun = _run(study_file(GRID), tmp_path / "out", progress=again.append, force=True)
    assert sum(again) == rerun.served + rerun.evaluated == 18


@pytest.mark.parametrize(("design_stem", "study_name", "name"), [
    # a stem a spreadsheet reads as a formula: the label without it
    ("=calc", "study.toml", "the best design of study study.toml"),
    # an escape sequence in the study's file name: shown as ascii() spells it
    ("platform", "study\x1b[31m.toml", "platform: best design of study 'study\\x1b[31m.toml'"),
])
def test_the_best_design_reads_back_whatever_its_files_are_named(tmp_path, design_stem,
                                                                  study_name, name):
    """The written design is named after its base design and the study's file; where
    those names would not make a label (values.check_label), it gets a plain one and still
    loads (before: the loader refused the file the study wrote)."""
    text = PLATFORM.read_text("utf-8")
    lines = [ln for ln in text.splitlines() if not ln.startswith("name")]
    design = tmp_path / f"{design_stem}.toml"
    design.write_text("\n".join(lines) + "\n", encoding="utf-8")
    study = tmp_path / study_name
    study.write_text(f'[study]\ndesign = "{design}"\n{GRID}', encoding="utf-8")
    out = tmp_path / "out"
    _run(study, out)
    best, _ = load_design(out / "best_design.toml")
    assert best.name == name
