"""[control] law, [control.<law>] and [[control.compare]]: parsed, validated, never solved."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from wheeliso.control.laws.h2 import H2Design
from wheeliso.control.laws.lqg import LQGDesign
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.control.study.compare import VelocityDesign
from wheeliso.errors import InputError
from wheeliso.io.designfile.config import parse_design

ROOT = Path(__file__).resolve().parents[2]
LAWS = ROOT / "examples" / "zhou_li_2012_control_laws.toml"
INTELLIGENT = ROOT / "examples" / "zhou_li_2012_intelligent.toml"


def _data(path: Path = LAWS) -> dict:
    return tomllib.loads(path.read_text())


def test_example_parses_into_four_law_designs():
    design, _ = parse_design(_data())
    c = design.control
    assert c.law_design is None  # law = "velocity": the study as before
    assert [type(d) for d in c.compare] == [VelocityDesign, PPFDesign, LQGDesign, H2Design]
    assert c.compare[0].gain == 200.0 and c.compare[1].gain == 0.05
    assert c.compare[2].voltage_weight == 1e-4 and c.compare[2].sensor_noise == 1e-2


def test_existing_control_file_is_unchanged():
    design, _ = parse_design(_data(INTELLIGENT))
    assert design.control.law_design is None and design.control.compare == ()
    assert design.control.gains[-1] == 500.0


def test_study_law_ppf_takes_its_table_and_multiplier_gains():
    data = _data(INTELLIGENT)
    data["control"]["law"] = "ppf"
    data["control"].pop("gain_study_max")
    data["control"]["ppf"] = {"gain": 0.04, "mode": 3}
    design, _ = parse_design(data)
    assert design.control.law_design == PPFDesign(gain=0.04, mode=3)
    assert design.control.gains[-1] == 1.0  # multipliers of the designed controller


@pytest.mark.parametrize("edit, message", [
    (lambda c: c.update(law="lqr"), r"control\.law must be one of velocity, ppf, lqg, h2"),
    (lambda c: c.update(ppf={"gain": 0.1}), r"\[control\.ppf\] is given but control\.law"),
    (lambda c: c["compare"][1].update(gain=1.5),
     r"control\.compare\[1\]\.gain must be > 0 and <= 1 .*got 1\.5"),
    (lambda c: c["compare"][2].update(voltage_weight=1.0),
     r"unknown key 'control\.compare\[2\]\.voltage_weight'; did you mean "
     r"'voltage_weight_per_V2'"),
    (lambda c: c["compare"].append({"law": "velocity"}),  # its name: its law's
     r"^control\.compare\[4\]\.name = 'velocity' \(its law's, by default\) repeats the name "
     r"of control\.compare\[0\]; allowed: a label no other compared law has"),
    (lambda c: c["compare"].append({"law": "ppf", "name": c["compare"][2].get("name", "lqg")}),
     r"^control\.compare\[4\]\.name = 'lqg' repeats the name of control\.compare\[2\]; "),
    (lambda c: c["compare"].append({"gain": 3.0}),
     r"control\.compare\[4\]\.law must be one of velocity, ppf, lqg, h2, got nothing"),
    (lambda c: c["compare"][3].update(sensor_noise_V2_s=-1.0),
     r"control\.compare\[3\]\.sensor_noise_V2_s must be >= 1e-12"),
    (lambda c: c["compare"][1].update(mode=0), r"control\.compare\[1\]\.mode must be"),
    (lambda c: c.update(compare=[{"law": "velocity", "name": f"v{i}"} for i in range(9)]),
     r"at most MAX_COMPARED_LAWS = 8"),
])
def test_bad_law_input_is_one_line_naming_the_key(edit, message):
    data = _data()
    edit(data["control"])
    with pytest.raises(InputError, match=message) as err:
        parse_design(data)
    assert "\n" not in str(err.value)


def test_study_law_lqg_gain_study_is_open_loop_and_as_designed():
    data = _data(INTELLIGENT)
    data["control"]["law"] = "lqg"
    for key in ("gain_study_max", "gain_study_points"):
        data["control"].pop(key)
    design, _ = parse_design(data)
    assert isinstance(design.control.law_design, LQGDesign)
    assert design.control.gains == (0.0, 1.0)


def test_law_sections_read_back_from_the_resolved_design():
    from wheeliso.io.designfile.provenance import resolved_design

    data = _data()
    data["control"]["law"] = "ppf"
    data["control"]["ppf"] = {"gain": 0.04, "mode": 3, "damping_ratio": 0.2}
    data["control"]["compare"][2].update(n_modes=20, name="lqg20")
    data["control"]["compare"].append({"law": "ppf", "name": "ppf2", "frequency_hz": 11.0})
    design, settings = parse_design(data)
    assert parse_design(resolved_design(design, settings)) == (design, settings)
