"""Actuator voltage limits and the clipped run-up (control.limits, control.clipped).

Independent references: the exact response from rest of the second-order closed loop of
velocity feedback at constant speed (harmonic steady state plus the matrix-exponential
free response), the linear run-up of :func:`wheeliso.analysis.run_up.run_up` (exact
piecewise-LTI steps, another integrator) on the open-loop plant, and closed forms of the
saturation.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import zhou_li_2012
from wheeliso.analysis.run_up import run_up
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.limits.clipped import MAX_CLIPPED_SAMPLES, clipped_run_up
from wheeliso.control.limits.voltage import voltage_demand
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.control.piezo.materials import (
    PVDF,
    PZT_5A,
    PZT_5H,
    ZHOU_LI_2012,
    default_voltage_limit,
)
from wheeliso.control.study.basis import control_basis
from wheeliso.control.study.responses import harmonic_signals, input_amplitudes
from wheeliso.disturbance import Imbalance, SpeedProfile, imbalance_phasor
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.units import rpm, to_rpm

WHEEL = zhou_li_2012().wheel
IMB = [Imbalance("combined")]
#: a short run through the laminated platform's critical speed (681 rpm at 2 elements per
#: segment, tests/control/test_study.py)
RAMP = SpeedProfile.ramp(rpm(660.0), rpm(700.0), 0.4)


@pytest.fixture(scope="module")
def plant():
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), WHEEL)
    pp = piezo_platform(fe)
    return control_basis(pp.system, pp.loops, 12)


def test_default_limit_is_the_derated_coercive_field_times_the_layer():
    # CTS 3195STD: Ec = 14.9 kV/cm; working field 0.5 MV/m (a third of Ec, derating 0.336)
    assert PZT_5A.coercive_field == pytest.approx(1.49e6)
    assert PZT_5A.derating == pytest.approx(0.5 / 1.49)
    assert PZT_5H.derating == pytest.approx(0.3 / 0.8)
    # 0.5 MV/m x 0.25 mm = 125 V (the paper's layer, Table 1)
    assert default_voltage_limit(ZHOU_LI_2012, 2.5e-4) == pytest.approx(125.0)
    # PVDF: the manufacturer's 30 V/um operating field, no coercive field given
    assert default_voltage_limit(PVDF, 1e-5) == pytest.approx(300.0)
    assert PVDF.derating is None


def test_voltage_demand_single_loop_closed_form(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    W = rpm(683.0)
    d = voltage_demand(red, loops, law, WHEEL, IMB, [W], 125.0)
    # independent: Va = Gc Vs and Vs = S_v q' with q' = i W q of the steady response of
    # the second-order closed loop (Eq. 25) to the imbalance phasor at omega = W
    cl = law.second_order(red, loops)
    from wheeliso.analysis.response import harmonic_response
    from wheeliso.disturbance import imbalance_phasor

    F = imbalance_phasor(WHEEL, [W], case="combined")
    q = harmonic_response(cl, [W], F, frequencies=[W]).dofs[0]
    va = 200.0 * np.abs(loops.S_v @ (1j * W * q))
    np.testing.assert_allclose(d.voltages[0], va, rtol=1e-9)
    assert d.margin == pytest.approx(125.0 / va.max())
    # the demand of the open loop is zero: no voltage without feedback
    d0 = voltage_demand(red, loops, law.with_gain(0.0), WHEEL, IMB, [W], 125.0)
    assert d0.peak == 0.0 and d0.margin == float("inf")


def test_voltage_demand_takes_the_worst_disturbance_not_the_sum(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    W = [rpm(683.0)]
    one = voltage_demand(red, loops, law, WHEEL, [Imbalance("static")], W, 1.0)
    both = voltage_demand(red, loops, law, WHEEL, [Imbalance("static")] * 2, W, 1.0)
    np.testing.assert_allclose(both.voltages, one.voltages, rtol=1e-12)


def test_clipped_tends_to_the_linear_response_when_the_limit_is_far(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    W = rpm(683.0)
    steady = SpeedProfile.ramp(W, W, 0.4)  # constant speed: an exact reference exists
    sim = clipped_run_up(red, loops, law, WHEEL, IMB, steady, 1e9, initial="rest")
    # independent: the exact response from rest of the second-order closed loop (Eq. 25)
    # at constant speed, harmonic steady state plus the matrix-exponential free response
    closed = law.close(red, loops, W)
    amps = input_amplitudes(red, imbalance_phasor(WHEEL, W, case="combined")[0])
    fx = harmonic_signals(closed, sim.times, W, amps)["Fx_out"]
    np.testing.assert_allclose(sim.output("Fx_out"), fx, atol=1e-5 * np.abs(fx).max())
    np.testing.assert_allclose(sim.clipped, sim.linear, rtol=0, atol=1e-12)
    assert sim.saturated_fraction == 0.0
    va = harmonic_signals(closed, sim.times, W, amps)[f"Va_{loops.names[0]}"]
    np.testing.assert_allclose(sim.va_linear[:, 0], va, atol=1e-5 * np.abs(va).max())


def test_clipped_tends_to_the_open_loop_when_the_limit_goes_to_zero(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    sim = clipped_run_up(red, loops, law, WHEEL, IMB, RAMP, 1e-9, initial="rest")
    ref = run_up(red, WHEEL, IMB, RAMP, initial="rest")  # the plant, no actuator voltage
    fx = ref.outputs[:, ref.output_names.index("Fx_out")]
    np.testing.assert_allclose(sim.output("Fx_out"), fx, atol=2e-3 * np.abs(fx).max())
    assert np.abs(sim.va_applied).max() <= 1e-9


def test_clipping_bounds_the_voltage_keeps_dissipating_and_costs_isolation(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    lin = voltage_demand(red, loops, law, WHEEL, IMB, [rpm(683.0)], 1.0).peak
    limit = 0.3 * lin
    sim = clipped_run_up(red, loops, law, WHEEL, IMB, RAMP, limit)
    assert np.abs(sim.va_applied).max() <= limit * (1 + 1e-12)
    assert sim.saturated_fraction > 0.1
    # the applied voltage is the commanded one where it is within the limit
    inside = np.abs(sim.va_commanded) <= limit
    np.testing.assert_array_equal(sim.va_applied[inside], sim.va_commanded[inside])
    # energy: collocated velocity feedback only takes energy out, clipped or not
    # (sat(Va) has the sign of Va), and clipped it takes out less
    assert np.all(sim.work_linear < 0) and np.all(sim.work_clipped < 0)
    assert abs(sim.work_clipped.sum()) < abs(sim.work_linear.sum())
    # less damping: the transmitted force is larger than with unlimited actuators
    assert sim.peak("Fx_out") > 1.05 * sim.peak("Fx_out", clipped=False)


def test_clipped_run_up_bounds_and_errors(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    long = SpeedProfile.ramp(rpm(600.0), rpm(6000.0), 300.0)
    with pytest.raises(InputError, match="MAX_CLIPPED_SAMPLES"):
        clipped_run_up(red, loops, law, WHEEL, IMB, long, 10.0)
    # the bound docs/input.md states for it
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "input.md").read_text("utf-8")
    (row,) = [ln for ln in doc.splitlines() if "`MAX_CLIPPED_SAMPLES`" in ln]
    stated = re.search(r"<= ([0-9 ]+) samples", row)
    assert stated is not None and int(stated.group(1).replace(" ", "")) == MAX_CLIPPED_SAMPLES
    with pytest.raises(InputError, match="limit"):
        clipped_run_up(red, loops, law, WHEEL, IMB, RAMP, -1.0)
    with pytest.raises(InputError, match="initial"):
        clipped_run_up(red, loops, law, WHEEL, IMB, RAMP, 1.0, initial="hot")


def test_plots_delegate(plant):
    red, loops = plant
    law = VelocityFeedback(200.0)
    d = voltage_demand(red, loops, law, WHEEL, IMB, np.linspace(rpm(600), rpm(800), 5), 125.0)
    ax = d.plot()
    (line, _) = ax.get_lines()
    np.testing.assert_allclose(line.get_ydata(), d.voltages.max(axis=1))
    # the title says the verdict in words and numbers, from the demand's own peak
    verdict = ("within the limit" if d.peak <= 125.0 else "over the limit")
    assert verdict in ax.get_title() and f"peak {d.peak:.4g} V" in ax.get_title()
    assert f"at {abs(float(to_rpm(d.peak_speed))):.0f} rpm" in ax.get_title()
    assert f"(limit / peak {125.0 / d.peak:.3g})" in ax.get_title()
    low = voltage_demand(red, loops, law, WHEEL, IMB, [rpm(683.0)], 0.5 * d.peak)
    assert "> limit" in low.plot().get_title()
    sim = clipped_run_up(red, loops, law, WHEEL, IMB, RAMP, 0.3 * d.peak)
    fig = sim.plot()
    assert len(fig.axes) >= 2
