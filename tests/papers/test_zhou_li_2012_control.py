"""Section 4.3 lives in the paper package: the general control report prints no paper
number, the paper comparison holds Table 4, 650 / 681 rpm and rank 10 of 12."""

from __future__ import annotations

import re

import pytest

from wheeliso.io.reports.control_summary import ControlSummary
from wheeliso.papers.zhou_li_2012 import control_comparison
from wheeliso.units import to_rpm


@pytest.fixture(scope="module")
def result(paper_control_study):
    # the study of tests/control/test_study.py (short records, a coarse mesh), run once for
    # both files (tests/conftest.py); what is checked here depends on neither
    return paper_control_study


def test_the_control_report_holds_only_the_designs_numbers(result):
    summary = ControlSummary.of(result)
    assert "paper" not in summary.to_json()
    md = "\n".join(summary.markdown())
    assert "paper" not in md.lower()
    # the paper's 681 rpm, 650 rpm and Table 4's printed damping ratios appear nowhere
    for printed in ("681 rpm", "650 / 681", "0.09558", "0.00223", "rank 10 of 12 ("):
        assert printed not in md, printed
    assert re.search(r"rank \d+ of \d+", md)  # our own rank is reported


def test_the_paper_comparison_holds_section_4_3(result):
    rows = {r.quantity: r for r in control_comparison(result)}
    # digest section 9, Table 4 (w1: z before 0.00223, after 0.09558; w6 after 0.00316)
    assert rows["Table 4 w1 damping ratio before control"].paper == 0.00223
    assert rows["Table 4 w1 damping ratio after control"].paper == 0.09558
    assert rows["Table 4 w6 damping ratio after control"].paper == 0.00316
    w1 = next(r for r in result.damping if r.label == "w1")
    assert rows["Table 4 w1 damping ratio before control"].wheeliso == w1.damping_before
    # section 4.3: 650 rpm without, 681 rpm with the layers; rank 10 of 12 (Eqs. 30-33)
    assert rows["critical speed with piezo layers"].paper == 681.0
    assert rows["critical speed with piezo layers"].wheeliso == pytest.approx(
        float(to_rpm(result.critical_piezo.speed)))
    assert rows["critical speed without piezo layers (FE model)"].paper == 650.0
    rank = rows["controllability rank of the first six modes (of 12)"]
    assert rank.paper == 10 and rank.wheeliso == result.controllability.rank
    # Fig. 11: below one third
    assert rows["steady Fx_out controlled / uncontrolled, static imbalance"].paper == (
        pytest.approx(1 / 3))
