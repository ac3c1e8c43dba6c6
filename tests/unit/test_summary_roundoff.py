"""summary.md shows round-off of channels that are zero by symmetry as 0, with a note."""

from __future__ import annotations

import copy

import pytest

from wheeliso import AnalysisSettings, analyze_design, zhou_li_2012
from wheeliso.io.reports.summary import ROUNDOFF_NOTE, summary_dict, summary_markdown


@pytest.fixture(scope="module")
def summary():
    return summary_dict(analyze_design(zhou_li_2012(), AnalysisSettings(n_speeds=200)))


def _row(md: str, case: str) -> str:
    return next(ln for ln in md.splitlines() if ln.startswith(f"| {case} |"))


def test_roundoff_beside_the_row_scale_is_shown_as_zero_with_a_note(summary):
    s = copy.deepcopy(summary)
    row = s["peak_transmission_in_speed_range"]["static"]
    fx = row["Fx_out_N"]["amplitude"]
    row["Fz_out_N"] = {"amplitude": 1e-12 * fx, "at_speed_rpm": 3600.0}  # round-off
    md = summary_markdown(s)
    cells = _row(md, "static").split(" | ")
    assert cells[3] == "0\\*"  # Fz_out
    assert ROUNDOFF_NOTE in md


def test_a_small_but_real_value_is_printed(summary):
    s = copy.deepcopy(summary)
    row = s["peak_transmission_in_speed_range"]["static"]
    fx = row["Fx_out_N"]["amplitude"]
    row["Fz_out_N"] = {"amplitude": 1e-6 * fx, "at_speed_rpm": 3600.0}  # above 1e-9
    md = summary_markdown(s)
    assert _row(md, "static").split(" | ")[3] == f"{1e-6 * fx:.4g} @ 3600 rpm"
    assert ROUNDOFF_NOTE not in md  # the reduced model's zero channels are exact zeros


def test_harmonic_peak_roundoff_is_shown_as_zero(tmp_path):
    import tomllib

    from wheeliso.io.designfile.config import parse_design, template_text

    data = tomllib.loads(template_text() + "\n[[disturbance.harmonics]]\nharmonic = 2.0\n"
                         "radial_force_kg_m = 1e-6\n")
    design, _ = parse_design(data)
    s = summary_dict(analyze_design(design, AnalysisSettings(n_speeds=200)))
    (name, p), = s["harmonic_peaks_in_speed_range"].items()
    fx = p["outputs"]["Fx_out_N"]["bound_amplitude"]
    assert fx > 0
    p["outputs"]["Fz_out_N"].update(amplitude=1e-13 * fx, bound_amplitude=1e-13 * fx,
                                    harmonic=2.0, at_speed_rpm=3600.0)
    md = summary_markdown(s)
    table = md.split(f"harmonic table `{name}`", 1)[1]
    row = next(ln for ln in table.splitlines() if ln.startswith("| largest single"))
    assert row.split(" | ")[3] == "0\\*" and ROUNDOFF_NOTE in table
    cause = next(ln for ln in table.splitlines() if ln.startswith("| caused by"))
    assert cause.split(" | ")[3] == "-" and cause.split(" | ")[1] == "2"


def _paper_row(md: str, quantity: str) -> list[str]:
    return next(ln for ln in md.splitlines() if ln.startswith(f"| {quantity} |")).split(" | ")


def test_paper_difference_at_round_off_is_shown_as_zero_with_a_note(summary):
    """80 Hz against 80 + 1.42e-14 Hz (the two-body example's Table 2 row) is the same
    value: 1.8e-16 of it, below ROUNDOFF_RTOL = 1e-9; 19.3 rpm beside 4600 rpm is not."""
    from wheeliso.io.reports.summary import DIFFERENCE_ROUNDOFF_NOTE

    s = copy.deepcopy(summary)
    rows = s["reference"]["rows"]
    base = dict(rows[0], unit="Hz", note="")
    rows += [dict(base, quantity="same", paper=80.0, wheeliso=80.0 + 1.42e-14,
                  difference=1.42e-14),
             dict(base, quantity="real", paper=4600.0, wheeliso=4619.3, difference=19.3),
             dict(base, quantity="small but real", paper=80.0, wheeliso=80.0 + 1e-6,
                  difference=1e-6)]
    md = summary_markdown(s)
    assert _paper_row(md, "same")[3] == "0\\* Hz"
    assert _paper_row(md, "real")[3] == "+19.3 Hz"
    assert _paper_row(md, "small but real")[3] == "+1e-06 Hz"
    assert DIFFERENCE_ROUNDOFF_NOTE in md
    rows[:] = rows[-2:]
    assert DIFFERENCE_ROUNDOFF_NOTE not in summary_markdown(s)  # only where a 0* is shown


def test_the_default_designs_table_2_rows_show_round_off_as_zero(summary):
    """The default design's two-body rows (Table 2, on a rigid mount) equal the paper's
    80/120 Hz up to round-off (the bearing is fitted to them), which was printed as
    +1.42e-14 Hz; the computed value stays in summary.json."""
    md = summary_markdown(summary)
    for quantity, hz in (("Table 2 radial translation on a rigid mount (two-body wheel)", 80.0),
                         ("Table 2 rocking on a rigid mount (two-body wheel)", 120.0)):
        r = next(r for r in summary["reference"]["rows"] if r["quantity"] == quantity)
        assert abs(r["difference"]) < 1e-9 * hz  # round-off (exact 0 on some machines)
        assert _paper_row(md, quantity)[3] == ("0 Hz" if r["difference"] == 0.0
                                               else "0\\* Hz")
    # an exact zero is "0", not "+0" (the axial row is exact here)
    axial = "Table 2 axial translation on a rigid mount (two-body wheel)"
    r = next(r for r in summary["reference"]["rows"] if r["quantity"] == axial)
    if r["difference"] == 0.0:
        assert _paper_row(md, axial)[3] == "0 Hz"


def test_an_exact_zero_difference_is_zero_without_sign_or_star():
    from wheeliso.io.reports.reference_summary import PaperRowSummary

    def _difference(row):
        return PaperRowSummary("q", "Hz", row["paper"], row["wheeliso"], row["difference"],
                               "").difference_text()

    assert _difference({"difference": 0.0, "paper": 200.0, "wheeliso": 200.0}) == "0"
    assert _difference({"difference": 1.4e-14, "paper": 80.0, "wheeliso": 80.0}) == "0\\*"
    assert _difference({"difference": 0.25, "paper": 80.0, "wheeliso": 80.25}) == "+0.25"
