"""compare_laws on the paper's platform (2 elements per segment, a short study).

Sources: the velocity law's closed-loop sweep at the design speed against the study's
Table 4 (the same law; Ritz basis vs full FE model, eigenvalues agree to < 1e-6,
docs/control.md): 1e-4 relative; the steady Fx_out at the critical speed against the
study's full-model value (< 1e-5 on the Ritz basis): 1e-4 relative; the open loop
(gain 0) against the study's uncontrolled amplitude likewise.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.laws.lqg import LQGDesign
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.control.study.compare import (
    VelocityDesign,
    closed_loop_sweep,
    compare_laws,
    peak_actuator_voltage,
    steady_sweep,
)
from wheeliso.control.study.run import ActiveControlSettings, active_control_study
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.papers.zhou_li_2012 import zhou_li_2012
from wheeliso.units import rpm

FAST = ActiveControlSettings(imbalance_duration=2.0, harmonic_duration=2.0,
                             impulse_duration=1.0, gains=(0.0, 200.0))


@pytest.fixture(scope="module")
def result():
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), wheel)
    return active_control_study(fe, wheel, FAST)


def test_velocity_sweep_at_the_design_speed_reproduces_table4(result):
    sweep = closed_loop_sweep(result.modal_system, result.modal_loops,
                              VelocityFeedback(FAST.gain), [result.speed])
    f, z = sweep.frequencies_hz[0], sweep.damping[0]
    for row in result.damping:
        k = int(np.nanargmin(abs(f - row.eigenvalue_after_hz.imag)))
        assert f[k] == pytest.approx(row.eigenvalue_after_hz.imag, rel=1e-5)
        assert z[k] == pytest.approx(row.damping_after, rel=1e-4)


def test_velocity_row_and_open_loop_agree_with_the_study(result):
    wheel = zhou_li_2012().wheel
    speeds = rpm(np.array([300.0, 1500.0, 3000.0]))
    cmp = compare_laws(result, [VelocityDesign(FAST.gain), PPFDesign(gain=0.05)], speeds,
                       wheel)
    vel = cmp.law("velocity")
    steady = result.steady["static"]
    assert vel.Fx_out_at_critical_N == pytest.approx(steady.closed_loop["Fx_out"], rel=1e-4)
    fx0, _ = steady_sweep(result.modal_system, result.modal_loops, VelocityFeedback(0.0),
                          [result.speed], wheel)
    assert fx0[0] == pytest.approx(steady.open_loop["Fx_out"], rel=1e-4)
    assert vel.stable_over_speed_range and cmp.law("ppf").stable_over_speed_range
    # max_Va_V: the peak of the law's voltages over the speeds and the critical speed
    # (reusable on its own); likewise peak_Fx_out_N includes the resonance
    both = [*speeds, result.critical_piezo.speed]
    assert vel.max_Va_V == pytest.approx(peak_actuator_voltage(
        result.modal_system, result.modal_loops, vel.law, both, wheel), rel=1e-12)
    assert vel.peak_Fx_out_N == pytest.approx(steady_sweep(
        result.modal_system, result.modal_loops, vel.law, both, wheel)[0].max(), rel=1e-12)
    assert [r["law"] for r in cmp.rows()] == ["velocity", "ppf"]
    with pytest.raises(InputError, match="unique"):
        compare_laws(result, [VelocityDesign(), VelocityDesign()], speeds, wheel)


def test_ppf_beyond_the_static_limit_is_refused_naming_the_gain(result):
    with pytest.raises(InputError, match=r"control\.ppf\.gain = 0\.5 .*at most g ="):
        PPFDesign(gain=0.5).design(result.modal_system, result.modal_loops, result.speed)


@pytest.mark.parametrize("design, gains", [(PPFDesign(gain=0.05), (0.0, 0.5, 1.0)),
                                           (LQGDesign(), (0.0, 1.0))])
def test_study_runs_a_designed_law(design, gains):
    # [control] law = "ppf" | "lqg": the study's Table 4, records and gain study run the
    # law designed at the evaluation speed; its gain study scales the designed controller
    # (LQG: only 0 and 1 by default; half an LQG controller destabilises this plant)
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=1), wheel)
    s = replace(FAST, n_modes=12, gains=gains, law_design=design)
    res = active_control_study(fe, wheel, s)
    assert isinstance(res.law, OutputFeedback) and res.law.label == design.name
    # every controllable mode gains damping (w6, the axial rotation, is uncontrollable)
    for row in res.damping[:5]:
        assert row.damping_after > row.damping_before
    assert res.gain_study.Fx_out[-1] < res.gain_study.Fx_out[0]
