"""Bad input gives an InputError that names the parameter, its value and what is allowed."""

from __future__ import annotations

import tomllib

import pytest

from wheeliso import ElasticSupport, InputError, RigidBody, Wheel, rpm
from wheeliso.io.designfile.config import parse_design, template_text


def _template() -> dict:
    return tomllib.loads(template_text())


@pytest.mark.parametrize("mass", [0.0, -1.0, float("nan")])
def test_non_positive_mass(mass):
    with pytest.raises(InputError, match=r"flywheel mass \[kg\] must be finite and > 0"):
        RigidBody(mass, (0.02, 0.02, 0.04), name="flywheel")


def test_inertia_triangle_inequality():
    with pytest.raises(InputError, match=r"base inertia .* violates the triangle inequality "
                                         r"Ix \+ Iy >= Iz"):
        RigidBody(2.0, (0.01, 0.01, 0.05), name="base")


def test_non_positive_stiffness():
    with pytest.raises(InputError, match=r"support stiffness kz \[N/m\] must be finite and > 0, "
                                         r"got -1"):
        ElasticSupport.proportional((1e4, 1e4, -1.0, 10.0, 10.0, 10.0), h_AS=0.0, h_AF=0.0,
                                    h_AO=0.05)


@pytest.mark.parametrize("rng", [(rpm(3600), rpm(3600)), (rpm(6000), rpm(3600))])
def test_empty_or_inverted_speed_range(paper_design, rng):
    with pytest.raises(InputError, match=r"speed_range must be increasing and non-empty"):
        Wheel(paper_design.wheel.flywheel, paper_design.wheel.base, speed_range=rng)


def test_mwa_cannot_reverse(paper_design):
    with pytest.raises(InputError, match=r"use kind = 'RWA'"):
        Wheel(paper_design.wheel.flywheel, paper_design.wheel.base,
              speed_range=(rpm(-3600), rpm(3600)))


def test_unknown_key_is_an_error():
    data = _template()
    data["wheel"]["colour"] = "blue"
    with pytest.raises(InputError, match=r"unknown key 'wheel\.colour'"):
        parse_design(data)


def test_wrong_units_are_caught_with_a_suggestion():
    data = _template()
    data["wheel"]["static_imbalance_kg_m"] = data["wheel"].pop("static_imbalance_g_cm")
    with pytest.raises(InputError, match=r"did you mean 'static_imbalance_g_cm'\? "
                                         r"\(units are part of the key\)"):
        parse_design(data)


def test_config_values_are_checked_with_their_key():
    data = _template()
    data["wheel"]["flywheel_inertia_kg_m2"] = [0.02, 0.02]
    with pytest.raises(InputError, match=r"wheel\.flywheel_inertia_kg_m2 must be a list of 3"):
        parse_design(data)
    data = _template()
    data["support"]["stiffness_N_per_m"] = [42816.0, 0.0, 46056.0]
    with pytest.raises(InputError, match=r"support\.stiffness_N_per_m\[1\] \(ky\) must be >= 1 N"):
        parse_design(data)
    data = _template()
    data["schema_version"] = 7
    with pytest.raises(InputError, match=r"schema_version must be 1"):
        parse_design(data)


def test_rwa_range_through_zero_is_accepted():
    data = _template()
    data["wheel"]["kind"] = "RWA"
    data["wheel"]["speed_range_rpm"] = [-3600.0, 3600.0]
    design, _ = parse_design(data)
    assert design.wheel.abs_speed_range == (0.0, pytest.approx(rpm(3600.0)))


def test_sweep_must_cover_the_working_range(paper_design):
    from wheeliso import analyze_design
    from wheeliso.io.designfile.config import AnalysisSettings

    with pytest.raises(InputError, match=r"campbell_max_rpm = 100 does not reach .* \(6000 rpm\)"):
        analyze_design(paper_design, AnalysisSettings(campbell_max_rpm=100.0))


def test_sweep_size_is_bounded():
    data = _template()
    data["analysis"]["n_speeds"] = 100_000_000
    with pytest.raises(InputError, match=r"analysis.n_speeds must be a whole number in "
                                         r"\[10, 20000\]"):
        parse_design(data)


def test_range_error_is_reported_in_the_keys_unit():
    data = _template()
    data["wheel"]["speed_range_rpm"] = [6000.0, 3600.0]
    with pytest.raises(InputError, match=r"got \[6000, 3600\] rpm"):
        parse_design(data)
    data = _template()
    data["wheel"]["static_imbalance_g_cm"] = -1.8
    with pytest.raises(InputError, match=r"wheel\.static_imbalance_g_cm must be >= 0 g cm "
                                         r".*, got -1\.8 g cm"):
        parse_design(data)
