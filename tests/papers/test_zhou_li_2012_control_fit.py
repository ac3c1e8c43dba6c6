"""Section 4.3 like for like: the paper's detuning, the Table 4 fit, the generated table."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from wheeliso.io.designfile.config import load_design
from wheeliso.papers.zhou_li_2012 import control_comparison, printed
from wheeliso.papers.zhou_li_2012.comparison import design_differences, differences_note
from wheeliso.papers.zhou_li_2012.control_fit import (
    ASSUMED_RF_OHM,
    FITTED_GAIN,
    FITTED_RF_OHM,
    PAPER_DETUNING_HZ,
    control_studies,
    damping_after,
    fit_table4,
    fitted_product,
    fitted_settings,
    is_fitted_preset,
)
from wheeliso.papers.zhou_li_2012.designs import paper_wheel
from wheeliso.papers.zhou_li_2012.tables import (
    BEGIN,
    END,
    table4_markdown,
    table4_study,
)

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs" / "control.md"


@pytest.fixture(scope="module")
def result():
    return table4_study()  # the settings the docs table states


@pytest.fixture(scope="module")
def fit(result):
    return fit_table4(result)


def test_the_paper_detuning_comes_from_its_printed_numbers():
    # Table 4 caption 681 rpm = 11.35 Hz; Table 4 Im(w2)/2pi = 11.26559 Hz
    assert PAPER_DETUNING_HZ == pytest.approx(681.0 / 60.0 - 11.26559, abs=1e-12)
    # about 2.6 half-bandwidths of the paper's own z = 0.00284
    assert PAPER_DETUNING_HZ / (0.00284 * 11.26559) == pytest.approx(2.64, abs=0.01)


def test_the_ritz_basis_damping_equals_the_full_models(result):
    # the fit runs on the Ritz basis; Table 4 (result.damping) on the full model
    z = damping_after(result, result.law.gain)
    for row in result.damping:
        assert z[row.label] == pytest.approx(row.damping_after, rel=1e-4)


def test_the_fit_is_a_least_squares_minimum_and_the_stored_preset_is_it(result, fit):
    assert fit.labels == ("w1", "w2", "w3", "w4", "w5")  # w6 is uncontrollable
    assert fit.paper == tuple(printed.TABLE4[k][4] for k in fit.labels)

    def rss(gain):
        z = damping_after(result, gain)
        return sum((z[k] - q) ** 2 for k, q in zip(fit.labels, fit.paper, strict=True))

    best = rss(fit.gain)
    assert best == pytest.approx(sum(r**2 for r in fit.residuals), rel=1e-9)
    for factor in (0.98, 1.02):  # a minimum: 2 % either way is worse
        assert rss(fit.gain * factor) > best
    # the product of the fit: P = Gc Rf d31^2 with the study's Rf and d31
    s = result.settings
    assert fit.product == pytest.approx(fit.gain * s.Rf * s.piezo_material.d31**2, rel=1e-12)
    # stored preset = the fit, well inside the fit's own uncertainty (relative_std ~ 2.6 %)
    assert fit.relative_std < 0.1
    assert FITTED_RF_OHM == pytest.approx(fit.rf_at_default_gain, rel=0.05 * fit.relative_std)
    assert fitted_settings().Rf == FITTED_RF_OHM
    assert fitted_settings().detuning_hz == PAPER_DETUNING_HZ


def test_the_fitted_preset_reproduces_the_fitted_damping(result, fit):
    # one product: Gc = 200 with the fitted Rf gives the fitted gain at the study's Rf
    equivalent = 200.0 * FITTED_RF_OHM / result.settings.Rf
    assert equivalent == pytest.approx(fit.gain, rel=1e-3)


def test_the_docs_table_4_is_what_the_code_produces(result, fit):
    text = DOCS.read_text(encoding="utf-8")
    got = text.split(BEGIN)[1].split(END)[0].strip("\n")
    want = table4_markdown(result, fit).strip("\n")
    assert got == want, ("docs/control.md Table 4 is stale; regenerate it with "
                         "`PYTHONPATH=src python -m wheeliso.papers.zhou_li_2012.tables`")


def test_the_table_and_the_intelligent_example_run_the_fitted_preset(result):
    # the paper preset: Gc = 200 and the fitted Rf, with PZT-5A's d31 (ZHOU_LI_2012)
    s = result.settings
    assert (result.law.gain, s.Rf) == (FITTED_GAIN, FITTED_RF_OHM) and is_fitted_preset(s)
    assert fitted_product() == pytest.approx(200.0 * 1.265e5 * 171e-12**2, rel=1e-12)
    design, _ = load_design(ROOT / "examples" / "zhou_li_2012_intelligent.toml")
    c = design.control
    assert c is not None and (c.gain, c.Rf) == (FITTED_GAIN, FITTED_RF_OHM)
    assert c.piezo_material.d31 == s.piezo_material.d31 and is_fitted_preset(c)
    assert design_differences(design) == []  # the example is the paper preset
    # the assumed amplifier is a difference from the preset, named as a fit, not a paper value
    other = replace(design, control=replace(c, Rf=ASSUMED_RF_OHM))
    diff = design_differences(other)
    assert diff == [("control.Rf", 1e5, FITTED_RF_OHM)]
    assert "control.Rf = 100000 (the paper preset, a fit to Table 4: 126500)" in (
        differences_note(diff))
    assert not is_fitted_preset(other.control)


def test_the_assumed_rf_case_is_the_study_run_with_that_rf(result, paper_control_study):
    # one product: the assumed case (the preset study's law at Gc ASSUMED_RF / Rf, on its
    # Ritz basis) against an independent study run with Rf = 1e5 (tests/conftest.py, the
    # same mesh; its Table 4 on the full model): the basis agrees to < 1e-4 (test above)
    other = paper_control_study
    assert other.settings.Rf == ASSUMED_RF_OHM == 1e5 and other.law.gain == 200.0
    studies = control_studies(result, paper_wheel())
    assumed = studies.assumed
    assert assumed is not None and (assumed.Rf, assumed.gain) == (1e5, 200.0)
    for row in other.damping:
        assert assumed.damping_after[row.label] == pytest.approx(row.damping_after,
                                                                 rel=1e-4), row.label
    rows = {r.quantity: r for r in control_comparison(result, studies)}
    w1 = rows["Table 4 w1 damping ratio after control, assumed Rf = 1e+05 Ohm"]
    assert w1.paper == 0.09558 and w1.wheeliso == assumed.damping_after["w1"]
    preset = rows["Table 4 w1 damping ratio after control"]
    assert preset.note.startswith("the paper preset: fitted Gc Rf d31^2 = 7.4e-13")
    assert preset.wheeliso == next(r.damping_after for r in result.damping
                                   if r.label == "w1")
    # with Rf = 1e5 the study's own rows say they are not the preset
    plain = {r.quantity: r for r in control_comparison(other)}
    assert "not the fitted preset" in plain["Table 4 w1 damping ratio after control"].note
    assert not any("assumed Rf" in q for q in plain)  # no studies: no assumed rows


def test_the_comparison_holds_both_cases_and_the_fit(result):
    studies = control_studies(result, paper_wheel())
    rows = {r.quantity: r for r in control_comparison(result, studies)}
    resonant = rows["steady Fx_out uncontrolled, static imbalance, at exact resonance"]
    detuned = rows["steady Fx_out uncontrolled, static imbalance, detuned"]
    assert resonant.paper == detuned.paper == 5.5  # Fig. 11 / Fig. 16 at Gc = 0
    assert resonant.wheeliso == result.steady["static"].open_loop["Fx_out"]
    assert detuned.wheeliso == studies.detuned.steady.open_loop["Fx_out"]
    assert detuned.wheeliso < resonant.wheeliso
    fitted = rows["Table 4 w5 damping ratio after control, fitted Gc Rf d31^2"]
    assert fitted.paper == 0.12093
    assert fitted.wheeliso == studies.fit.fitted[4]
