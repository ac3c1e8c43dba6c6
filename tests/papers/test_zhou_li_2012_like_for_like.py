"""Zhou & Li (2012) compared like for like (issue 8): the two readings of the 0.98
inertia-ratio wheel, and Table 3 rows paired by mode type.

Expected numbers come from the closed form of the forward critical speeds of Eq. (7)
(forward circular whirl ``r = x + i y``, ``phi = beta - i alpha`` at ``omega = Omega``):
``(kx - m W^2)(kb + kx h1^2 - (It - Ip) W^2) = kx^2 h1^2``, a quadratic in ``W^2``
(derived in docs/zhou_li_2012.md), evaluated on the undamped support.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso import analyze_design
from wheeliso.papers import zhou_li_2012 as paper
from wheeliso.papers.zhou_li_2012 import studies as st
from wheeliso.papers.zhou_li_2012.studies import run_studies


def _forward_critical_rpm(design, it: float, ip: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    kx, _, _, kb, _, _ = design.support.stiffness
    h1, m = design.support.h1, design.wheel.mass
    r = np.roots([m * (it - ip), -(m * (kb + kx * h1**2) + kx * (it - ip)), kx * kb])
    return np.sort(np.sqrt(r[(r.real > 0) & (np.abs(r.imag) < 1e-9)].real)) * 30 / np.pi


@pytest.fixture(scope="module")
def undamped(paper_design):  # type: ignore[no-untyped-def]
    s = paper_design.support
    return replace(paper_design, support=replace(s, damping=(0.0,) * 6))


def test_reading_b_raised_transverse_inertia_meets_the_closed_form(undamped):
    # reading (b): Ifz = 0.040 kept, Ifx = Ify = 0.040/0.98 - Ibx = 0.026816 kg m^2, so
    # It = Ifx + Ibx = 0.040816 and It - Ip = 0.000816 kg m^2
    _, raised = st.ratio_098_wheels(undamped.wheel)
    assert raised.inertia_ratio == pytest.approx(0.98, rel=1e-12)
    assert raised.spin_inertia == 0.040
    assert raised.flywheel.inertia[0] == pytest.approx(0.040 / 0.98 - 0.014, rel=1e-12)
    got = st.ratio_098_transverse_critical_speeds(undamped.wheel, undamped.support)
    expected = _forward_critical_rpm(undamped, 0.040 / 0.98, 0.040)  # [617.69, 4619.33] rpm
    # root finding refines to 1e-6 rad/s: 1e-3 rpm is far looser
    assert got == pytest.approx(expected, abs=1e-3)
    # the paper's "about 4600 rpm" (section 3.3.3, two significant digits: +/- 50 rpm)
    assert got[1] == pytest.approx(paper.RATIO_098_CRITICAL_RPM, abs=50.0)


def test_reading_a_lowered_spin_inertia_meets_the_closed_form(undamped):
    lowered, _ = st.ratio_098_wheels(undamped.wheel)
    assert lowered.flywheel.inertia[0] == 0.021
    got = st.ratio_098_critical_speeds(undamped.wheel, undamped.support)
    expected = _forward_critical_rpm(undamped, 0.035, 0.98 * 0.035)  # [618.25, 4983.85] rpm
    assert got == pytest.approx(expected, abs=1e-3)


def test_second_critical_speed_goes_as_one_over_sqrt_it_minus_ip(undamped):
    # for m W^2 >> kx the closed form gives W2^2 = (kb + kx h1^2) / (It - Ip) (1 + O(kx/(m
    # W^2))); kx / (m W2^2) = 42816 / (6 * 520^2) = 2.6 %, and the leading terms cancel
    # to leave about 0.6 %: so the ratio of the two readings is sqrt(0.000816 / 0.0007)
    # = 1.0798 to within 0.2 %
    a = st.ratio_098_critical_speeds(undamped.wheel, undamped.support)[1]
    b = st.ratio_098_transverse_critical_speeds(undamped.wheel, undamped.support)[1]
    assert a / b == pytest.approx(np.sqrt((0.040 / 0.98 - 0.040) / (0.035 - 0.0343)), rel=2e-3)


def test_both_readings_are_reported_beside_the_paper(paper_design, paper_analysis):
    studies = run_studies(paper_design, paper_design.support)
    # paper_analysis: analyze_design(paper_design), shared (tests/conftest.py)
    rows = {r.quantity: r for r in paper.comparison(paper_analysis, studies)}
    a = rows["second critical speed, Ifz/(Ifx+Ibx) = 0.98, (a) Ifz lowered"]
    b = rows["second critical speed, Ifz/(Ifx+Ibx) = 0.98, (b) Ifx = Ify raised"]
    assert a.paper == b.paper == 4600.0  # section 3.3.3, "about 4600 rpm"
    assert a.wheeliso == studies.ratio_098_critical_rpm[1]
    assert b.wheeliso == studies.ratio_098_transverse_critical_rpm[1]
    # the damped support (Cs = 1e-4 s Ks, zeta ~ 0.026 at 80 Hz) moves the undamped
    # closed-form values [4983.85, 4619.33] rpm by O(zeta^2): < 7e-4 relative
    assert a.wheeliso == pytest.approx(4983.85, rel=7e-4)
    assert b.wheeliso == pytest.approx(4619.33, rel=7e-4)


def test_table3_rows_pair_modes_by_type_with_an_overdamped_axial_mode(paper_design):
    # axial translation: critical damping 2 sqrt(kz m) = 2 sqrt(46056 * 6) = 1051 N s/m,
    # so cz = 5000 N s/m makes it overdamped; radial cx = 4.3 N s/m keeps the rest
    # lightly damped (rotational: the paper's 1e-4 s Ks)
    kx, ky, kz, ka, kb, kg = paper_design.support.stiffness
    s = replace(paper_design.support, damping=(4.3, 4.3, 5000.0, 1e-4 * ka, 1e-4 * kb,
                                                1e-4 * kg))
    analysis = analyze_design(replace(paper_design, support=s))
    # the overdamped mode does not vibrate
    assert "axial_translation" not in analysis.at_rest.types
    rows = {r.quantity: r for r in analysis.reference.rows}
    # mode 4 is the paper's axial translation (13.94 Hz): wheeliso has none, '-'
    m4 = rows["Table 3 mode 4 (mathematical model)"]
    assert m4.paper == 13.94 and m4.wheeliso is None and "overdamped" in m4.note
    assert rows["axial translation w5"].wheeliso is None
    # modes 5-6 (radial, 14.49 Hz printed) are set beside wheeliso's upper radial pair,
    # 16.16 Hz (closed form of docs/zhou_li_2012.md, item 1), not beside some other type
    f = dict(zip(analysis.at_rest.types, analysis.at_rest.frequencies_hz, strict=False))
    radial = sorted(x for x, t in zip(analysis.at_rest.frequencies_hz, analysis.at_rest.types,
                                      strict=True) if t == "radial")
    for k in (5, 6):
        assert rows[f"Table 3 mode {k} (mathematical model)"].wheeliso == pytest.approx(
            radial[-1], rel=1e-12)  # the two of the pair agree to round-off
    assert radial[-1] == pytest.approx(16.16, abs=0.01)
    assert rows["Table 3 mode 3 (mathematical model)"].wheeliso == f["axial_rotation"]
    m1 = rows["Table 3 mode 1 (mathematical model)"]
    assert m1.wheeliso == pytest.approx(radial[0], rel=1e-12)
