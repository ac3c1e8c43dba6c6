"""Imbalance response versus closed forms and statics."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import ElasticSupport, imbalance_response, reduced_model, rpm
from wheeliso.analysis.response import rotating_components
from wheeliso.errors import InputError

KX, KZ, KA, KG = 42816.0, 46056.0, 112.0, 208.0


def test_decoupled_translation_transmissibility(paper_design):
    # h1 = 0: radial translation is a single-dof oscillator m x'' + c x' + k x = Us W^2 e^{iWt};
    # transmitted force (k + i W c) X (closed form)
    sup = ElasticSupport.proportional((KX, KX, KZ, KA, KA, KG), h_AS=-0.02, h_AF=0.02,
                                      h_AO=0.055, beta=2e-4)
    wheel = paper_design.wheel.with_imbalance(dynamic=0.0)
    sys = reduced_model(wheel, sup)
    W = rpm(np.array([300.0, 800.0, 1000.0, 5000.0]))
    m, c = wheel.mass, 2e-4 * KX
    X = wheel.static_imbalance * W**2 / (KX + 1j * W * c - m * W**2)
    resp = imbalance_response(sys, wheel, W, case="static")
    np.testing.assert_allclose(resp.amplitude("Fx_out"), np.abs((KX + 1j * W * c) * X),
                               rtol=1e-10)
    np.testing.assert_allclose(resp.amplitude("Fy_out"), resp.amplitude("Fx_out"), rtol=1e-12)


def test_quasi_static_limit_transmits_the_load(paper_design, paper_system):
    # at very low speed the support transmits the load as in statics: Fx_out = Fx and
    # My_out = (hAF + hAO) Fx (moment of the force about O, Eq. 8 as r x F)
    W = rpm(np.array([1.0]))
    resp = imbalance_response(paper_system, paper_design.wheel, W, case="static")
    fx = resp.input("Fx")[0]
    assert resp.output("Fx_out")[0] == pytest.approx(fx, rel=1e-5)
    assert resp.output("My_out")[0] == pytest.approx((0.02 + 0.055) * fx, rel=1e-5)
    dyn = imbalance_response(paper_system, paper_design.wheel, W, case="dynamic")
    assert dyn.output("Mx_out")[0] == pytest.approx(dyn.input("Tx")[0], rel=1e-5)
    # pure torque: no force in statics; the inertial part grows as (W / w_n)^2 ~ 1e-5
    assert abs(dyn.output("Fx_out")[0]) * 0.075 < 1e-4 * abs(dyn.input("Tx")[0])


def test_rotating_load_gives_forward_rotating_output(paper_design, paper_system):
    # an axisymmetric system answers a forward-rotating load with a forward-rotating
    # output: the backward component vanishes and the magnitude is constant
    resp = imbalance_response(paper_system, paper_design.wheel, rpm(np.array([500.0, 4000.0])))
    fwd, bwd = rotating_components(resp.output("Fx_out"), resp.output("Fy_out"))
    np.testing.assert_allclose(bwd, 0.0, atol=1e-12 * fwd.max())
    np.testing.assert_allclose(resp.resultant("Fx_out", "Fy_out"), resp.amplitude("Fx_out"),
                               rtol=1e-12)


def test_rotating_components_of_a_line_orbit():
    # x = cos(wt), y = 0: half forward, half backward (textbook decomposition)
    fwd, bwd = rotating_components(1.0, 0.0)
    assert fwd == pytest.approx(0.5) and bwd == pytest.approx(0.5)


def test_combined_response_superposes_with_phases(paper_design, paper_system):
    from dataclasses import replace

    wheel = replace(paper_design.wheel, static_phase=0.3, dynamic_phase=2.0)
    W = rpm(np.linspace(100.0, 6000.0, 7))
    s = imbalance_response(paper_system, wheel, W, case="static")
    d = imbalance_response(paper_system, wheel, W, case="dynamic")
    both = imbalance_response(paper_system, wheel, W, case="combined")
    np.testing.assert_allclose(both.outputs, s.outputs + d.outputs, rtol=1e-12, atol=1e-15)
    # a phase rotates the phasor: |.| unchanged, angle shifted by the phase
    w0 = imbalance_response(paper_system, paper_design.wheel, W, case="static")
    np.testing.assert_allclose(s.outputs, w0.outputs * np.exp(0.3j), rtol=1e-12, atol=1e-15)


def test_an_unknown_name_lists_the_outputs_and_the_inputs(paper_design, paper_system):
    # amplitude() reads an output or an input: the error names both lists, each by kind
    resp = imbalance_response(paper_system, paper_design.wheel, rpm(np.array([1000.0])),
                              case="static")
    with pytest.raises(InputError) as err:
        resp.amplitude("Fq")
    msg = str(err.value)
    assert "'Fq'" in msg and "\n" not in msg
    outputs, inputs = msg.split("outputs: ")[1].split("; inputs: ")
    assert outputs.split(", ") == list(resp.output_names)
    assert inputs.split(", ") == list(resp.input_names)
