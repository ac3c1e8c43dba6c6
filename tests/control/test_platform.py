"""The paper's intelligent platform: piezo layers on the vertical beams of the FE platform.

Reference values: Zhou & Li (2012) section 4.3 (digest sections 8-9). d31, Rf and the
permittivity are not given in the paper, so "after control" can only match in trend.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from wheeliso.control.laws.closed_loop import closed_loop, damping_ratios
from wheeliso.control.laws.time_response import harmonic_steady_state
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.controllability import controllability
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.models.modal_basis import modal_reduction

RPM = 2 * np.pi / 60


@dataclass(frozen=True)
class _Wheel:
    # Zhou & Li (2012) Table 1: mf + mb = 4 + 2 kg, Ifx + Ibx = 0.021 + 0.014,
    # Ifz + Ibz = 0.040 + 0.020 kg m^2, spinning Ifz = 0.040 kg m^2.
    mass: float = 6.0
    inertia: tuple[float, float, float] = (0.035, 0.035, 0.060)
    spin_inertia: float = 0.040


@pytest.fixture(scope="module")
def platforms():
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), _Wheel())
    return fe, piezo_platform(fe)


def _reduced(pp, n=24):
    red = modal_reduction(pp.system, n)
    phi = red.basis.vectors
    return red, FeedbackLoops(pp.loops.S_v @ phi, phi.T @ pp.loops.B_a, pp.loops.names)


def test_eight_loops_and_layers_stiffen(platforms):
    fe, pp = platforms
    assert pp.loops.names == tuple(f"b{b}_s{s}" for b in range(4) for s in (2, 4))
    f0 = modal_reduction(fe, 6).basis.frequencies_hz[:6]  # the modes, not the residual
    f1 = modal_reduction(pp.system, 6).basis.frequencies_hz[:6]  # vectors after them
    # paper: the layers' stiffness raises the critical speed 650 -> 681 rpm (+4.8 %);
    # every one of the six platform modes must rise
    assert np.all(f1 > f0)
    # the added stiffness/mass are symmetric
    K = pp.system.K.toarray()  # the full FE system is sparse
    np.testing.assert_allclose(K, K.T, atol=1e-9 * abs(K).max())


def test_controllability_rank_10_of_12_axial_rotation(platforms):
    # Zhou & Li (2012) Eq. (32): rank 10 < 12; the axial rotation mode is uncontrollable.
    _, pp = platforms
    rep = controllability(pp.system, 681 * RPM, n_modes=6, B_c=pp.loops.B_a)
    assert (rep.rank, rep.n_states) == (10, 12)
    assert len(rep.uncontrollable_modes) == 1
    assert rep.uncontrollable_modes[0].endswith("plate centre, rotation about z)")


def test_feedback_damps_five_modes_not_axial_rotation(platforms):
    # Table 4: control adds damping to w1-w5; w6 (axial rotation) keeps z = 0.00316.
    _, pp = platforms
    red, loops = _reduced(pp)
    before = damping_ratios(red, 681 * RPM)
    after = damping_ratios(closed_loop(red, loops, 200.0), 681 * RPM)
    # the six platform modes: oscillating, below 30 Hz (the next is a ~300 Hz local mode);
    # strong feedback may heavily damp local modes (z > 0.5, wd shifted), which are left out
    def six(md):
        keep = (md.frequencies_hz > 0) & (md.frequencies_hz < 30) & (md.damping_ratios < 0.5)
        assert keep.sum() == 6
        return md.frequencies_hz[keep], md.damping_ratios[keep]

    f0, z0 = six(before)
    f1, z1 = six(after)
    # velocity feedback moves the frequencies little: the full model's closed loop (dense,
    # 222 dofs) moves them by at most 6.3 % (w5, 15.60 -> 16.58 Hz); modes alone (24) gave
    # 0.1 % there, the basis with its residual vectors 4.9 % (16.37 Hz)
    np.testing.assert_allclose(f1, f0, rtol=0.07)
    gain = z1 / z0
    # the axial rotation mode (about 10 Hz) is the one unchanged
    unchanged = np.flatnonzero(np.isclose(gain, 1.0, rtol=1e-6))
    assert unchanged.size == 1
    assert 9.5 < f0[unchanged[0]] < 10.5
    assert np.sum(gain > 1.2) == 5


def test_gain_study_trend_fig16(platforms):
    # Fig. 16 / Fig. 11: the controlled steady Fx_out at the critical speed falls below a
    # third of the uncontrolled one and flattens at high gain. Us = 1.8 g cm.
    _, pp = platforms
    red, loops = _reduced(pp)
    W, Us = 681 * RPM, 1.8e-5
    amp = []
    for g in (0.0, 100.0, 200.0, 500.0):
        Y = harmonic_steady_state(closed_loop(red, loops, g), W, W,
                                  {"Fx": Us * W**2, "Fy": -1j * Us * W**2})
        amp.append(abs(Y[red.output_index("Fx_out")]))
    assert amp[2] < amp[0] / 3
    assert (amp[2] - amp[3]) < 0.5 * (amp[1] - amp[2]) * 3  # flattening: slope decreases
    assert amp[1] - amp[2] < amp[0] - amp[1]


def test_bad_segments_and_beams(platforms):
    fe, _ = platforms
    with pytest.raises(InputError, match="segment 6 does not exist"):
        piezo_platform(fe, segments=(2, 6))
    with pytest.raises(InputError, match="beam 4 does not exist"):
        piezo_platform(fe, beams=(4,))
    with pytest.raises(InputError, match="touches the clamped base"):
        piezo_platform(fe, segments=(5,))
    with pytest.raises(InputError, match="thickness"):
        piezo_platform(fe, sensor_thickness=-1e-4)


def test_rank_10_on_the_default_mesh_regression():
    # Regression: the direct K u = w^2 M u eigensolver lost the axial rotation mode's
    # orthogonality to the actuators on the 4-elements-per-segment mesh (modal input
    # 2e-5 instead of ~1e-11), which gave rank 12; the inverse formulation keeps 10.
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=4), _Wheel())
    pp = piezo_platform(fe)
    rep = controllability(pp.system, 681 * RPM, n_modes=6, B_c=pp.loops.B_a)
    assert rep.summary() == ("rank 10 of 12; uncontrollable: mode 3 (10.05 Hz, plate centre, "
                            "rotation about z)")
    assert rep.singular_values[9] > 1e8 * rep.singular_values[10]


def test_radial_impulse_excites_y_not_axial_fig14(platforms):
    # Fig. 14: Fx = 1 N for 1 ms at node 1, 3000 rpm: the gyroscopic coupling carries the
    # motion into y; the axial modes (w5, w6) stay unexcited (decoupled: Fz_out ~ 0).
    from wheeliso.control.laws.time_response import lti_response

    _, pp = platforms
    red, loops = _reduced(pp)
    t = np.arange(0.0, 2.0, 2.5e-4)
    pulse = (t < 1e-3 - 1e-4).astype(float)  # 4 zoh steps of 0.25 ms = 1 ms, exact
    r0 = lti_response(closed_loop(red, loops, 0.0), t, 3000 * RPM, u={"Fx": pulse})
    r1 = lti_response(closed_loop(red, loops, 200.0), t, 3000 * RPM, u={"Fx": pulse})
    fx, fy, fz = (abs(r0.output(k)).max() for k in ("Fx_out", "Fy_out", "Fz_out"))
    assert fy > 0.3 * fx and fz < 1e-9 * fx
    late = t > 1.5  # control increases the decay rate
    assert np.abs(r1.output("Fx_out")[late]).max() < np.abs(r0.output("Fx_out")[late]).max()
