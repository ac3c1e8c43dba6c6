"""What summary.md says of the response check names what the basis was compared with.

A size whose error against the full model's direct solves exceeds the tolerance can pass
only against the full model solved accurately (``analysis/basis_check.py``,
``ResponseCheck.accurate``); the sentence must not then claim the direct solves. The
numbers below are the shape of the 48-elements-per-segment case of
tests/fe/test_accurate_reference.py (1.7e-4 against the direct solves, 3.6e-5 against the
accurate ones, tolerance 1e-4)."""

from __future__ import annotations

from wheeliso.io.reports.platform_summary import ModalBasisRow, ResponseCheckRow


def _row(passed_accurately: bool) -> ModalBasisRow:
    rc = ResponseCheckRow(
        (8,), (1.7e-4 if passed_accurately else 4e-6,), (0.0, 3600.0, 6000.0), 9,
        (3.6e-5 if passed_accurately else None,), passed_accurately)
    return ModalBasisRow(8, 1e-4, (0.0, 3000.0, 6000.0), (8,), (1e-7,), 12, rc)


def test_a_pass_against_the_direct_solves_says_so():
    text = _row(False).words()
    assert "of the full model's direct solves at 3 speeds" in text
    assert "accurate" not in text
    assert "errors [4e-06] with [8] modes" in text


def test_a_pass_against_the_accurate_solves_names_them_and_both_errors():
    text = _row(True).words()
    assert "direct solves at 3 speeds" not in text
    assert "of the full model solved accurately" in text
    assert "errors against the direct solves [0.00017]" in text
    assert "against the accurate solves [3.6e-05]" in text
