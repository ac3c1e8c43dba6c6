"""Zhou & Li (2012) section 3.3: the reduced model's results beside the paper's.

Tolerances: the paper prints 3-4 significant digits in its text and tables (half a unit
of the last digit, or 1 rpm where the issue asks it), and reads the 650 rpm critical
speed off Fig. 6(b), whose speed grid lines are 200 rpm apart (we allow 15 rpm).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso import campbell, critical_speeds, reduced_model, rpm, to_rpm
from wheeliso.papers import zhou_li_2012 as paper


@pytest.fixture(scope="module")
def analysis(paper_analysis):
    # analyze_design(paper_design), run once for the files that only read it
    # (tests/conftest.py)
    return paper_analysis


def _excited_rpm(crit):
    return [float(to_rpm(c.speed)) for c in crit if c.excited_by_imbalance]


def test_no_gyroscope_critical_speeds_449_and_969(analysis):
    got = _excited_rpm(analysis.critical_no_gyro)
    # section 3.3.3: 449 and 969 rpm, +/- 1 rpm (the tolerance; printed to 1 rpm)
    assert got == pytest.approx([449.0, 969.0], abs=1.0)


def test_single_forward_critical_speed_near_650(reduced_closed_forms, analysis, paper_design):
    got = _excited_rpm(analysis.critical)
    assert len(got) == 1  # section 3.3.2: "only one critical speed"
    # read off Fig. 6(b) by the paper; ours is 644.09 rpm (-5.9 rpm, -0.9 %)
    assert got[0] == pytest.approx(paper.CRITICAL_GYRO_RPM, abs=15.0)
    # closed form: 644.094 rpm
    assert got[0] == pytest.approx(reduced_closed_forms(paper_design)[1][0] * 30 / np.pi, abs=0.01)


def test_axial_frequencies(analysis):
    f = dict(zip(analysis.at_rest.types, analysis.at_rest.frequencies_hz, strict=False))
    assert f["axial_translation"] == pytest.approx(13.9, abs=0.05)  # text: 13.9 Hz
    assert f["axial_translation"] == pytest.approx(13.94, abs=0.005)  # Table 3, mathematical model
    assert f["axial_rotation"] == pytest.approx(9.37, abs=0.005)  # Table 3 (text rounds to 9.3)


def test_second_forward_branch_tends_to_1143_omega_and_never_crosses(paper_design):
    sys = reduced_model(paper_design.wheel, paper_design.support)
    speeds = rpm(np.linspace(0.0, 60000.0, 3001))
    diag = campbell(sys, speeds)
    fwd = [b for b, lab in enumerate(diag.labels) if lab == "forward"]
    top = fwd[int(np.argmax(diag.frequencies_hz[-1, fwd]))]
    ratio = diag.eigenvalues[-1, top].imag / speeds[-1]
    # asymptote Ifz / (Ifx + Ibx) = 0.040 / 0.035 = 1.143 (section 3.3.2); at 60000 rpm the
    # support stiffness still adds k/(It w): 0.3 % above
    assert ratio == pytest.approx(0.040 / 0.035, rel=5e-3)
    assert np.all(diag.eigenvalues[1:, top].imag > speeds[1:])  # never crosses omega = Omega
    crit = critical_speeds(sys, diag)
    assert all(c.branch != top for c in crit)


def test_ratio_098_gives_a_second_critical_speed(reduced_closed_forms, analysis, paper_design):
    speeds = paper.ratio_098_critical_speeds(paper_design.wheel, paper_design.support)
    assert len(speeds) == 2
    # the pipeline ran the study for the report (the summary only formats it)
    assert analysis.reference.studies.ratio_098_critical_rpm == speeds
    # the paper says "about 4600 rpm"; from its stated inputs the crossing is at
    # 4983.8 rpm (closed form), 8 % higher: reported, not tuned
    wheel = paper_design.wheel.with_spin_inertia(0.98 * paper_design.wheel.inertia[0])
    expected = reduced_closed_forms(replace(paper_design, wheel=wheel))[1] * 30 / np.pi  # undamped
    # the undamped design meets the closed form to the root finder's tolerance...
    s = paper_design.support
    undamped = replace(paper_design, support=replace(s, damping=(0.0,) * 6))
    got0 = paper.ratio_098_critical_speeds(undamped.wheel, undamped.support)
    assert got0 == pytest.approx(expected, abs=1e-3)  # [618.25, 4983.85] rpm
    # ...and damping (zeta = 1e-4 w / 2 = 0.026 at 83 Hz) moves the damped roots by
    # O(zeta^2) relative: < 7e-4 of the speed
    assert speeds == pytest.approx(expected, rel=7e-4)


def test_table3_radial_values_are_shown_beside_ours(reduced_closed_forms, analysis, paper_design):
    rows = {r.quantity: r for r in analysis.reference.rows}
    r1 = rows["Table 3 mode 1 (mathematical model)"]
    assert r1.paper == 8.74
    # from Ks, hAS + hAF (Eq. 7): 7.490 Hz, not the printed 8.74 (digest section 7)
    closed = reduced_closed_forms(paper_design)[0][0] / (2 * np.pi)
    assert r1.wheeliso == pytest.approx(closed, abs=1e-3)  # 7.4902 Hz, shown to 3 decimals
    assert "inconsistent" in r1.note


def test_input_force_at_6000_rpm_is_about_7_newton(analysis):
    resp = analysis.responses["static"]
    # Fr = Us W^2 = 1.8e-5 kg m * (6000 rpm)^2 = 7.106 N (Eq. 1; Fig. 7 "about 7 N")
    i = int(np.argmin(np.abs(resp.speeds - rpm(6000.0))))
    assert resp.amplitude("Fx")[i] == pytest.approx(1.8e-5 * resp.speeds[i] ** 2, rel=1e-12)
    assert resp.amplitude("Fx")[i] == pytest.approx(7.1, abs=0.05)
    # isolation: the output at the top of the range is a small fraction of the input
    assert resp.amplitude("Fx_out")[i] < 0.05 * resp.amplitude("Fx")[i]
