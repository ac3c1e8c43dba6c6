"""A run-up through the pipeline and the report: run_up.csv, the figure and the summary
carry the numbers of the RunUpResult the pipeline computed (nothing recomputed)."""

from __future__ import annotations

import csv
import json
from dataclasses import replace

import numpy as np
import pytest

from wheeliso import AnalysisSettings, analyze_design, zhou_li_2012
from wheeliso.analysis.run_up import RunUpSettings
from wheeliso.disturbance import SpeedProfile
from wheeliso.io.reports.run_up_files import RUN_UP_COLUMNS
from wheeliso.io.reports.summary import Summary
from wheeliso.io.reports.write import report_files, write_report
from wheeliso.pipeline import run_size
from wheeliso.units import rpm, to_rpm

SETTINGS = AnalysisSettings(n_speeds=31)


class _Count:
    def __init__(self) -> None:
        self.units = 0

    def stage(self, name: str) -> None:
        pass

    def advance(self, n: int) -> None:
        self.units += n


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    profile = SpeedProfile.ramp(rpm(500.0), rpm(800.0), 3.0)  # through 644 rpm, fast
    design = replace(zhou_li_2012(), run_up=RunUpSettings(profile), reference=None)
    count = _Count()
    analysis = analyze_design(design, SETTINGS, progress=count)
    folder = tmp_path_factory.mktemp("out")
    written, summary = write_report(analysis, folder)
    return analysis, folder, written, summary, count


def test_the_run_up_is_computed_on_the_combined_imbalance(report):
    analysis, *_, count = report
    ru = analysis.run_up
    assert ru is not None and ru.disturbances == ("combined",)
    assert [round(float(to_rpm(c.speed)), 1) for c in ru.critical] == [644.1]  # README
    assert count.units == run_size(analysis.design, SETTINGS) == 6 * SETTINGS.n_speeds


def test_run_up_csv_holds_the_record(report):
    analysis, folder, written, *_ = report
    assert written == report_files(analysis.design)
    assert {"run_up.csv", "run_up.png"} <= set(written)  # PNG only by default
    assert all((folder / n).stat().st_size > 0 for n in written)
    with (folder / "run_up.csv").open(encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == RUN_UP_COLUMNS
    data = np.array(rows[1:], dtype=float)
    ru = analysis.run_up
    assert data.shape == (ru.times.size, 8)
    np.testing.assert_allclose(data[:, 0], ru.times, rtol=1e-9)
    np.testing.assert_allclose(data[:, 1], to_rpm(ru.speeds), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(data[:, 2:], ru.outputs, rtol=1e-9, atol=1e-15)


def test_summary_reports_the_peaks_beside_the_steady_state(report):
    analysis, folder, _, summary, _ = report
    ru = analysis.run_up
    s = json.loads((folder / "summary.json").read_text(encoding="utf-8"))["run_up"]
    assert s == summary.to_json()["run_up"]
    assert Summary.load(folder / "summary.json") == summary  # read back: the same object
    row = s["peaks"]["F_radial_out_N"]
    peak, steady = ru.peak("F_radial_out"), ru.steady_peak("F_radial_out")
    assert row["run_peak"] == pytest.approx(peak.value, rel=1e-9)
    assert row["steady_peak"] == pytest.approx(steady.value, rel=1e-9)
    assert row["nearest_critical_speed_rpm"] == pytest.approx(644.1, abs=0.05)
    assert row["run_peak_minus_critical_rpm"] > 0  # a fast run-up peaks past the critical
    assert row["run_over_steady"] < 1
    assert s["samples"] == ru.times.size and s["profile"]["to_rpm"] == pytest.approx(800.0)
    md = (folder / "summary.md").read_text(encoding="utf-8")
    assert "## Run-up transient" in md and "| F_radial_out [N] |" in md
