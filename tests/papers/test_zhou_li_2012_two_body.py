"""Zhou & Li (2012) MWA with its Table 2 wheel modes (two-body wheel): the verdict.

Zhou & Li (2012) Table 2 lists the wheel's own modes on a rigid mount (rocking 120 Hz,
axial 200 Hz, radial 80 Hz) but the paper's models treat the wheel as rigid. With the
flywheel on a bearing fitted to them, on the paper's support (section 3.3.1):

- the lowest wheel mode on a rigid mount (80 Hz) lies below R2/60 = 100 Hz (Table 1's
  6000 rpm), but on the isolator the base moves with it and it rises to about
  80 sqrt(1 + mf/mb) = 138.6 Hz (two free bodies on the bearing spring): the seventh-
  frequency criterion passes;
- the upper forward whirl branch, which a rigid wheel keeps above omega = Omega
  (Ifz/(Ifx + Ibx) = 1.143 > 1), bends below it as the flywheel tilts on its bearing and
  crosses it at about 4956 rpm, inside the working range: the critical-speed criterion
  fails.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from wheeliso import analyze_design, rpm, to_rpm, zhou_li_2012
from wheeliso.io.reports.summary import summary_dict, summary_markdown
from wheeliso.papers.zhou_li_2012 import (
    TABLE2_AXIAL_HZ,
    TABLE2_RADIAL_HZ,
    TABLE2_ROCKING_HZ,
    paper_bearing,
    table2_study,
    zhou_li_2012_two_body,
)
from wheeliso.wheel import Bearing


@pytest.fixture(scope="module")
def study():  # type: ignore[no-untyped-def]
    d = zhou_li_2012()
    assert d.support is not None
    return table2_study(d, d.support)


def test_printed_table2_is_in_the_paper_package():
    # Table 2 as printed (digest section 1)
    assert (TABLE2_ROCKING_HZ, TABLE2_AXIAL_HZ, TABLE2_RADIAL_HZ) == (120.0, 200.0, 80.0)
    b = paper_bearing(zhou_li_2012().wheel.flywheel)
    assert b.rigid_mount_frequencies_hz(zhou_li_2012().wheel.flywheel) == pytest.approx(
        (80.0, 200.0, 120.0), rel=1e-12)


def test_rigid_mount_model_reproduces_table2(study):  # type: ignore[no-untyped-def]
    np.testing.assert_allclose(study.rigid_mount_undamped_hz, (80.0, 200.0, 120.0), rtol=1e-9)


def test_seventh_frequency_criterion_passes_on_the_isolator(study):  # type: ignore[no-untyped-def]
    c = study.criterion("seventh_above_max_speed")
    assert c.threshold == pytest.approx(6000.0 / 60.0)  # R2/60 [Hz], Table 1
    assert min(study.wheel_modes.rigid_mount_hz) < c.threshold  # 80 Hz on a rigid mount
    # on the isolator: the free two-body value 80 sqrt(1 + 4/2) Hz, raised by the support
    # by less than 1 % (k_support / k_bearing ~ 4 %, at most a 2 % frequency shift)
    assert c.value == pytest.approx(80.0 * np.sqrt(3.0), rel=1e-2)
    assert c.value > 80.0 * np.sqrt(3.0)
    assert c.verdict == "pass"
    assert "wheel radial" in c.note


def test_critical_speed_criterion_fails_inside_the_working_range(study, forward_whirl_det):  # type: ignore[no-untyped-def]
    c = study.criterion("no_critical_speed_in_range")
    assert c.verdict == "fail"
    assert 3600.0 < c.value < 6000.0  # Table 1's MWA range
    # the undamped whirl determinant's root (tests/conftest.py); the damping (bearing 2 %
    # on a rigid mount, ~3 % on the isolator) moves the damped branch's crossing by
    # O(zeta^2) ~ 1e-3 (2.2e-4 here)
    d = zhou_li_2012()
    wheel = d.wheel.with_bearing(replace(paper_bearing(d.wheel.flywheel), radial_damping=0.0,
                                         axial_damping=0.0, rocking_damping=0.0))
    assert d.support is not None
    root = brentq(forward_whirl_det, rpm(3600.0), rpm(6000.0), args=(wheel, d.support))
    assert c.value == pytest.approx(float(to_rpm(root)), rel=1e-3)
    (inside,) = study.wheel_modes.critical_in_range
    assert inside.mode_type == "wheel_rocking_forward" and inside.excited_by_imbalance


def test_the_default_report_answers_the_question(paper_analysis):
    a = paper_analysis  # analyze_design(zhou_li_2012()), shared (tests/conftest.py)
    assert a.reference is not None
    table = next(t for t in a.reference.tables if t.key == "table2_wheel_modes")
    # both verdicts in the sentence, each with its model, the failed one with its numbers
    assert ("The design passes with a rigid wheel; fails with the wheel's own modes: "
            "critical speed 4956 rpm in 3600-6000 rpm.") in table.note
    crit = next(r for r in table.records if str(r["case"]).startswith("criterion: no imb"))
    # the verdict names the speed inside Table 1's 3600-6000 rpm range (the wheel's rocking
    # forward whirl, ~4956 rpm) apart from every excited one (the platform's 1F, ~639 rpm)
    inside, every = str(crit["note"]).split(" rpm (every imbalance-excited critical speed: ")
    assert inside.startswith("fail: in the working range 3600-6000 rpm: ")
    (v,) = [float(x) for x in inside.split(": ")[-1].split(", ")]
    assert 3600.0 < v < 6000.0
    assert any(float(x) < 3600.0 for x in every.removesuffix(" rpm)").split(", "))
    md = summary_markdown(summary_dict(a))
    assert "## Zhou & Li (2012) MWA with its Table 2 wheel modes (two-body wheel)" in md
    rows = {r.quantity: r for r in a.reference.rows}
    assert rows["Table 2 rocking on a rigid mount (two-body wheel)"].wheeliso == \
        pytest.approx(120.0, rel=1e-9)
    # the rigid wheel's own results do not change: no wheel mode in the headline analysis
    assert a.wheel_modes is None and a.system.n_dofs == 6


def test_the_default_designs_top_verdict_fails_on_the_wheels_own_modes(
        paper_analysis, forward_whirl_det):  # type: ignore[no-untyped-def]
    # the top of the report: every criterion on every model the run evaluated, here the
    # rigid wheel (the design's reduced model) and the Table 2 two-body wheel
    v = paper_analysis.verdict
    assert [(m.platform_model, m.wheel_model) for m in v.models] == [
        ("reduced_model", "rigid_wheel"), ("reduced_model", "wheel_own_modes")]
    assert v.counted == (True, True) and v.apply_to == ()
    assert all(c.verdict != "fail" for c in v.models[0].criteria)  # the rigid wheel passes
    assert not v.passes
    (f,) = v.failures
    assert f.model == "reduced model, wheel with its own modes (Table 2 bearing, paper study)"
    assert f.criterion.key == "no_critical_speed_in_range"
    # the number, independent of the criteria code: the root in 3600-6000 rpm of the
    # undamped forward synchronous whirl determinant of the two-body model
    # (tests/conftest.py), to the damping's O(zeta^2) shift (see above)
    d = zhou_li_2012()
    wheel = d.wheel.with_bearing(replace(paper_bearing(d.wheel.flywheel), radial_damping=0.0,
                                         axial_damping=0.0, rocking_damping=0.0))
    assert d.support is not None
    root = float(to_rpm(brentq(forward_whirl_det, rpm(3600.0), rpm(6000.0),
                               args=(wheel, d.support))))
    assert f.criterion.value == pytest.approx(root, rel=1e-3)  # 4955.2 undamped, 4956.3
    assert f.criterion.shortfall == "critical speed 4956 rpm in 3600-6000 rpm"
    s = summary_dict(paper_analysis)
    assert s["all_criteria_pass"] is False and s["verdict"]["passes"] is False
    assert [x["key"] for x in s["verdict"]["failures"]] == ["no_critical_speed_in_range"]
    md = summary_markdown(s)
    top = md.split("## ", 1)[0]  # the overview, before the first section
    assert ("**Verdict: fail: no_critical_speed_in_range on the reduced model, wheel with "
            "its own modes (Table 2 bearing, paper study): critical speed 4956 rpm in "
            "3600-6000 rpm**") in top


def test_apply_to_selects_the_models_the_verdict_counts(paper_analysis):
    # the same criteria, counted as criteria.apply_to says (docs/input.md): a platform
    # model and a wheel model filter independently
    from wheeliso.design.criteria import design_verdict
    from wheeliso.errors import InputError

    models = paper_analysis.verdict.models
    assert design_verdict(models, ("rigid_wheel",)).passes
    assert design_verdict(models, ("rigid_wheel",)).counted == (True, False)
    assert not design_verdict(models, ("wheel_own_modes",)).passes
    assert design_verdict(models, ("reduced_model",)).counted == (True, True)
    assert design_verdict(models, ("reduced_model", "rigid_wheel")).counted == (True, False)
    with pytest.raises(InputError, match=r"criteria.apply_to = \['fe_platform'\] selects "
                       "none of the models"):
        design_verdict(models, ("fe_platform",))


def test_two_body_design_reports_the_wheels_own_modes():
    d = zhou_li_2012_two_body()
    assert isinstance(d.wheel.bearing, Bearing)
    a = analyze_design(d)
    # its own model is the wheel with its own modes; the paper's Table 2 study is the
    # same wheel, so the verdict has the one model, and fails on it
    assert [(m.platform_model, m.wheel_model, m.source) for m in a.verdict.models] == [
        ("reduced_model", "wheel_own_modes", "")]
    assert [f.criterion.key for f in a.verdict.failures] == ["no_critical_speed_in_range"]
    s = summary_dict(a)
    wm = s["wheel_modes"]
    assert wm["criteria"]["seventh_above_max_speed"]["verdict"] == "pass"
    assert wm["criteria"]["no_critical_speed_in_range"]["verdict"] == "fail"
    assert [m["mode_type"] for m in wm["coupled_at_rest"]] == [
        "wheel_radial", "wheel_radial", "wheel_rocking", "wheel_rocking", "wheel_axial"]
    fwd = [m["frequency_hz"] for m in wm["rigid_mount_at_top_speed"]
           if m["mode_type"] == "wheel_rocking_forward"]
    # rigid mount at 6000 rpm: (a W + sqrt(a^2 W^2 + 4 w0^2)) / 2, a = Ifz/Ifx; the damped
    # value (zeta 2 %) within 1e-3
    W, a, w0 = rpm(6000.0), 0.040 / 0.021, 2 * np.pi * 120.0
    assert fwd[0] == pytest.approx((a * W + np.sqrt(a**2 * W**2 + 4 * w0**2)) / 2 / (2 * np.pi),
                                   rel=1e-3)
    md = summary_markdown(s)
    assert "## Own modes of the wheel (two-body wheel)" in md
    assert "on the isolator, 6000 rpm" in md
