"""Functions that take spin speeds take them in rad/s (``speeds=``) or in rpm
(``speeds_rpm=``), exactly one; a rad/s speed no reaction wheel reaches is warned about.
The expected conversions are the definition 1 rpm = 2 pi / 60 rad/s, written out here."""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest

from wheeliso import (
    SpeedProfile,
    campbell,
    disturbance_response,
    harmonic_response,
    imbalance_response,
    modal,
)
from wheeliso.control.study.compare import compare_laws
from wheeliso.disturbance import Imbalance
from wheeliso.errors import InputError

RPM = np.array([0.0, 1000.0, 2500.0, 6000.0])
RAD_S = RPM * 2.0 * math.pi / 60.0


def test_rpm_keywords_give_the_rad_s_results(paper_design, paper_system):
    wheel = paper_design.wheel
    a, b = campbell(paper_system, speeds_rpm=RPM), campbell(paper_system, RAD_S)
    np.testing.assert_array_equal(a.speeds, b.speeds)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
    assert modal(paper_system, speed_rpm=3000.0).speed == 3000.0 * 2.0 * math.pi / 60.0
    assert modal(paper_system).speed == 0.0  # neither: at rest, as before
    r = imbalance_response(paper_system, wheel, speeds_rpm=RPM)
    np.testing.assert_array_equal(r.speeds, RAD_S)
    np.testing.assert_array_equal(r.amplitude("Fx_out"),
                                  imbalance_response(paper_system, wheel, RAD_S)
                                  .amplitude("Fx_out"))
    d = disturbance_response(paper_system, wheel, Imbalance("static"), speeds_rpm=RPM)
    np.testing.assert_array_equal(d.speeds, RAD_S)
    forcing = np.ones((RPM.size, paper_system.n_inputs))
    h = harmonic_response(paper_system, speeds_rpm=RPM, forcing=forcing)
    np.testing.assert_array_equal(h.speeds, RAD_S)
    p = SpeedProfile.ramp(from_speed_rpm=0.0, to_speed_rpm=6000.0, duration=10.0)
    assert p.speeds == (0.0, 6000.0 * 2.0 * math.pi / 60.0)
    assert SpeedProfile.ramp(0.0, 100.0, 10.0).speeds == (0.0, 100.0)  # rad/s, positional
    q = SpeedProfile.from_rpm([0.0, 5.0, 10.0], [0.0, 3000.0, -600.0])
    assert q.times == (0.0, 5.0, 10.0)
    assert q.speeds == (0.0, 3000.0 * 2.0 * math.pi / 60.0, -600.0 * 2.0 * math.pi / 60.0)


def _calls(paper_design, paper_system):
    wheel, f = paper_design.wheel, np.ones((RPM.size, paper_system.n_inputs))
    return {
        "campbell": lambda **k: campbell(paper_system, **k),
        "harmonic_response": lambda **k: harmonic_response(paper_system, forcing=f, **k),
        "disturbance_response": lambda **k: disturbance_response(
            paper_system, wheel, Imbalance("static"), **k),
        "imbalance_response": lambda **k: imbalance_response(paper_system, wheel, **k),
        "compare_laws": lambda **k: compare_laws(None, (), wheel=wheel, **k),  # type: ignore[arg-type]
    }


@pytest.mark.parametrize("name", ["campbell", "harmonic_response", "disturbance_response",
                                  "imbalance_response", "compare_laws"])
def test_both_units_or_neither_is_one_line_error(paper_design, paper_system, name):
    call = _calls(paper_design, paper_system)[name]
    for kwargs, said in (({"speeds": RAD_S, "speeds_rpm": RPM}, "not both"), ({}, "neither")):
        with pytest.raises(InputError) as err:
            call(**kwargs)
        text = str(err.value)
        assert text.startswith(f"{name}: give speeds= [rad/s] or speeds_rpm= [rpm]")
        assert said in text and "\n" not in text
    with pytest.raises(InputError, match="modal: give speed= .* not both"):
        modal(paper_system, 1.0, speed_rpm=1.0)
    with pytest.raises(InputError, match="from_speed= .* from_speed_rpm= .* not both"):
        SpeedProfile.ramp(0.0, 1.0, 1.0, from_speed_rpm=0.0)


def test_rpm_passed_as_rad_s_is_warned_about(paper_system, caplog):
    # 6000 "rad/s" meant as rpm is 57,296 rpm: the warning names the rpm keyword
    with caplog.at_level(logging.WARNING, logger="wheeliso"):
        campbell(paper_system, np.linspace(0.0, 6000.0, 31))
    (rec,) = [r for r in caplog.records if r.levelno == logging.WARNING]
    assert "campbell: speeds reach 6000 rad/s (57,296 rpm)" in rec.getMessage()
    assert "pass speeds_rpm= instead" in rec.getMessage()
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="wheeliso"):
        campbell(paper_system, speeds_rpm=np.linspace(0.0, 6000.0, 31))  # rpm: no warning
        campbell(paper_system, RAD_S)  # the paper's 6000 rpm in rad/s: 628 rad/s
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


def test_active_control_settings_take_rpm_speeds():
    from wheeliso.control.study.settings import ActiveControlSettings

    s = ActiveControlSettings.from_rpm(speed_rpm=681.0, impulse_speed_rpm=3000.0,
                                       clipped_speeds_rpm=(600.0, 750.0), gain=100.0)
    k = 2.0 * math.pi / 60.0
    assert (s.speed, s.impulse_speed, s.clipped_speeds, s.gain) == (
        681.0 * k, 3000.0 * k, (600.0 * k, 750.0 * k), 100.0)
    with pytest.raises(InputError, match=r"ActiveControlSettings.from_rpm: give speed= "
                                         r"\[rad/s\] or speed_rpm= \[rpm\], not both"):
        ActiveControlSettings.from_rpm(speed=71.3, speed_rpm=681.0)


def test_a_fast_design_file_is_not_taken_for_rpm_by_mistake(paper_design, paper_system,
                                                              caplog):
    """A design's speeds come from its rpm keys, so a flywheel at 20,000-30,000 rpm
    (above the 2000 rad/s warning threshold) analyses without the warning meant for rad/s
    typed as rpm; the same speeds given by hand to the API still warn."""
    from dataclasses import replace

    from wheeliso import analyze_design, campbell
    from wheeliso.units import SUSPECT_RAD_S, rpm

    fast = replace(paper_design, reference=None,
                   wheel=replace(paper_design.wheel, speed_range=(rpm(20000), rpm(30000))))
    assert rpm(30000) > SUSPECT_RAD_S
    with caplog.at_level(logging.WARNING, logger="wheeliso"):
        analyze_design(fast)
    assert not [r for r in caplog.records if r.name == "wheeliso.units"]
    with caplog.at_level(logging.WARNING, logger="wheeliso"):
        campbell(paper_system, speeds=np.array([0.0, rpm(30000)]))
    assert [r for r in caplog.records if r.name == "wheeliso.units"]
