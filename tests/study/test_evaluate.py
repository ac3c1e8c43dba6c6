"""Batch evaluation (wheeliso.study.evaluate): columns, agreement with the full pipeline
(an independent path: analyze_design sweeps the tracked Campbell diagram), error rows,
batching invariance and the sign of the criterion margins."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from wheeliso.design.criteria import check_criteria
from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.io.reports.summary import peak_table
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.papers.zhou_li_2012 import zhou_li_2012, zhou_li_2012_platform
from wheeliso.pipeline import DesignAnalysis, analyze_design
from wheeliso.spec import CriteriaSettings, Design
from wheeliso.study.evaluate import (
    DEFAULT_METRICS,
    METRICS,
    Evaluation,
    evaluate,
    metric_columns,
)
from wheeliso.study.fe_basis import nominal_basis
from wheeliso.study.metrics import CRITERIA, N_FREQUENCIES
from wheeliso.units import rpm, to_rpm

#: Fewer speeds than the default 1201 keep the tests quick; both paths use the same grid.
ROOT = Path(__file__).resolve().parents[2]
SETTINGS = AnalysisSettings(n_speeds=241)


@pytest.fixture(scope="module")
def reduced() -> tuple[Design, DesignAnalysis, Evaluation]:
    d = replace(zhou_li_2012(), reference=None)
    return d, analyze_design(d, SETTINGS), evaluate([d], settings=SETTINGS)[0]


@pytest.fixture(scope="module")
def platform() -> tuple[Design, DesignAnalysis, Evaluation]:
    d = replace(zhou_li_2012_platform(), reference=None)
    return d, analyze_design(d, SETTINGS), evaluate([d], settings=SETTINGS)[0]


def test_columns_carry_units_and_keep_their_order() -> None:
    cols = metric_columns(DEFAULT_METRICS)
    assert cols[:2] == ("critical_speed_rpm", "f1_Hz")
    assert len(cols) == len(set(cols))
    assert metric_columns(["mass", "critical_speed"]) == metric_columns(
        ["critical_speed", "mass"])  # table order, not the caller's
    assert "peak_Fx_out_N" in cols and "peak_Mz_out_N_m" in cols
    assert {f"margin_{k}" for k, _ in CRITERIA} <= set(cols) and "passes_all" in cols
    units = ("_rpm", "_Hz", "_N", "_N_m", "_kg", "_urad")
    counts = {"passes_all", "basis_modes", "basis_rel_error"}  # no unit: 1/0, a count, a ratio
    for c in cols:
        assert (c.startswith(("margin_", "passes_")) or c in counts or c.endswith(units)), c
    # one pass flag per model a verdict can count (platform model x wheel model)
    assert [c for c in cols if c.startswith("passes_")] == [
        "passes_all", "passes_fe_platform_rigid_wheel", "passes_fe_platform_wheel_own_modes",
        "passes_reduced_model_rigid_wheel", "passes_reduced_model_wheel_own_modes"]


def test_unknown_metric_is_refused_by_name() -> None:
    with pytest.raises(Exception, match="study.metrics: unknown metric 'peak'"):
        evaluate([zhou_li_2012()], ["peak"])


def test_criteria_table_lists_every_criterion(reduced) -> None:
    _, a, _ = reduced
    assert tuple(c.key for c in a.criteria) == tuple(k for k, _ in CRITERIA)
    assert tuple(c.unit for c in a.criteria) == tuple(u for _, u in CRITERIA)


def _expected(a: DesignAnalysis) -> dict[str, float]:
    """The row's values read from the pipeline's full analysis."""
    d = a.design
    out: dict[str, float] = {}
    crit = [abs(float(to_rpm(c.speed))) for c in a.critical if c.excited_by_imbalance]
    out["critical_speed_rpm"] = min(crit)
    f = np.sort(a.at_rest.frequencies_hz)
    for i in range(N_FREQUENCIES):
        out[f"f{i + 1}_Hz"] = f[i] if i < f.size else math.nan
    for key, v in peak_table(a, in_range=True)["combined"].items():
        out[f"peak_{key}"] = v.amplitude
    top = float(to_rpm(d.wheel.abs_speed_range[1]))
    for c, (_, unit) in zip(a.criteria, CRITERIA, strict=True):
        scale = top if isinstance(c.threshold, tuple) else c.threshold
        out[f"margin_{c.key}"] = math.nan if c.margin is None else c.margin / scale
        out[f"{c.key}_{unit}"] = math.nan if c.value is None else c.value
    out["passes_all"] = float(a.verdict.passes)  # every model: the FE's reduced model too
    for m in a.verdict.models:
        out[f"passes_{m.platform_model}_{m.wheel_model}"] = float(
            all(c.verdict != "fail" for c in m.criteria))
    return out


def _compare(row: Evaluation, expected: dict[str, float], rtol: float) -> None:
    assert row.error is None
    for key, v in expected.items():
        got = row.values[key]
        if math.isnan(v):
            assert math.isnan(got), key
        else:
            assert got == pytest.approx(v, rel=rtol, abs=1e-12 * max(1.0, abs(v))), key


def test_reduced_design_matches_analyze_design(reduced) -> None:
    # critical speeds: both refine to XTOL = 1e-6 rad/s of ~67 rad/s (1.5e-8 relative);
    # the peak sits on the same grid (sweep + the excited critical speed)
    _, a, row = reduced
    _compare(row, _expected(a), rtol=1e-7)
    assert row.values["peak_Fz_out_N"] == 0.0  # no axial load from imbalance
    assert math.isnan(row.values["f7_Hz"])  # the 6-DOF model has six modes
    assert math.isnan(row.values["margin_seventh_above_max_speed"])
    assert math.isnan(row.values["platform_beam_mass_kg"])
    assert row.values["wheel_mass_kg"] == 6.0  # Table 1: m = 6 kg


def test_platform_design_matches_analyze_design(platform) -> None:
    _, a, row = platform
    _compare(row, _expected(a), rtol=1e-7)
    assert a.platform is not None and row.values["f7_Hz"] > 300.0  # the local modes


def test_platform_beam_mass_closed_form(platform) -> None:
    # layout "paper": lh4 is the rigid plate's radius, each strip runs lh1+lv1+lh2+lv2+lh3
    # (the batch and the pipeline's result both from the stage beam_mass)
    d, a, row = platform
    pf = d.platform.platform
    length = pf.lh1 + pf.lv1 + pf.lh2 + pf.lv2 + pf.lh3
    mass = pf.n_beams * length * pf.width * pf.thickness * pf.material.density
    assert row.values["platform_beam_mass_kg"] == pytest.approx(mass, rel=1e-12)
    assert a.platform.beam_mass == pytest.approx(mass, rel=1e-12)


def test_failed_criterion_has_negative_margin(reduced) -> None:
    # a 10 Hz isolation limit below the sixth frequency (16.16 Hz) fails criterion 1
    d, a, _ = reduced
    strict = replace(d, criteria=replace(d.criteria, first_six_max_hz=10.0))
    row = evaluate([strict], ["criteria"], settings=SETTINGS)[0]
    f6 = np.sort(a.at_rest.frequencies_hz)[5]
    assert row.values["margin_first_six_below_limit"] == pytest.approx((10.0 - f6) / 10.0)
    assert row.values["margin_first_six_below_limit"] < 0
    assert row.values["passes_all"] == 0.0
    assert row.values["limit_first_six_below_limit_Hz"] == 10.0


def test_critical_speed_in_range_fails_with_negative_margin(reduced) -> None:
    # a working range 500..1000 rpm holds the forward critical speed (644 rpm): the margin
    # is minus its distance to the nearer end, over the top speed R2 = 1000 rpm
    d, _, row0 = reduced
    w = d.wheel
    lo, hi = (float(to_rpm(s)) for s in w.abs_speed_range)
    inside = replace(d, wheel=replace(w, speed_range=(rpm(500.0), rpm(1000.0))))
    row = evaluate([inside], ["critical_speed", "criteria"], settings=SETTINGS)[0]
    cs = row.values["critical_speed_rpm"]
    # another sweep grid: the same root to the refinement's XTOL = 1e-6 rad/s (1e-5 rpm)
    assert cs == pytest.approx(row0.values["critical_speed_rpm"], abs=1e-4)
    assert row.values["margin_no_critical_speed_in_range"] == pytest.approx(
        -min(cs - 500.0, 1000.0 - cs) / 1000.0)
    assert row0.values["margin_no_critical_speed_in_range"] == pytest.approx(
        (lo - cs) / hi)
    assert row.values["passes_all"] == 0.0


def test_error_rows_do_not_stop_the_batch(reduced) -> None:
    d, _, row0 = reduced
    s = d.support
    overdamped = replace(d, support=replace(s, damping=tuple(1e3 * k for k in s.stiffness)))
    rows = evaluate([overdamped, d], settings=SETTINGS)
    assert rows[0].error is not None and "overdamped" in rows[0].error
    assert "\n" not in rows[0].error
    assert all(math.isnan(v) for v in rows[0].values.values())
    assert set(rows[0].values) == set(metric_columns(DEFAULT_METRICS))
    assert rows[1].values == row0.values


def test_batching_does_not_change_a_row(reduced) -> None:
    d, _, row0 = reduced
    other = replace(d, wheel=d.wheel.with_imbalance(static=2.0 * d.wheel.static_imbalance))
    rows = evaluate([other, d, other], settings=SETTINGS)
    alone = evaluate([other], settings=SETTINGS)[0]
    for key, v in row0.values.items():
        assert rows[1].values[key] == pytest.approx(v, rel=1e-12, nan_ok=True), key
        assert rows[0].values[key] == pytest.approx(alone.values[key], rel=1e-12,
                                                    nan_ok=True), key
    assert rows[2].values == rows[0].values


def test_peaks_scale_with_the_static_imbalance_alone(reduced) -> None:
    # the response is linear in the imbalance: with the dynamic imbalance off, doubling
    # the static one doubles every peak (catches a peak taken from the wrong case)
    d, _, _ = reduced
    w = d.wheel.with_imbalance(dynamic=0.0)
    one = evaluate([replace(d, wheel=w)], ["peaks"], settings=SETTINGS)[0]
    two = evaluate([replace(d, wheel=w.with_imbalance(static=2 * w.static_imbalance))],
                   ["peaks"], settings=SETTINGS)[0]
    for c in TRANSMITTED_OUTPUTS[:2]:
        key = f"peak_{c.key}"
        assert two.values[key] == pytest.approx(2 * one.values[key], rel=1e-9)
    full = evaluate([d], ["peaks"], settings=SETTINGS)[0]
    assert full.values["peak_Fx_out_N"] != pytest.approx(one.values["peak_Fx_out_N"])


def test_metric_subset_fills_only_its_columns(reduced) -> None:
    d, _, row0 = reduced
    row = evaluate([d], ["mass"], settings=SETTINGS)[0]
    assert tuple(row.values) == METRICS["mass"].columns
    assert row.values["wheel_mass_kg"] == row0.values["wheel_mass_kg"]


def test_criteria_agree_with_check_criteria_on_a_stiffer_limit(reduced) -> None:
    _, a, _ = reduced
    settings = CriteriaSettings(first_six_max_hz=12.0, axial_rotation_min_hz=10.0)
    crit = check_criteria(a.design.wheel, a.at_rest, a.critical, settings)
    row = evaluate([replace(a.design, criteria=settings)], ["criteria"],
                   settings=SETTINGS)[0]
    for c in crit[:1] + crit[2:3]:
        assert row.values[f"margin_{c.key}"] == pytest.approx(c.margin / c.threshold)
        assert (row.values[f"margin_{c.key}"] > 0) == (c.verdict == "pass")


def test_undamped_crossings_match_the_closed_form(reduced, reduced_closed_forms) -> None:
    # the pencil K v = W^2 (M - i G1) v of the undamped model against the closed form of
    # the forward synchronous whirl (tests/conftest.py); a wrong sign of G1 swaps forward
    # and backward whirl, a wrong factor moves every root
    from wheeliso.analysis.synchronous import _undamped
    from wheeliso.models.six_dof import reduced_model

    d, _, _ = reduced
    support = replace(d.support, damping=(0.0,) * 6)
    undamped = replace(d, support=support)
    _, forward = reduced_closed_forms(undamped)
    speed, _ = _undamped([reduced_model(d.wheel, support)], 1.0)
    found = np.sort(speed[0][np.isfinite(speed[0])])
    for w in forward:
        assert np.min(np.abs(found - w)) == pytest.approx(0.0, abs=1e-9 * w)


def test_two_body_wheel_critical_speeds_match_analyze_design() -> None:
    # the flywheel's own forward rocking crossing (~4960 rpm) is imbalance-excited too
    from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_two_body

    d = replace(zhou_li_2012_two_body(), reference=None)
    a = analyze_design(d, SETTINGS)
    row = evaluate([d], ["critical_speed", "criteria"], settings=SETTINGS)[0]
    crit = sorted(abs(float(to_rpm(c.speed))) for c in a.critical if c.excited_by_imbalance)
    assert len(crit) == 2
    assert row.values["critical_speed_rpm"] == pytest.approx(crit[0], abs=1e-4)
    c4 = a.criteria[3]
    assert row.values["no_critical_speed_in_range_rpm"] == pytest.approx(c4.value, abs=1e-4)


def test_unsolved_systems_fall_back_to_the_sweep(reduced, monkeypatch) -> None:
    # with no branch ever matched, every system takes the pipeline's Campbell sweep and
    # the row is unchanged (within the refinement tolerance XTOL = 1e-6 rad/s)
    import wheeliso.analysis.synchronous as sync

    d, a, row0 = reduced
    monkeypatch.setattr(sync, "MIN_MAC", 2.0)
    assert sync.imbalance_critical_speeds([a.system], [1000.0]) == [None]
    row = evaluate([d], settings=SETTINGS)[0]
    for key, v in row0.values.items():
        assert row.values[key] == pytest.approx(v, rel=1e-7, nan_ok=True), key


def test_fe_batch_with_nominal_basis_matches_analyze_design(platform) -> None:
    d, a, row0 = platform
    row = evaluate([d], settings=SETTINGS, nominal=d)[0]
    _compare(row, _expected(a), rtol=1e-7)
    assert a.platform is not None
    assert row.values["basis_modes"] == a.platform.n_modes == row0.values["basis_modes"]
    # the per-design check: the nominal size against the next candidate, within tolerance
    assert 0.0 <= row.values["basis_rel_error"] <= d.platform.modal_tolerance


def test_fe_perturbed_designs_reuse_the_nominal_basis(platform) -> None:
    # strips 5 % thinner and thicker: the nominal's size gives the rows of the full check
    # per design (each design's own pipeline basis check) to 1e-7 relative
    d, _, _ = platform
    pd = d.platform
    designs = [replace(d, platform=replace(pd, platform=pd.platform.with_beam_thickness(
        f * pd.platform.thickness))) for f in (0.95, 1.05)]
    fast = evaluate(designs, settings=SETTINGS, nominal=d)
    full = evaluate(designs, settings=SETTINGS)
    for r, f in zip(fast, full, strict=True):
        assert r.values["basis_modes"] == f.values["basis_modes"]
        for key in ("critical_speed_rpm", "f1_Hz", "f6_Hz", "f7_Hz", "peak_Fx_out_N",
                    "margin_first_six_below_limit"):
            assert r.values[key] == pytest.approx(f.values[key], rel=1e-7), key
    assert fast[0].values["f1_Hz"] < fast[1].values["f1_Hz"]  # thicker strips: stiffer


def test_failed_basis_check_takes_the_full_check(platform) -> None:
    # a tolerance below what the next candidate size confirms: the design gets the
    # pipeline's full check, which cannot reach it either: an error row naming the key,
    # or a larger basis accepted at the full model's own accuracy (its errors, ~5e-13
    # against the projected reference, within its floors: docs/fe.md)
    d, _, _ = platform
    strict = replace(d, platform=replace(d.platform, modal_tolerance=1e-14))
    row = evaluate([strict, d], settings=SETTINGS, nominal=d)
    if row[0].error is None:
        assert row[0].values["basis_modes"] > row[1].values["basis_modes"]
    else:
        assert "platform.modal_basis_tolerance" in row[0].error
    assert row[1].error is None


def test_mixed_batch_equals_one_by_one(reduced, platform) -> None:
    # stacking systems of one size must not change a row (1e-12 relative)
    d_r, _, _ = reduced
    d_f, _, _ = platform
    other = replace(d_r, support=replace(d_r.support, stiffness=tuple(
        1.3 * k for k in d_r.support.stiffness)))
    designs = [d_f, d_r, other, d_f]
    nominal = nominal_basis(d_f, SETTINGS)  # the nominal's check, once for every batch
    batch = evaluate(designs, settings=SETTINGS, nominal=nominal)
    for design, row in zip(designs, batch, strict=True):
        alone = evaluate([design], settings=SETTINGS, nominal=nominal)[0]
        for key, v in alone.values.items():
            assert row.values[key] == pytest.approx(v, rel=1e-12, abs=1e-300,
                                                    nan_ok=True), key


def test_a_system_breaking_the_stack_leaves_the_others_solved(reduced) -> None:
    # K not positive definite: the stacked Cholesky fails; the stack is split and only
    # that system goes to the pipeline's sweep (None)
    from wheeliso.pipeline import imbalance_critical_batch

    d, a, row0 = reduced
    bad = replace(a.system, K=-a.system.K)
    good, broken = imbalance_critical_batch([a.system, bad], [700.0, 700.0])
    assert broken is None and good is not None
    assert float(to_rpm(good[0].speed)) == pytest.approx(row0.values["critical_speed_rpm"],
                                                          abs=1e-4)


def test_nominal_check_runs_once_per_process_for_many_chunks(platform, monkeypatch) -> None:
    # chunks of one study pass the same nominal design: its basis check is remembered
    from wheeliso.study import fe_basis

    d, _, _ = platform
    calls = []
    real = fe_basis._nominal_basis
    monkeypatch.setattr(fe_basis, "_REMEMBERED", {})
    monkeypatch.setattr(fe_basis, "_nominal_basis",
                        lambda *a: calls.append(1) or real(*a))
    first = evaluate([d], ["basis"], settings=SETTINGS, nominal=d)[0]
    again = evaluate([d], ["basis"], settings=SETTINGS, nominal=d)[0]
    assert len(calls) == 1
    assert first.values == again.values
    # a study's workers key it by the study's hash, and a failed check is remembered as None
    def failing(*_):
        calls.append(1)
        raise InputError("platform.modal_basis_tolerance: no basis within it")

    monkeypatch.setattr(fe_basis, "_nominal_basis", failing)
    assert fe_basis.remembered_nominal_basis(d, SETTINGS, key="study-hash") is None
    assert fe_basis.remembered_nominal_basis(d, SETTINGS, key="study-hash") is None
    assert len(calls) == 2


def test_remembered_checks_are_bounded(monkeypatch) -> None:
    from wheeliso.study import fe_basis

    monkeypatch.setattr(fe_basis, "_REMEMBERED", {})
    for i in range(fe_basis.MAX_REMEMBERED + 3):
        fe_basis._remember((i, SETTINGS), lambda i=i: i)
    assert len(fe_basis._REMEMBERED) == fe_basis.MAX_REMEMBERED
    assert (0, SETTINGS) not in fe_basis._REMEMBERED  # the oldest went first


def test_excited_critical_speed_of_a_harmonic_table_is_the_pipelines_lowest(reduced) -> None:
    # the Ithaco table's harmonics (orders up to ~5) cross the forward whirl far below
    # the imbalance's order-1 critical speed; the batch gives what analyze_design marks
    from wheeliso.io.designfile.config import load_design

    d, _ = load_design(ROOT / "examples" / "ithaco_e_wheel.toml")
    a = analyze_design(d, SETTINGS)
    excited = [c for c in a.critical if c.excitations]
    low = min(excited, key=lambda c: abs(c.speed))
    (row,) = evaluate([d], ["excited_critical_speed", "critical_speed"], settings=SETTINGS)
    assert row.error is None
    assert row.values["excited_critical_speed_rpm"] == pytest.approx(
        abs(float(to_rpm(low.speed))), abs=1e-6)
    assert row.values["excited_critical_speed_order"] == low.order
    assert low.order > 1 and row.values["excited_critical_speed_rpm"] < (
        row.values["critical_speed_rpm"])
    # with the imbalance alone it is the order-1 critical speed, by the stacked pencil
    # solve of critical_speed (an independent path: no sweep) to its 1e-4 rpm agreement
    d0, _, ev = reduced
    (row0,) = evaluate([d0], ["excited_critical_speed"], settings=SETTINGS)
    assert row0.values["excited_critical_speed_order"] == 1.0
    assert row0.values["excited_critical_speed_rpm"] == pytest.approx(
        ev.values["critical_speed_rpm"], abs=1e-4)
    assert "excited_critical_speed_rpm" not in ev.values  # not a default metric


def test_passes_all_is_the_pipelines_verdict_over_every_model() -> None:
    # the built-in design passes with its rigid wheel and fails with the paper's Table 2
    # two-body wheel (4956 rpm in 3600-6000 rpm: tests/papers/test_zhou_li_2012_two_body.py);
    # the batch counts both, as analyze_design's verdict does, and criteria.apply_to the same
    d = zhou_li_2012()
    a = analyze_design(d, SETTINGS)
    assert not a.verdict.passes and all(c.verdict != "fail" for c in a.criteria)
    rigid = replace(d, criteria=replace(d.criteria, apply_to=("rigid_wheel",)))
    rows = evaluate([d, rigid, replace(d, reference=None)], ["criteria"], settings=SETTINGS)
    assert [r.values["passes_all"] for r in rows] == [0.0, 1.0, 1.0]
    # each model's own flag, whether the verdict counts it or not; NaN: not evaluated
    for r, own in zip(rows, (0.0, 0.0, None), strict=True):
        assert r.values["passes_reduced_model_rigid_wheel"] == 1.0
        flag = r.values["passes_reduced_model_wheel_own_modes"]
        assert math.isnan(flag) if own is None else flag == own
        assert math.isnan(r.values["passes_fe_platform_rigid_wheel"])
    # the margin columns stay the design's own model's
    for r in rows:
        assert r.values["margin_no_critical_speed_in_range"] == pytest.approx(
            a.criteria[-1].margin / 6000.0, rel=1e-6)


def test_an_fe_designs_verdict_counts_the_reduced_model_beside_it(platform) -> None:
    # analyze_design evaluates the criteria on the FE platform and on the reduced model
    # from its equivalent support; the verdict lists both, and the batch's flags are theirs
    _, a, row = platform
    assert [(m.platform_model, m.wheel_model) for m in a.verdict.models] == [
        ("fe_platform", "rigid_wheel"), ("reduced_model", "rigid_wheel")]
    assert a.verdict.models[0].criteria == tuple(a.criteria)
    assert a.platform is not None
    assert a.verdict.models[1].criteria == tuple(a.platform.reduced.analysis.criteria)
    for m in a.verdict.models:
        assert row.values[f"passes_{m.platform_model}_{m.wheel_model}"] == float(
            all(c.verdict != "fail" for c in m.criteria))
    assert math.isnan(row.values["passes_reduced_model_wheel_own_modes"])  # no reference
