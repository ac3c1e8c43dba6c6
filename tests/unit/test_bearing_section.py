"""``[wheel.bearing]``: the two-body wheel in design files, its errors and its round trip."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path

import pytest

from wheeliso import InputError
from wheeliso.cli import main
from wheeliso.io.designfile.config import load_design, parse_design, template_text
from wheeliso.io.designfile.provenance import resolved_design
from wheeliso.wheel import Bearing

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "zhou_li_2012_two_body.toml"
TABLE2 = {"radial_frequency_hz": 80.0, "axial_frequency_hz": 200.0,
          "rocking_frequency_hz": 120.0}


def _data(bearing: dict) -> dict:
    data = tomllib.loads(template_text())
    data["wheel"]["bearing"] = copy.deepcopy(bearing)
    return data


def test_rigid_mount_frequencies_fit_the_bearing():
    design, _ = parse_design(_data(TABLE2))
    fly = design.wheel.flywheel
    assert design.wheel.bearing == Bearing.from_rigid_mount(
        fly, radial_hz=80.0, axial_hz=200.0, rocking_hz=120.0)
    # k_r = mf (2 pi f_r)^2 with the template's mf = 4 kg (Table 1)
    assert design.wheel.bearing.radial_stiffness == pytest.approx(4.0 * (2 * math.pi * 80) ** 2)


def test_stiffness_and_explicit_damping():
    design, _ = parse_design(_data({
        "radial_stiffness_N_per_m": 1e6, "axial_stiffness_N_per_m": 6e6,
        "rocking_stiffness_N_m_per_rad": 1.2e4, "radial_damping_N_s_per_m": 80.0,
        "axial_damping_N_s_per_m": 200.0, "rocking_damping_N_m_s_per_rad": 0.6}))
    assert design.wheel.bearing == Bearing(1e6, 6e6, 1.2e4, 80.0, 200.0, 0.6)


def test_damping_ratio_sets_the_coefficients():
    design, _ = parse_design(_data({**TABLE2, "damping_ratio": 0.05}))
    b = design.wheel.bearing
    # c = 2 zeta sqrt(k m): 2 * 0.05 * sqrt(k_r * 4 kg)
    assert b.radial_damping == pytest.approx(2 * 0.05 * math.sqrt(b.radial_stiffness * 4.0))


def test_no_table_is_the_rigid_wheel():
    design, _ = parse_design(tomllib.loads(template_text()))
    assert design.wheel.bearing is None


@pytest.mark.parametrize("bearing, match", [
    ({**TABLE2, "radial_stiffness_N_per_m": 1e6, "axial_stiffness_N_per_m": 1e6,
      "rocking_stiffness_N_m_per_rad": 1e4}, r"either the three stiffness keys .* not both"),
    ({}, r"\[wheel\.bearing\] needs either the three stiffness keys .* got neither"),
    ({"radial_frequency_hz": 80.0}, r"wheel\.bearing\.radial_frequency_hz needs its two "
                                    r"companions: missing wheel\.bearing\.axial_frequency_hz"),
    ({**TABLE2, "rocking_hz": 1.0}, r"unknown key 'wheel\.bearing\.rocking_hz'; did you mean "
                                    r"'rocking_frequency_hz'"),
    ({**TABLE2, "radial_frequency_hz": -80.0}, r"wheel\.bearing\.radial_frequency_hz must be "
                                               r">= 1 Hz .*, got -80 Hz"),
    ({**TABLE2, "axial_frequency_hz": 2e4}, r"wheel\.bearing\.axial_frequency_hz must be "
                                            r">= 1 Hz and <= 10000 Hz"),
    ({**TABLE2, "damping_ratio": 1.0}, r"wheel\.bearing\.damping_ratio must be < 1"),
    ({**TABLE2, "damping_ratio": -0.1}, r"wheel\.bearing\.damping_ratio must be >= 0"),
    ({**TABLE2, "damping_ratio": 0.02, "radial_damping_N_s_per_m": 1.0,
      "axial_damping_N_s_per_m": 1.0, "rocking_damping_N_m_s_per_rad": 1.0},
     r"either wheel\.bearing\.damping_ratio or the three damping coefficients"),
    ({"radial_stiffness_N_per_m": 1e12, "axial_stiffness_N_per_m": 1e6,
      "rocking_stiffness_N_m_per_rad": 1e4},
     r"wheel\.bearing\.radial_stiffness_N_per_m = 1e\+12 gives the flywheel a rigid-mount "
     r"frequency of 7\.958e\+04 Hz; at most 10000 Hz"),
    ({**TABLE2, "rocking_frequency_hz": "120"}, r"wheel\.bearing\.rocking_frequency_hz must "
                                                r"be a number, got the string '120'"),
])
def test_bad_bearing_tables_name_the_key(bearing, match):
    with pytest.raises(InputError, match=match) as err:
        parse_design(_data(bearing))
    assert "\n" not in str(err.value)


def test_bearing_must_be_a_table():
    data = tomllib.loads(template_text())
    data["wheel"]["bearing"] = 80.0
    with pytest.raises(InputError, match=r"\[wheel\.bearing\] must be a table, got 80\.0"):
        parse_design(data)


@pytest.mark.parametrize("bearing", [TABLE2, {**TABLE2, "damping_ratio": 0.0}, {
    "radial_stiffness_N_per_m": 1.01e6, "axial_stiffness_N_per_m": 6.3e6,
    "rocking_stiffness_N_m_per_rad": 1.19e4}])
def test_resolved_design_reads_back_to_the_same_bearing(bearing):
    design, settings = parse_design(_data(bearing))
    resolved = resolved_design(design, settings)
    assert set(resolved["wheel"]["bearing"]) == {
        "radial_stiffness_N_per_m", "axial_stiffness_N_per_m", "rocking_stiffness_N_m_per_rad",
        "radial_damping_N_s_per_m", "axial_damping_N_s_per_m", "rocking_damping_N_m_s_per_rad"}
    assert parse_design(resolved) == (design, settings)


def test_example_file_is_the_papers_two_body_design():
    from wheeliso.papers.zhou_li_2012 import zhou_li_2012_two_body

    design, _ = load_design(EXAMPLE)
    assert design.wheel == zhou_li_2012_two_body().wheel


def test_cli_error_is_one_line(tmp_path, capsys):
    text = EXAMPLE.read_text().replace("rocking_frequency_hz = 120.0",
                                       "rocking_frequency_hz = 0.0")
    path = tmp_path / "design.toml"
    path.write_text(text)
    assert main(["analyze", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "wheel.bearing.rocking_frequency_hz must be >= 1 Hz" in err[0]
    assert not (tmp_path / "out").exists()


def test_control_with_a_two_body_wheel_is_refused():
    # the piezo platform recomputes C as Rayleigh damping (control/piezo/layers.py), which
    # would drop the bearing's damping: refused rather than silently wrong
    path = Path(__file__).resolve().parents[2] / "examples" / "zhou_li_2012_intelligent.toml"
    data = tomllib.loads(path.read_text())
    data["wheel"]["bearing"] = dict(TABLE2)
    with pytest.raises(InputError, match=r"\[control\] with a two-body wheel "
                                         r"\(\[wheel\.bearing\]\) is not supported yet"):
        parse_design(data)
