"""The Disturbance protocol: harmonics, their rotation sense, validation, excitation.

Convention (wheeliso.disturbance.base): a harmonic of order h with phasor F contributes
u(t) = Re(F e^{i h W t}); the planar part a+ = (Fx + i Fy) / 2 turns with exp(i h W t).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest
from numpy.typing import ArrayLike

from wheeliso import (
    Harmonic,
    Imbalance,
    InputError,
    Wheel,
    analyze_design,
    campbell,
    critical_speeds,
    disturbance_response,
    rpm,
)
from wheeliso.disturbance import IMBALANCES, check_disturbances


@dataclass(frozen=True)
class Rotating:
    """Radial force (F, -i F) at order ``order``: the imbalance pattern, any order."""

    order: float
    name: str = "rotating"
    description: str = "rotating radial force"

    def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
        n = np.atleast_1d(np.asarray(speeds)).size
        return (Harmonic(self.order, {"Fx": np.ones(n, complex), "Fy": np.full(n, -1j)}),)


def _turning(order: float, speed: float) -> float:
    """Sign of the angular velocity of (Fx, Fy)(t) = Re((1, -i) e^{i h W t}) at t = 0+,
    times the sign of the spin: +1 with the spin, -1 against it."""
    t = np.array([0.0, 1e-4])
    fx = np.real(np.exp(1j * order * speed * t))
    fy = np.real(-1j * np.exp(1j * order * speed * t))
    dangle = np.arctan2(fy[1], fx[1]) - np.arctan2(fy[0], fx[0])
    return float(np.sign(dangle) * np.sign(speed))


@pytest.mark.parametrize("order, speed", [(1.0, 50.0), (1.0, -50.0), (-1.0, 50.0),
                                          (-2.5, -50.0), (0.5, 50.0)])
def test_rotation_sense_follows_the_sign_of_the_order(paper_design, order, speed):
    # time history: the pattern (1, -i) turns with the spin for h > 0, against for h < 0
    assert _turning(order, speed) == np.sign(order)
    parts = Rotating(order).harmonics(paper_design.wheel, [speed])[0].components(0)
    assert parts["co-rotating"] == (order > 0) and parts["counter-rotating"] == (order < 0)
    assert not parts["axial_force"] and not parts["axial_torque"]


def test_counter_rotating_load_excites_the_backward_whirl_only(paper_design, paper_system):
    # h = -1: a radial load turning against the spin at the spin frequency drives the
    # crossings of the backward branches with omega = |W|, none of the forward ones
    diagram = campbell(paper_system, rpm(np.linspace(0.0, 6600.0, 331)))
    crit = critical_speeds(paper_system, diagram)
    back = [c for c in crit if c.mode_type == "backward"]
    fwd = [c for c in crit if c.mode_type == "forward"]
    assert back and fwd
    wheel = paper_design.wheel
    assert all(c.excited_by(Rotating(-1.0), wheel) for c in back)
    assert not any(c.excited_by(Rotating(-1.0), wheel) for c in fwd)
    assert all(c.excited_by(Rotating(1.0), wheel) for c in fwd)
    # a whole order of 2 is another line: nothing of order 1 is excited by it
    assert not any(c.excited_by(Rotating(2.0), wheel) for c in crit)
    # the imbalance: exactly the forward crossings (the rule of excited_by_imbalance)
    for c in crit:
        assert c.excited_by(Imbalance(), wheel) == c.excited_by_imbalance
    # no imbalance at all excites nothing
    calm = replace(wheel, static_imbalance=0.0, dynamic_imbalance=0.0)
    assert not any(c.excited_by(Imbalance(), calm) for c in crit)


def test_imbalances_are_the_three_cases_in_report_order():
    assert [d.name for d in IMBALANCES] == ["static", "dynamic", "combined"]
    assert [d.description for d in IMBALANCES] == [
        "static imbalance", "dynamic imbalance", "combined imbalance"]


@pytest.mark.parametrize("make, words", [
    (lambda: Imbalance("both"), ["'both'", "static", "dynamic", "combined"]),
    (lambda: Harmonic(0.0, {}), ["order", "0.0", "non-zero"]),
    (lambda: Harmonic(np.inf, {}), ["order", "inf"]),
    (lambda: Harmonic(1.0, {"Fx": np.ones(3), "Fy": np.ones(2)}), ["(2,)", "(3,)"]),
    (lambda: Harmonic(1.0, {"Fx": [np.nan]}), ["finite"]),
    (lambda: check_disturbances([Imbalance("static"), Imbalance("static")]),
     ["unique", "'static'"]),
    (lambda: check_disturbances([object()]), ["harmonics(wheel, speeds)", "object"]),
])
def test_bad_disturbances_are_refused_by_name(make, words):
    with pytest.raises(InputError) as err:
        make()
    for word in words:
        assert word in str(err.value)


def test_analysis_refuses_duplicate_disturbance_names(paper_design):
    design = replace(paper_design, disturbances=(Imbalance("static"), Rotating(1.0, "static")))
    with pytest.raises(InputError, match="unique"):
        analyze_design(design)


def test_response_errors_name_the_input_and_the_order(paper_design, paper_system):
    @dataclass(frozen=True)
    class Elsewhere:
        name: str = "elsewhere"
        description: str = "a load on an input the model lacks"

        def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
            return (Harmonic(1.0, {"Fq": np.ones(np.size(speeds), complex)}),)

    with pytest.raises(InputError, match="'Fq'.*Fx"):
        disturbance_response(paper_system, paper_design.wheel, Elsewhere(), [1.0, 2.0])
    resp = disturbance_response(paper_system, paper_design.wheel, Rotating(1.0), [1.0, 2.0])
    with pytest.raises(InputError, match="3.5.*available: 1"):
        resp.harmonic(3.5)


def test_plot_delegates_and_returns_the_axes(paper_design, paper_system):
    W = rpm(np.linspace(100.0, 6000.0, 20))
    resp = disturbance_response(paper_system, paper_design.wheel, Imbalance("static"), W)
    ax = resp.plot()
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    # the drawn Fx_out is the response's amplitude against speed in rpm
    np.testing.assert_allclose(lines["force Fx at O"].get_ydata(), resp.amplitude("Fx_out"))
    np.testing.assert_allclose(lines["force Fx at O"].get_xdata(), np.linspace(100.0, 6000.0, 20))
