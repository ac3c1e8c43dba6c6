"""Design-file keys of the actuator limits, clipped run-up and placement; one small run.

The run uses the shipped intelligent example on a 2-element mesh with a 12-mode basis and
a 20 V limit (the steady demand peaks near 50 V, so the clipped run saturates).
"""

from __future__ import annotations

import csv
import json
import re
import tomllib
from pathlib import Path

import pytest
from example_keys import example_with

from wheeliso import InputError
from wheeliso.cli import main
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.reports.write import report_files
from wheeliso.units import rpm

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_intelligent.toml"


def _data() -> dict:
    return tomllib.loads(EXAMPLE.read_text())


def test_keys_parse_into_the_settings_in_si():
    data = _data()
    data["control"].update(voltage_limit_V=40.0, clipped_simulation=True,
                           clipped_speeds_rpm=[600.0, 760.0], clipped_duration_s=3.0,
                           placement=True)
    design, _ = parse_design(data)
    c = design.control
    assert c is not None
    assert c.actuator_limit == 40.0 and c.clipped_simulation and c.placement
    assert c.clipped_speeds == pytest.approx((rpm(600.0), rpm(760.0)))
    assert c.clipped_duration == 3.0
    assert c.anti_windup  # the default: a law's own states see the applied voltage
    data["control"]["anti_windup"] = False
    assert parse_design(data)[0].control.anti_windup is False
    names = report_files(design, ())
    assert {"actuator_voltage.csv", "clipped_run_up.csv", "placements.csv"} <= set(names)


def test_defaults_the_material_limit_and_no_extra_runs():
    design, _ = parse_design(_data())
    c = design.control
    assert c is not None
    assert c.actuator_limit == pytest.approx(125.0)  # 0.5 MV/m x 0.25 mm (materials.py)
    names = report_files(design, ())
    assert "actuator_voltage.csv" in names
    assert "clipped_run_up.csv" not in names and "placements.csv" not in names


@pytest.mark.parametrize(("key", "value", "message"), [
    ("voltage_limit_V", -5.0, r"control.voltage_limit_V"),
    ("voltage_limit_V", 1e6, r"control.voltage_limit_V.*10000"),
    ("clipped_duration_s", 1e4, r"control.clipped_duration_s.*60"),
    ("clipped_speeds_rpm", [700.0], r"control.clipped_speeds_rpm"),
    ("clipped_speeds_rpm", [700.0, 700.0], r"control.clipped_speeds_rpm.*two different"),
    ("clipped_simulation", "yes", r"control.clipped_simulation must be true or false"),
    ("placement", 1, r"control.placement must be true or false"),
    ("anti_windup", "on", r"control.anti_windup must be true or false, got .*on"),
])
def test_bad_values_name_the_key(key, value, message):
    data = _data()
    data["control"][key] = value
    with pytest.raises(InputError, match=message):
        parse_design(data)


def _small_example() -> str:
    text = example_with(EXAMPLE, {
        "elements_per_segment": "2", "n_modes": "12", "n_speeds": "60",
        "imbalance_duration_s": "2.0", "harmonic_duration_s": "2.0",
        "impulse_duration_s": "1.0", "gain_study_points": "4"})
    text = re.sub(r'^reference = .*$', "", text, flags=re.M)  # no paper studies: faster
    return text.replace("[control]\n", "[control]\nvoltage_limit_V = 20.0\n"
                        "clipped_simulation = true\nclipped_duration_s = 0.5\n"
                        "placement = true\n", 1)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("limits")
    cfg = tmp / "limits.toml"
    cfg.write_text(_small_example())
    out = tmp / "out"
    assert main(["analyze", str(cfg), "--out", str(out), "--quiet", "--speed", "681",
                 "--no-figures"]) == 0
    return out, json.loads((out / "summary.json").read_text())


@pytest.mark.slow  # a control run with limits and placement: runs with --full
def test_summary_reports_the_demand_the_margin_and_the_clipped_run(run):
    out, s = run
    lim = s["actuator_limits"]
    assert lim["voltage_limit_V"] == 20.0 and lim["limit_source"] == "control.voltage_limit_V"
    assert lim["peak_voltage_V"] > 20.0 and not lim["within_limit"]
    assert lim["margin"] == pytest.approx(20.0 / lim["peak_voltage_V"])
    c = lim["clipped_run_up"]
    assert c["speeds_rpm"] == pytest.approx([0.9 * 681.0, 1.1 * 681.0])
    assert c["saturated_fraction"] > 0 and "LSODA" in c["integrator"]
    assert c["peak_Fx_out_clipped_N"] > c["peak_Fx_out_linear_N"]
    # velocity feedback has no state of its own: anti-windup (the default) changes nothing
    assert c["anti_windup"] is True and c["law_has_windup_map"] is False
    md = (out / "summary.md").read_text()
    assert "observer sees" not in md
    assert "## Actuator limits" in md and "**above the limit**" in md
    assert "## Layer placement" in md


@pytest.mark.slow  # a control run with limits and placement: runs with --full
def test_placements_csv_ranks_the_papers_choice_among_the_best(run):
    out, s = run
    with (out / "placements.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 9 and rows[0]["rank"] == "1"
    paper = next(r for r in rows if r["placement"].startswith("paper"))
    assert int(paper["rank"]) <= 3 and paper["missed_modes"] == ""
    assert float(paper["min_damping_ratio"]) > 0.01
    assert any(r["missed_modes"] for r in rows)
    with (out / "clipped_run_up.csv").open() as fh:
        head = next(csv.reader(fh))
    assert head[:4] == ["time_s", "speed_rpm", "Fx_out_N_linear", "Fx_out_N_clipped"]
    with (out / "actuator_voltage.csv").open() as fh:
        head = next(csv.reader(fh))
    assert head[0] == "speed_rpm" and head[-1] == "limit_V"
