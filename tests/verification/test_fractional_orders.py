"""Critical speeds on fractional orders, their excitation, and the peak table of a harmonic
table, against closed forms and a hand solve.

Closed forms (reduced model, Zhou & Li 2012 Eq. 7; tests/conftest.py): without gyroscopic
coupling every branch is flat, so it meets ``omega = h W`` at ``W = omega_i / h`` exactly,
for any real ``h > 0``. The radial (x, beta) pair: roots of
``m It w^4 - (m (ka + kx h1^2) + It kx) w^2 + kx ka = 0``; the axial translation
``sqrt(kz / m)``, the axial rotation ``sqrt(kg / Iz)`` (decoupled dofs). With the built-in
stiffness-proportional damping ``C = beta K`` (``Cs = beta Ks`` moved to P1 by the same
transfer as ``Ks``) the undamped modes stay modes and each damped frequency is
``w_d = w sqrt(1 - (beta w / 2)^2)`` (``s^2 + beta w^2 s + w^2 = 0``).

Excitation (analysis/critical.py, ``EXCITING_LOADS``): an axial force drives only the axial
translation; a radial load of order ``h < 0`` turns against the spin, so it drives the
backward whirl (and, without gyroscopic coupling, the radial branches) but not the forward
one.

Peak table: the hand solve of tests/verification/test_harmonic_waterfall.py (written out
again here): ``|Y_h| = |(Cd + i w Cv - w^2 Ca) (K - w^2 M + i w (C + W G1))^-1 B F'|`` with
``w = |h| W`` and the phasors ``F = C W^2 e^{i phi} (1, -i)`` (radial), ``C W^2 e^{i phi}``
(axial), conjugated for ``h < 0``.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from matplotlib.figure import Figure

from wheeliso import AnalysisSettings, analyze_design, campbell, critical_speeds, zhou_li_2012
from wheeliso.analysis.critical import XTOL
from wheeliso.disturbance import IMBALANCES, read_harmonic_table
from wheeliso.io.reports.figure_draws import _campbell
from wheeliso.io.reports.summary import summary_dict, summary_markdown
from wheeliso.models.six_dof import reduced_model
from wheeliso.models.support import ElasticSupport
from wheeliso.units import rpm

BETA = 1e-4  # s, the built-in design's support damping (zhou_li_2012.toml)
ROWS = [  # harmonic, radial force [kg m], axial force [kg m], radial torque [kg m^2], phase
    {"harmonic": 1.0, "radial_force_kg_m": 2e-6, "axial_force_kg_m": 0.0,
     "radial_torque_kg_m2": 0.0, "radial_force_phase_deg": 30.0},
    {"harmonic": 2.0, "radial_force_kg_m": 0.0, "axial_force_kg_m": 5e-7,
     "radial_torque_kg_m2": 0.0, "radial_force_phase_deg": 0.0},
    {"harmonic": 2.9, "radial_force_kg_m": 0.0, "axial_force_kg_m": 1e-7,  # axial only
     "radial_torque_kg_m2": 0.0, "radial_force_phase_deg": 0.0},
    {"harmonic": -1.5, "radial_force_kg_m": 3e-7, "axial_force_kg_m": 0.0,  # against spin
     "radial_torque_kg_m2": 2e-8, "radial_force_phase_deg": -45.0},
    {"harmonic": 4.5, "radial_force_kg_m": 0.0, "axial_force_kg_m": 0.0,  # loads nothing
     "radial_torque_kg_m2": 0.0, "radial_force_phase_deg": 0.0},
]
OUT = (("Fx_out", "N"), ("Fy_out", "N"), ("Fz_out", "N"), ("Mx_out", "N_m"),
       ("My_out", "N_m"), ("Mz_out", "N_m"))


def _flat_frequencies(design, reduced_closed_forms):
    """Undamped frequencies [rad/s] of the flat branches without gyroscopic coupling."""
    radial, _ = reduced_closed_forms(design)
    kz, kg = design.support.stiffness[2], design.support.stiffness[5]
    return {"radial": list(radial), "axial_translation": [math.sqrt(kz / design.wheel.mass)],
            "axial_rotation": [math.sqrt(kg / design.wheel.inertia[2])]}


def _damped(w):
    return w * math.sqrt(1.0 - (BETA * w / 2.0) ** 2)


@pytest.mark.parametrize("orders", [(2.9,), (0.34,), (0.34, 2.9)])
def test_fractional_crossings_match_the_flat_branch_closed_form(paper_design, orders,
                                                               reduced_closed_forms):
    s = paper_design.support
    undamped = ElasticSupport.proportional(s.stiffness, h_AS=s.h_AS, h_AF=s.h_AF,
                                           h_AO=s.h_AO, beta=0.0)
    design = replace(paper_design, support=undamped)
    sys = reduced_model(design.wheel, undamped).without_gyroscopics()
    diag = campbell(sys, rpm(np.linspace(0.0, 3000.0, 301)))
    got = critical_speeds(sys, diag, orders=orders)
    flat = _flat_frequencies(design, reduced_closed_forms)
    expected = sorted((w / h, h, kind) for kind, ws in flat.items() for w in ws
                      for h in orders if w / h <= rpm(3000.0))
    assert [(c.order, c.mode_type) for c in got] == [(h, kind) for _, h, kind in expected]
    np.testing.assert_allclose([c.speed for c in got], [w for w, _, _ in expected],
                               rtol=0, atol=2 * XTOL)
    assert all(c.refined for c in got)
    for c in got:  # on its line: frequency = h |W|
        assert c.frequency_hz == pytest.approx(c.order * c.speed / (2 * np.pi), rel=1e-15)
    assert not any(c.excited_by_imbalance for c in got)  # no crossing on omega = W


@pytest.mark.parametrize("bad", [0.0, -1.5, float("nan"), float("inf")])
def test_orders_must_be_finite_and_positive(paper_system, bad):
    from wheeliso import InputError

    diag = campbell(paper_system, rpm(np.linspace(0.0, 100.0, 11)))
    with pytest.raises(InputError, match=r"orders must be finite numbers > 0"):
        critical_speeds(paper_system, diag, orders=(1.0, bad))


@pytest.fixture(scope="module")
def analysis():
    design = replace(zhou_li_2012(), disturbances=(*IMBALANCES, read_harmonic_table(ROWS)))
    return analyze_design(design, AnalysisSettings(n_speeds=301))


def test_every_loaded_order_is_searched_and_a_zero_row_is_not(analysis):
    # the settings' k = 1 and the |h| of every row with a load; the row h = 4.5 loads nothing
    assert analysis.critical_orders == (1.0, 1.5, 2.0, 2.9)
    for crit in (analysis.critical, analysis.critical_no_gyro):
        assert {c.order for c in crit} <= {1.0, 1.5, 2.0, 2.9}
        assert {c.order for c in crit} >= {1.5, 2.9}


def test_an_axial_only_harmonic_excites_only_axial_crossings(analysis, paper_design,
                                                             reduced_closed_forms):
    for crit in (analysis.critical, analysis.critical_no_gyro):
        on_line = [c for c in crit if c.order == 2.9]
        assert {c.mode_type for c in on_line} > {"axial_translation"}  # other types cross it too
        for c in on_line:  # and no imbalance case: they load order 1 only
            axial = c.mode_type == "axial_translation"
            assert c.excitations == (("harmonics",) if axial else ()), c
    wz = _flat_frequencies(paper_design, reduced_closed_forms)["axial_translation"][0]
    (axial,) = [c for c in analysis.critical
                if c.order == 2.9 and c.mode_type == "axial_translation"]
    assert axial.speed == pytest.approx(_damped(wz) / 2.9, abs=10 * XTOL)  # W = w_d / h
    # the damped radial crossings without gyroscopic coupling, on a fractional line
    radial = sorted(c.speed for c in analysis.critical_no_gyro
                    if c.order == 2.9 and c.mode_type == "radial")
    want = [_damped(w) / 2.9 for w in _flat_frequencies(paper_design,
                                                         reduced_closed_forms)["radial"]]
    np.testing.assert_allclose(radial, want, rtol=0, atol=10 * XTOL)


def test_a_harmonic_against_the_spin_excites_the_backward_whirl(analysis):
    on_line = [c for c in analysis.critical if c.order == 1.5]
    assert {"forward", "backward"} <= {c.mode_type for c in on_line}
    for c in on_line:
        driven = c.mode_type == "backward"  # radial loads only: no axial, no torsional
        assert ("harmonics" in c.excitations) == driven, c
    for c in (c for c in analysis.critical_no_gyro if c.order == 1.5):
        assert ("harmonics" in c.excitations) == (c.mode_type == "radial"), c


def _hand_amplitudes(system, row, W):
    """|Y_h| of each output at O, hand solve (module docstring)."""
    h = row["harmonic"]
    e = np.exp(1j * math.radians(row["radial_force_phase_deg"]))
    a, c, t = row["radial_force_kg_m"], row["axial_force_kg_m"], row["radial_torque_kg_m2"]
    F = np.array([a * e, -1j * a * e, c, t, -1j * t, 0.0]) * W**2  # Fx Fy Fz Tx Ty Tz
    if h < 0:
        F = np.conj(F)
    Fs = np.zeros(system.B.shape[1], dtype=complex)
    for k, name in enumerate(("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")):
        Fs[system.input_index(name)] = F[k]
    w = abs(h) * W
    X = np.linalg.solve(system.K - w**2 * system.M + 1j * w * (system.C + W * system.G1),
                        system.B @ Fs)
    Y = (system.Cd + 1j * w * system.Cv - w**2 * system.Ca) @ X
    return np.array([abs(Y[system.output_index(n)]) for n, _ in OUT])


def test_peak_table_matches_the_hand_solve(analysis):
    speeds = analysis.responses["harmonics"].speeds
    rpm_abs = np.abs(speeds) * 60.0 / (2.0 * np.pi)
    inside = speeds[(rpm_abs >= 3600.0 - 1e-6) & (rpm_abs <= 6000.0 + 1e-6)]  # Table 1 range
    rows = [r for r in ROWS if r["harmonic"] != 4.5]
    amp = np.array([[_hand_amplitudes(analysis.system, r, W) for W in inside] for r in rows])
    table = analysis.harmonic_peaks["harmonics"]  # amp: (harmonic, speed, output)
    causes = set()
    for o, (name, _) in enumerate(OUT[:5]):  # Mz_out: nothing drives the axial rotation
        a = amp[:, :, o]
        i, j = np.unravel_index(np.argmax(a), a.shape)
        jb = int(np.argmax(a.sum(axis=0)))
        p = table.peak(name)
        assert p.amplitude == pytest.approx(a[i, j], rel=1e-8)
        assert p.speed == inside[j] and p.order == abs(rows[i]["harmonic"])
        assert p.frequency_hz == pytest.approx(abs(rows[i]["harmonic"]) * inside[j] / (2 * np.pi))
        assert p.bound == pytest.approx(a[:, jb].sum(), rel=1e-8)
        assert p.bound_speed == inside[jb]
        assert p.bound_order == abs(rows[int(np.argmax(a[:, jb]))]["harmonic"])
        causes.add(p.order)
    assert len(causes) >= 2  # the outputs do not all peak on one harmonic
    mz = table.peak("Mz_out")
    assert mz.amplitude == 0.0 and mz.order is None and mz.frequency_hz is None


def test_summary_reports_the_peak_table_and_fractional_critical_speeds(analysis):
    s = summary_dict(analysis)
    assert s["summary_schema_version"] == 3
    peaks = s["harmonic_peaks_in_speed_range"]["harmonics"]
    assert peaks["speed_range_rpm"] == [3600.0, 6000.0]
    p = analysis.harmonic_peaks["harmonics"].peak("Fz_out")
    fz = peaks["outputs"]["Fz_out_N"]
    assert fz["harmonic"] == p.order and fz["amplitude"] == pytest.approx(p.amplitude)
    assert fz["at_speed_rpm"] == pytest.approx(p.speed * 60 / (2 * np.pi))
    assert peaks["outputs"]["Mz_out_N_m"]["harmonic"] is None
    (axial,) = [c for c in s["critical_speeds"]["with_gyroscopic"]
                if c["order"] == 2.9 and c["mode_type"] == "axial_translation"]
    assert axial["excited_by"] == ["harmonics"] and not axial["excited_by_imbalance"]
    md = summary_markdown(s)
    assert "| | Fx_out [N] | Fy_out [N] | Fz_out [N] | Mx_out [N m] | My_out [N m] | " \
           "Mz_out [N m] |" in md
    assert f"| {axial['speed_rpm']:.1f} | {axial['frequency_hz']:.3f} | axial translation " \
           "| 2.9 | harmonics |" in md
    row = next(line for line in md.splitlines() if line.startswith("| caused by harmonic"))
    cells = [c.strip() for c in re.split(r"(?<!\\)\|", row)]  # "\|" is a literal bar
    assert cells[4] == f"{fz['harmonic']:g}"  # the Fz_out column


def test_campbell_figure_draws_every_loaded_order_and_no_zero_row(analysis):
    fig = Figure()
    _campbell(analysis, fig)
    for ax in fig.axes:
        slopes = set()
        for line in ax.get_lines():
            x, y = (np.asarray(v, dtype=float) for v in line.get_data())
            if x.size > 2 and x[-1] > 0 and np.allclose(y, y[-1] / x[-1] * x, rtol=1e-12):
                slopes.add(round(60.0 * y[-1] / x[-1], 9))  # order k of omega = k Omega
        assert slopes == {1.0, 1.5, 2.0, 2.9}
        texts = {t.get_text() for t in ax.texts}
        assert "4.5" not in texts and "2.9" in texts
