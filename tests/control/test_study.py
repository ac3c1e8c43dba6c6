"""The active-control study against Zhou & Li (2012) section 4.3 (digest sections 8-9).

d31, Rf and the permittivity are not given in the paper (wheeliso: PZT-5A values,
Rf = 1e5 Ohm), so the "after control" values can match only in trend. The mesh is coarse
(2 elements per segment): the study's numbers are mesh-independent to < 1e-5 between 1, 2
and 4 elements per segment (docs/control.md), because the folds' statics are exact with
Hermite elements and the six platform modes are rigid-wheel modes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import control as ct
import numpy as np
import pytest
import scipy.linalg

from wheeliso.control.laws.closed_loop import closed_loop, damping_ratios
from wheeliso.control.laws.time_response import lti_response
from wheeliso.control.study.run import (
    ActiveControlSettings,
    _harmonic_response,
    active_control_study,
    control_basis,
    project_loops,
)
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.io.reports.control_summary import ControlSummary
from wheeliso.papers.zhou_li_2012 import zhou_li_2012
from wheeliso.units import rpm, to_rpm


@dataclass(frozen=True)
class _Stub:
    static_imbalance: float = 0.0


@pytest.fixture(scope="module")
def fe(paper_control_fe):
    # the paper's platform, 2 elements per segment (tests/conftest.py)
    return paper_control_fe


@pytest.fixture(scope="module")
def result(paper_control_study):
    # the study with n_modes 12 and records of 8 s (imbalance), 4 s (harmonic) and 2 s
    # (impulse), run once for this file and tests/papers (tests/conftest.py)
    return paper_control_study


def test_critical_speed_rises_with_the_piezo_layers(result):
    # Zhou & Li (2012) section 4.3: 650 rpm without, 681 rpm with the layers (+4.8 %).
    # wheeliso: 642.1 / 681.1 rpm (+6.1 %); both within 2 % of the paper's.
    n0, n1 = to_rpm(result.critical_passive.speed), to_rpm(result.critical_piezo.speed)
    assert n1 > n0
    assert 0.02 < n1 / n0 - 1 < 0.10
    assert abs(n0 / 650.0 - 1) < 0.02 and abs(n1 / 681.0 - 1) < 0.02
    assert result.critical_piezo.mode_type == "forward"
    assert result.speed == result.critical_piezo.speed  # settings.speed is None


def test_controllability_rank_10_of_12_axial_rotation(result):
    # Eq. (32): rank 10 < 12, the axial rotation mode (rotation about the spin axis at
    # node 1, dof n1_rz) is the uncontrollable one.
    rep = result.controllability
    assert (rep.rank, rep.n_states) == (10, 12)
    assert len(rep.uncontrollable_modes) == 1
    assert rep.uncontrollable_modes[0].endswith("plate centre, rotation about z)")


# Table 4 (digest section 9): type, Im(lambda)/2pi [Hz], z before, z after.
PAPER = {
    "w1": ("backward", 4.73353, 0.00223, 0.09558),
    "w2": ("forward", 11.26559, 0.00284, 0.02934),
    "w3": ("backward", 15.40333, 0.00508, 0.01099),
    "w4": ("forward", 21.81197, 0.00447, 0.02764),
    "w5": ("axial_translation", 14.786481, 0.00465, 0.12093),
    "w6": ("axial_rotation", 10.04091, 0.00316, 0.00316),
}


def test_table4_before_control_matches_the_paper(result):
    # Same Rayleigh aa = bb = 1e-4 as the paper, so z = aa/(2w) + bb w/2 follows the
    # frequency; our frequencies are 0.8-1.9 % above the paper's (stiffer FE folds), so
    # 3 % bounds both columns. Evaluated at our critical speed 681.1 rpm (paper 681).
    rows = {r.label: r for r in result.damping}
    assert sorted(rows) == sorted(PAPER)
    for label, (kind, f_hz, z0, _) in PAPER.items():
        row = rows[label]
        assert row.mode_type == kind, label
        assert row.eigenvalue_before_hz.imag == pytest.approx(f_hz, rel=0.03), label
        assert row.damping_before == pytest.approx(z0, rel=0.03), label


def test_table4_after_control_trend(result):
    # Table 4 trend: w1-w5 gain damping (paper ratios 2.2-43), w6 (axial rotation,
    # uncontrollable) keeps z = 0.00316; the axial translation w5 gains the most (0.121).
    rows = {r.label: r for r in result.damping}
    for label in ("w1", "w2", "w3", "w4", "w5"):
        assert rows[label].damping_after > 1.5 * rows[label].damping_before, label
    w6 = rows["w6"]
    assert w6.damping_after == pytest.approx(w6.damping_before, rel=1e-5)
    assert max(rows.values(), key=lambda r: r.damping_after).label == "w5"


def test_table_agrees_with_damping_ratios_of_the_closed_loop(result):
    # The table (main's `modal`, MAC-matched) and control's `damping_ratios` are the same
    # eigenvalues of Eq. (28), of one state matrix A built in two ways (A(0) + W dA and
    # state_matrices(W)) and solved by LAPACK geev, which balances A first (B = D^-1 A D).
    # Each eigenvalue is then accurate to about s_i eps ||B||_2 (first-order perturbation
    # bound, s_i = |y_i| |x_i| / |y_i^H x_i| the condition number of eigenvalue i of B):
    # the stiff beam modes make ||B|| ~ 1e9 1/s and s_i ~ 1e3, so ~1e-4 rad/s (1e-5 of the
    # whirl frequencies). The BLAS thread count changes the rounding inside this bound
    # (observed 1e-7 rad/s); a fixed relative tolerance (1e-8) failed with one thread.
    # A wrong pairing or the open-loop eigenvalue would be off by > 1 rad/s.
    pp = result.platform
    cl = closed_loop(pp.system, pp.loops, result.settings.gain)
    md = damping_ratios(cl, result.speed)
    B = scipy.linalg.matrix_balance(cl.state_matrices(result.speed)[0])[0]
    lam_b, left, right = scipy.linalg.eig(B, left=True, right=True)
    cond = (np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0)
            / np.abs(np.einsum("ij,ij->j", left.conj(), right)))
    eps_b = np.finfo(float).eps * np.linalg.norm(B, 2)
    for row in result.damping:
        target = 2 * np.pi * row.eigenvalue_after_hz
        s_i = cond[np.argmin(np.abs(lam_b - target))]
        assert np.abs(md.eigenvalues - target).min() < 2 * s_i * eps_b, row.label


def test_controlled_steady_amplitude_below_a_third_fig11(result):
    # Fig. 11: with control the steady amplitude at the critical speed is below one third
    # of the uncontrolled one (wheeliso: 1.344 / 13.66 N = 0.098).
    st = result.steady["static"]
    assert st.closed_loop["Fx_out"] < st.open_loop["Fx_out"] / 3
    assert st.closed_loop["Mx_out"] < st.open_loop["Mx_out"] / 3
    # the time response settles on the harmonic steady state of the full model (Ritz basis
    # of 12 modes + static shapes vs full FE: < 1e-4, see control_basis)
    r = result.responses["static"]
    late = r.t > r.t[-1] - 1.0
    peak = np.abs(r.signal("Fx_out", controlled=True)[late]).max()
    assert peak == pytest.approx(st.closed_loop["Fx_out"], rel=1e-3)


def test_harmonic_response_is_exact(result):
    # Superposition (steady state + free response from -steady state) against the foh
    # discretisation, whose error is O((w dt)^2) ~ 1e-5 at dt = 5e-5 s, w = 71.5 rad/s.
    red, loops = result.modal_system, result.modal_loops
    sys_ = closed_loop(red, loops, result.settings.gain)
    W = result.speed
    amp = {"Fx": 1e-3, "Fy": -1e-3j}
    t = np.arange(0, 20001) * 5e-5
    ours = _harmonic_response(sys_, t, W, W, amp)["Fx_out"]
    u = {"Fx": 1e-3 * np.cos(W * t), "Fy": 1e-3 * np.sin(W * t)}
    ref = lti_response(sys_, t, W, u=u, method="foh").output("Fx_out")
    assert np.abs(ours - ref).max() < 1e-4 * np.abs(ref).max()


def test_ritz_basis_reproduces_the_full_closed_loop(result):
    # control_basis: modes + K^-1 B_a + K^-1 B; a pure 12-mode basis misses ~18 % of the
    # controlled amplitude (1.11 vs 1.34 N, docs/control.md).
    from wheeliso.control.laws.time_response import harmonic_steady_state

    pp, W = result.platform, result.speed
    red, loops = control_basis(pp.system, pp.loops, 6)
    amp = {"Fx": 1.0, "Fy": -1j}
    full = harmonic_steady_state(closed_loop(pp.system, pp.loops, 200.0), W, W, amp)
    ritz = harmonic_steady_state(closed_loop(red, loops, 200.0), W, W, amp)
    i = red.output_index("Fx_out")
    assert abs(ritz[i]) == pytest.approx(abs(full[i]), rel=1e-4)
    with pytest.raises(InputError, match="basis"):
        project_loops(pp.loops, np.eye(3))


def test_radial_impulse_excites_y_not_axial_fig14(result):
    # Fig. 14: Fx = 1 N for 1 ms at node 1 (3000 rpm): the gyroscopic coupling carries it
    # into y; the axial modes are decoupled, Fz_out is round-off (wheeliso ~1e-12 N).
    r = result.responses["impulse_x"]
    fx, fy, fz = (np.abs(r.open_loop[k]).max() for k in ("Fx_out", "Fy_out", "Fz_out"))
    assert fy > 0.3 * fx
    assert fz < 1e-9 * fx
    # Fig. 15: the axial impulse excites only the axial translation (w5)
    z = result.responses["impulse_z"]
    fz = np.abs(z.open_loop["Fz_out"]).max()
    assert np.abs(z.open_loop["Fx_out"]).max() < 1e-9 * fz
    f = z.frequencies_hz
    peak = f[np.argmax(z.spectra_open["Fz_out"])]
    assert abs(peak - result.axial_frequency_hz) < 1.5  # w5 ~ 15 Hz, 0.5 Hz bins, gyro shift


def test_gain_study_decreasing_and_flattening_fig16(result):
    # Fig. 16: Fx_out falls fast, then flattens above a gain of about 200.
    gs = result.gain_study
    assert np.all(np.diff(gs.Fx_out) < 0)
    i0, i200, i500 = (int(np.flatnonzero(gs.gains == g)[0]) for g in (0.0, 200.0, 500.0))
    assert gs.Fx_out[i200] - gs.Fx_out[i500] < gs.Fx_out[i0] - gs.Fx_out[i200]
    assert gs.Fx_out[i200] < gs.Fx_out[i0] / 3
    # voltages: 0 without control, tens of volts (paper: up to about 60 V)
    assert gs.max_actuator_voltage[i0] == 0.0
    assert 10.0 < gs.max_actuator_voltage[i500] < 120.0


def test_state_space_is_named_and_matches_the_steady_state(result):
    ss = result.state_space
    assert ss.input_labels == ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
    assert ss.output_labels[:6] == ["Fx_out", "Fy_out", "Fz_out", "Mx_out", "My_out", "Mz_out"]
    assert "Va_b0_s2" in ss.output_labels
    W = result.speed
    H = ss(1j * W)  # transfer matrix at the spin frequency
    phasor = np.zeros(6, dtype=complex)
    us = zhou_li_2012().wheel.static_imbalance
    phasor[0], phasor[1] = us * W**2, -1j * us * W**2
    fx = abs((H @ phasor)[0])
    assert fx == pytest.approx(result.steady["static"].closed_loop["Fx_out"], rel=1e-4)
    assert isinstance(ss, ct.StateSpace)


def _walk(obj, path="summary"):
    if isinstance(obj, dict):
        for k, v in obj.items():
            assert isinstance(k, str), path
            _walk(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            _walk(v, f"{path}[{i}]")
    else:
        assert type(obj) in (str, int, float, bool) or obj is None, (path, type(obj))
        if type(obj) is float:
            assert np.isfinite(obj), path


def test_summary_plain_numbers_and_markdown(result):
    summary = ControlSummary.of(result)
    d = summary.to_json()
    _walk(d)
    assert json.loads(json.dumps(d)) == d
    assert d["controllability"]["rank"] == 10 and d["controllability"]["size"] == 12
    st = d["steady_amplitudes"]["static_imbalance"]
    assert st["with_control"]["Fx_out_N"] < st["without_control"]["Fx_out_N"] / 3
    assert "Mx_out_N_m" in st["with_control"]
    assert d["critical_speed_with_piezo_rpm"] > d["critical_speed_without_piezo_rpm"]
    row = d["damping_table"][0]
    assert set(row["eigenvalue_before_hz"]) == {"real", "imag"}
    assert ControlSummary.from_json(d) == summary  # summary.json read back
    md = "\n".join(summary.markdown())
    assert md.startswith("## Active control")
    assert "rank 10 of 12" in md  # ours; the paper's Table 4 and notes are in
    assert "-0.01053" not in md  # papers.zhou_li_2012 (tests/papers/..._control.py)
    assert md.count("\n| w") == 6


def test_unstable_gain_raises_naming_the_gain(fe):
    # Gc < 0 is positive velocity feedback (C_c negative semi-definite): unstable.
    with pytest.raises(InputError, match=r"^gain: gain = -200"):
        active_control_study(fe, zhou_li_2012().wheel,
                             ActiveControlSettings(gain=-200.0, n_modes=12))


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sensor_thickness": -1e-4}, "sensor_thickness"),
        ({"actuator_thickness": 0.0}, "actuator_thickness"),
        ({"Rf": -1.0}, "Rf"),
        ({"material": "unobtainium"}, "piezo material"),
        ({"loops": "both"}, "loops"),
        ({"impulse_width": 1.1e-3}, "impulse_width"),
        ({"gains": (0.0, 500.0, 200.0)}, "gains"),
        ({"n_modes": 3}, "n_modes"),
        ({"speed": 0.0}, "speed"),
        ({"dt": -1.0}, "dt"),
        ({"rayleigh": (-1.0, 1e-4)}, "rayleigh aa"),
    ],
)
def test_bad_settings_name_the_parameter(kwargs, name):
    with pytest.raises(InputError, match=name):
        ActiveControlSettings(**kwargs)


def test_mismatched_rayleigh_and_segment_are_refused(fe):
    w = zhou_li_2012().wheel
    with pytest.raises(InputError, match="rayleigh"):
        active_control_study(fe, w, ActiveControlSettings(rayleigh=(2e-4, 1e-4)))
    with pytest.raises(InputError, match="segment 6 does not exist"):
        active_control_study(fe, w, ActiveControlSettings(segments=(2, 6)))


def test_chosen_speed_is_used(fe):
    s = ActiveControlSettings(speed=rpm(600.0), n_modes=12, imbalance_duration=0.5,
                              harmonic_duration=0.5, impulse_duration=0.2,
                              gains=(0.0, 200.0))
    r = active_control_study(fe, zhou_li_2012().wheel, s)
    assert to_rpm(r.speed) == pytest.approx(600.0)
    assert ControlSummary.of(r).evaluation_speed_is_critical is False


def test_layers_on_chosen_beams_only():
    # "piezo layers as a property of any beam segment": laminate only the two folds on
    # the x axis (beams 0 and 2). Their vertical strips bend in the x-z plane, so the
    # radial modes moving in y (translation y, rotation alpha) and the axial rotation are
    # not reached: PBH names exactly those three, rank 6 of 12 (vs 10 with all folds)
    from wheeliso.control.piezo.layers import piezo_platform
    from wheeliso.control.study.controllability import controllability
    from wheeliso.fe import wheel_on_platform
    from wheeliso.papers.zhou_li_2012 import zhou_li_2012

    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=1), zhou_li_2012().wheel)
    pp = piezo_platform(fe, beams=(0, 2))
    assert len(pp.loops.names) == 4  # two folds x two vertical segments
    rep = controllability(pp.system, 0.0, n_modes=6, B_c=pp.loops.B_a)
    assert rep.rank == 6 and rep.n_states == 12
    dominant = sorted(m.split("Hz, ")[1].rstrip(")") for m in rep.uncontrollable_modes)
    assert dominant == ["plate centre, rotation about z", "plate centre, tilt about x",
                        "plate centre, y translation"]
