"""`wheeliso analyze` on examples/zhou_li_2012_control_laws.toml: the laws compared.

Expected numbers and their sources:
* every law stable over the speed range: the issue's requirement on the shipped example;
* the velocity row against today's active-control numbers: the study's own steady
  Fx_out at the critical speed (full FE model) and its Table 4 damping ratios; the
  comparison runs on the Ritz basis, which agrees with the full model to < 1e-5 in Fx_out
  and < 1e-6 in the eigenvalues (docs/control.md, "Why a Ritz basis"): 1e-4 relative;
* the collocated velocity loop is positive real: infinite gain margin, phase margin
  above 90 deg, disk margin alpha = 2 (Seiler et al. 2020, |S - 1/2| <= 1/2).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from example_keys import example_with

from wheeliso.cli import main
from wheeliso.control.study.compare import CSV_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_control_laws.toml"

pytestmark = pytest.mark.slow  # minutes of solves: runs with --full


def _fast_example() -> str:
    # the shipped example on a coarser mesh (the control numbers are mesh-independent to
    # < 1e-5, docs/control.md), fewer speeds and shorter records, so the test stays quick
    return example_with(EXAMPLE, {
        "imbalance_duration_s": "2.0", "harmonic_duration_s": "2.0",
        "impulse_duration_s": "1.0", "gain_study_points": "3", "n_speeds": "41",
        "elements_per_segment": "2"})


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("laws")
    cfg = tmp / "laws.toml"
    cfg.write_text(_fast_example())
    out = tmp / "out"
    assert main(["analyze", str(cfg), "--out", str(out), "--quiet"]) == 0
    rows = list(csv.DictReader((out / "control_laws.csv").open()))
    return out, json.loads((out / "summary.json").read_text()), rows


def test_control_laws_csv_has_the_columns_and_every_law_is_stable(run):
    out, _, rows = run
    with (out / "control_laws.csv").open() as fh:
        assert next(csv.reader(fh)) == list(CSV_COLUMNS)
    assert [r["law"] for r in rows] == ["velocity", "ppf", "lqg", "h2"]
    assert all(r["stable_over_speed_range"] == "True" for r in rows)
    for r in rows:
        assert 0 < float(r["min_damping_ratio"]) < 1
        assert float(r["Fx_out_at_critical_N"]) <= float(r["peak_Fx_out_N"]) * (1 + 1e-12)
    names = {p.name for p in out.iterdir()}
    for stem in ("control_laws_force", "control_laws_campbell"):
        assert {f"{stem}.png", f"{stem}.csv"} <= names


def test_velocity_row_agrees_with_the_active_control_study(run):
    _, s, rows = run
    vel = next(r for r in rows if r["law"] == "velocity")
    study = s["active_control"]["steady_amplitudes"]["static_imbalance"]["with_control"]
    assert float(vel["Fx_out_at_critical_N"]) == pytest.approx(study["Fx_out_N"], rel=1e-4)
    # positive-real loop: no gain crossover of -180 deg, phase margin > 90 deg
    assert vel["gain_margin_dB"] == "inf" and float(vel["phase_margin_deg"]) > 90
    law = next(x for x in s["control_laws"]["laws"] if x["law"] == "velocity")
    assert law["disk_margin"]["design_speed"]["alpha"] == pytest.approx(2.0, rel=1e-4)


def test_progress_ends_at_run_size_with_the_laws_compared(tmp_path):
    """The laws compared report n_speeds units each (and one block for the open-loop and
    passive curves): the count ends exactly at run_size, the stages name each law."""
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline import analyze_design, run_size

    cfg = tmp_path / "laws.toml"
    cfg.write_text(_fast_example())
    design, settings = load_design(cfg)
    units, stages = [], []

    class Count:
        def stage(self, name: str) -> None:
            stages.append(name)

        def advance(self, n: int) -> None:
            units.append(n)

    analyze_design(design, settings, progress=Count())
    assert sum(units) == run_size(design, settings) and min(units) > 0
    assert [s for s in stages if s.startswith("control law ")] == [
        f"control law {law}: designed, 41 speeds" for law in ("velocity", "ppf", "lqg", "h2")]
