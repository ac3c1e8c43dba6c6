"""The detuned case: the excitation a given offset above w2, checked independently.

The steady amplitude is re-computed here by a direct complex solve of the assembled FE
matrices, ``(K - w^2 M + i w (C + W G1 + C_c)) q = B u`` with ``w = W`` (imbalance) and
``C_c = -Gc B_a S_v`` (independent loops, Eq. 25), and ``Fx_out = (Cd + i w Cv - w^2 Ca) q``
written out in the test; the detuned speed is checked on the full system's eigenvalue
near the excitation (shift-invert, not the study's Ritz basis).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from wheeliso.control import active_control_study
from wheeliso.control.study.detuned import detuned_case
from wheeliso.control.study.run import ActiveControlSettings
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.papers.zhou_li_2012 import zhou_li_2012

OFFSET_HZ = 0.08  # any offset of a few half-bandwidths (z f ~ 0.033 Hz here)
FAST = ActiveControlSettings(n_modes=12, imbalance_duration=2.0, harmonic_duration=2.0,
                             impulse_duration=1.0, gains=(0.0, 200.0, 500.0),
                             detuning_hz=OFFSET_HZ)


@pytest.fixture(scope="module")
def result():
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), wheel)
    return active_control_study(fe, wheel, FAST)


def _fx_direct(result, gain: float) -> float:
    """|Fx_out| by a direct complex solve of the full matrices (written out here)."""
    d = result.detuned
    sys, loops = result.platform.system, result.platform.loops
    W = d.speed
    wheel = zhou_li_2012().wheel
    F = wheel.static_imbalance * W**2  # Us W^2 [N]
    u = np.zeros(len(sys.inputs), dtype=complex)
    # the rotating force: Fx = F e^{iWt}, Fy = F e^{i(Wt - pi/2)} for a positive spin
    u[sys.inputs.index("Fx")] = F
    u[sys.inputs.index("Fy")] = -1j * F
    C = sys.C + W * sys.G1 - gain * loops.B_a @ loops.S_v
    q = np.linalg.solve(sys.K - W**2 * sys.M + 1j * W * C, sys.B @ u)
    i = sys.outputs.index("Fx_out")
    return float(abs((sys.Cd[i] + 1j * W * sys.Cv[i] - W**2 * sys.Ca[i]) @ q))


def test_detuned_steady_amplitude_matches_a_direct_solve(result):
    d = result.detuned
    assert d is not None and d.offset_hz == OFFSET_HZ
    # same complex solve in double precision: only rounding separates the two
    assert d.steady.open_loop["Fx_out"] == pytest.approx(_fx_direct(result, 0.0), rel=1e-8)
    assert d.steady.closed_loop["Fx_out"] == pytest.approx(_fx_direct(result, 200.0),
                                                           rel=1e-8)
    assert d.gain_study.Fx_out[-1] == pytest.approx(_fx_direct(result, 500.0), rel=1e-8)


def test_detuned_speed_puts_the_excitation_offset_above_w2_of_the_full_model(result):
    d = result.detuned
    sys = result.platform.system.dense()
    n = sys.n_dofs
    W = d.speed
    Minv = np.linalg.inv(sys.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-Minv @ sys.K, -Minv @ (sys.C + W * sys.G1)]])
    lam = sla.eigvals(A)
    f = np.abs(lam.imag) / (2 * np.pi)
    f_w2 = f[np.argmin(np.abs(f - d.w2_hz))]
    assert f_w2 == pytest.approx(d.w2_hz, abs=1e-6)  # Ritz basis vs full model
    assert W / (2 * np.pi) - f_w2 == pytest.approx(OFFSET_HZ, abs=1e-6)
    # a few half-bandwidths off resonance: the amplitude falls well below the peak
    assert 1.5 < d.half_bandwidths < 4.0
    peak = result.steady["static"].open_loop["Fx_out"]
    # single mode: |H(off)|/|H(peak)| ~ 1/sqrt(1 + (offset / (z f))^2) (+- the other modes)
    ratio = d.steady.open_loop["Fx_out"] / peak
    assert ratio == pytest.approx(1.0 / np.sqrt(1.0 + d.half_bandwidths**2), rel=0.15)


def test_zero_offset_is_the_critical_speed(result):
    d0 = detuned_case(result, zhou_li_2012().wheel, 0.0)
    assert d0.speed == pytest.approx(result.critical_piezo.speed, rel=1e-6)


def test_bad_offset_is_refused(result):
    with pytest.raises(InputError, match="offset_hz"):
        detuned_case(result, zhou_li_2012().wheel, float("nan"))
    with pytest.raises(InputError, match="detuning_hz"):
        ActiveControlSettings(detuning_hz=float("inf"))
