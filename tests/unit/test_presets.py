"""Wheel presets: every shipped number against its source, selection, override, errors.

Independent routes for the numbers: ``docs/notes/basilisk_presets.csv`` and
``docs/notes/masterson_harmonics.csv`` (the research notes' transcriptions, with the
source file, commit and line of each value; docs/notes/wheel-presets-research.md), the
paper's printed values in ``wheeliso.papers.zhou_li_2012.printed``, and closed-form
unit conversions written out here (1 g cm = 1e-5 kg m, 1 g cm^2 = 1e-7 kg m^2,
C [kg m] = C [N/rpm^2] (60 / (2 pi))^2).
"""

from __future__ import annotations

import copy
import csv
import math
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest

from wheeliso import InputError, zhou_li_2012
from wheeliso.disturbance import IMBALANCES, HarmonicTable
from wheeliso.io.designfile.config import parse_design, template_text
from wheeliso.io.designfile.presets import NEEDED_WHEEL_KEYS, _parse, preset, presets
from wheeliso.io.designfile.provenance import resolved_design
from wheeliso.papers.zhou_li_2012 import paper_wheel
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.units import rpm

ROOT = Path(__file__).resolve().parents[2]
NOTES = ROOT / "docs" / "notes"
RPM2_TO_KG_M = (60.0 / (2.0 * math.pi)) ** 2  # C [kg m] per C [N/rpm^2]
# The paper's wheel mass properties, for presets that do not give them.
MASS = {"flywheel_mass_kg": 4.0, "flywheel_inertia_kg_m2": [0.021, 0.021, 0.040],
        "base_mass_kg": 2.0, "base_inertia_kg_m2": [0.014, 0.014, 0.020]}


def _basilisk() -> dict[str, dict[str, str]]:
    with (NOTES / "basilisk_presets.csv").open(encoding="utf-8") as fh:
        return {row["name"]: row for row in csv.DictReader(fh)}


def _design(wheel: dict, **extra) -> dict:
    """The built-in design file with ``wheel`` as its [wheel] table."""
    data = tomllib.loads(template_text())
    data.pop("reference")  # not the paper's wheel any more
    data["wheel"] = copy.deepcopy(wheel)
    data.update(extra)
    return data


# --- what is shipped --------------------------------------------------------------------

def test_the_shipped_presets():
    names = set(presets())
    honeywell = {f"honeywell_{m}_{h}nms" for m, hs in (("hr16", (100, 75, 50)), (
        "hr14", (75, 50, 25)), ("hr12", (50, 25, 12))) for h in hs}
    assert names == {"zhou_li_2012_mwa", "zhou_li_2012_rwa", "ithaco_e_wheel", *honeywell}
    # Basilisk's BCT_RWP015 and NanoAvionics_RW0 imbalances are "# Guestimate" in the
    # source (research notes): not shipped
    assert not [n for n in names if "bct" in n or "nano" in n]
    assert {n: presets()[n].kind for n in ("ithaco_e_wheel", "zhou_li_2012_mwa")} == {
        "ithaco_e_wheel": "harmonic table", "zhou_li_2012_mwa": "wheel"}


@pytest.mark.parametrize("name", sorted(presets()))
def test_every_preset_has_a_complete_source_block(name):
    src = presets()[name].source
    for key in ("citation", "where", "licence", "transcription", "derived", "not_given",
                "caveats"):
        assert src[key].strip(), key
    assert "figure" in src["transcription"] or "as printed" in src["transcription"]


def test_the_paper_presets_come_from_the_papers_package():
    """Their numbers live in wheeliso.papers only: no data file holds them."""
    files = {f.name for f in (ROOT / "src" / "wheeliso" / "data" / "presets").iterdir()}
    assert not [f for f in files if "zhou" in f]
    assert presets()["zhou_li_2012_mwa"].origin.startswith("wheeliso.papers")


@pytest.mark.parametrize("name", [n for n in presets() if n.startswith("honeywell")])
def test_honeywell_numbers_are_basilisks(name):
    """Us, Ud, Omega_max, mass, momentum and u_max against the notes' CSV row."""
    model, h = name.split("_")[1].upper(), name.split("_")[2].removesuffix("nms")
    row = _basilisk()[f"Honeywell_{model}_{h}Nms"]
    pre = presets()[name]
    design, _ = parse_design(_design({"preset": name, **MASS}))
    w = design.wheel
    assert w.static_imbalance == pytest.approx(float(row["U_s_kg_m"]), rel=1e-12)
    assert w.dynamic_imbalance == pytest.approx(float(row["U_d_kg_m2"]), rel=1e-12)
    top = rpm(float(row["omega_max_rpm"]))
    assert w.speed_range == pytest.approx((-top, top), rel=1e-12) and w.kind == "RWA"
    assert pre.reference["unit_mass_kg"] == float(row["mass_kg"])
    assert pre.reference["max_momentum_N_m_s"] == float(row["max_momentum_Nms"])
    assert pre.reference["max_torque_N_m"] == float(row["u_max_N_m"])
    # no mass properties: Basilisk has only the unit's mass and a derived Js = H / Omega_max
    assert not set(pre.wheel) & set(MASS)
    js = float(row["max_momentum_Nms"]) / top  # the notes' derived Js column
    assert js == pytest.approx(float(row["Js_kg_m2"]), rel=1e-5)
    assert f"Js = maxMomentum / Omega_max = {js:.6g} kg m^2" in pre.source["not_given"]
    assert "Basilisk simIncludeRW.py (AVSLab/basilisk commit 39682ace)" in pre.source[
        "citation"] and "Honeywell Constellation" in pre.source["citation"]
    assert "39682ace103e3bfd582ae3bf1a1434bbe0498ffb" in pre.source["where"]
    # the notes' lines of mass, U_s, U_d ("... L410-413") start the cited branch
    assert f"branch L{row['source_lines'].split('L')[-1].split('-')[0]}-" in pre.source["where"]


def test_e_wheel_rows_are_the_nexus_data_file():
    """Every (load, h, C) of the notes' E-wheel rows, converted to kg m, kg m^2."""
    with (NOTES / "masterson_harmonics.csv").open(encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["wheel"].startswith("Ithaco E-wheel")]
    assert len(rows) == 10 + 9 + 10
    table = presets()["ithaco_e_wheel"].table()
    assert isinstance(table, HarmonicTable) and table.name == "harmonics"
    assert len(table.orders) == 18  # the distinct orders of the three loads
    for r in rows:
        i = table.orders.index(float(r["harmonic"]))
        got = getattr(table, r["component"])[i]
        assert got == pytest.approx(float(r["C"]) * RPM2_TO_KG_M, rel=1e-12), r
    # a load absent at an order of the others contributes nothing there
    listed = {(r["component"], float(r["harmonic"])) for r in rows}
    for q in ("radial_force", "axial_force", "radial_torque"):
        for i, h in enumerate(table.orders):
            if (q, h) not in listed:
                assert getattr(table, q)[i] == 0.0
    assert set(table.radial_force_phase + table.axial_force_phase
               + table.radial_torque_phase) == {0.0}


def test_e_wheel_fundamental_is_the_nexus_imbalance():
    """nexus_rwa.m L24, L26: Crad1 = ((2 pi)^2 / (1000 60^2 100)) Us with Us = 0.7160 g cm,
    Ctor1 = ((2 pi)^2 / (1000 60^2 100^2)) Ud with Ud = 29.536 g cm^2; the data file
    holds them to 4 significant digits (7.852e-08, 3.239e-08)."""
    us, ud = 0.7160, 29.536
    crad1 = (2 * math.pi) ** 2 / (1000 * 60**2 * 100) * us
    ctor1 = (2 * math.pi) ** 2 / (1000 * 60**2 * 100**2) * ud
    assert float(f"{crad1:.4g}") == 7.852e-08 and float(f"{ctor1:.4g}") == 3.239e-08
    table = presets()["ithaco_e_wheel"].table()
    assert table is not None and table.orders[0] == 1.0
    # in kg m: the radial h = 1 coefficient is Us (rounding of the 4-digit entry: 4e-5)
    assert table.radial_force[0] == pytest.approx(us * 1e-5, rel=5e-5)
    assert table.radial_torque[0] == pytest.approx(ud * 1e-7, rel=5e-5)
    design, _ = parse_design(_design({"preset": "ithaco_e_wheel", **MASS,
                                      "speed_range_rpm": [-3000.0, 3000.0]}))
    assert design.wheel.static_imbalance == pytest.approx(us * 1e-5, rel=1e-12)
    assert design.wheel.dynamic_imbalance == pytest.approx(ud * 1e-7, rel=1e-12)
    assert design.disturbances[:3] == IMBALANCES and design.disturbances[3] == table


def test_the_paper_presets_are_the_papers_wheel():
    """Against designs.paper_wheel() (built from printed.py) and Table 1's RWA range."""
    mwa, _ = parse_design(_design({"preset": "zhou_li_2012_mwa"}))
    assert mwa.wheel == paper_wheel()
    rwa, _ = parse_design(_design({"preset": "zhou_li_2012_rwa"}))
    lo, hi = p.RWA_SPEED_RANGE_RPM
    assert rwa.wheel == replace(paper_wheel(), kind="RWA", speed_range=(rpm(lo), rpm(hi)))
    assert (lo, hi) == (-3600.0, 3600.0)  # Table 1 (paper digest, section 1)


# --- selection, override, round trip --------------------------------------------------

def test_file_keys_override_the_preset():
    wheel = {"preset": "honeywell_hr16_100nms", **MASS, "static_imbalance_g_cm": 0.3,
             "speed_range_rpm": [-3000.0, 3000.0]}
    w = parse_design(_design(wheel))[0].wheel
    assert w.static_imbalance == pytest.approx(0.3e-5, rel=1e-12)  # the file's
    assert w.speed_range == pytest.approx((rpm(-3000.0), rpm(3000.0)))
    assert w.dynamic_imbalance == pytest.approx(15.4e-7, rel=1e-12)  # the preset's
    assert w.kind == "RWA"
    # a paper preset overridden to the paper's wheel with another mass: only that changes
    w2 = parse_design(_design({"preset": "zhou_li_2012_mwa", "base_mass_kg": 3.0}))[0].wheel
    assert w2 == replace(paper_wheel(), base=replace(paper_wheel().base, mass=3.0))


@pytest.mark.parametrize("wheel", [
    {"preset": "honeywell_hr12_12nms", **MASS},
    {"preset": "ithaco_e_wheel", **MASS, "speed_range_rpm": [-3600.0, 3600.0]},
    {"preset": "zhou_li_2012_rwa"},
])
def test_a_design_from_a_preset_resolves_to_its_values(wheel):
    design, settings = parse_design(_design(wheel))
    resolved = resolved_design(design, settings)
    assert "preset" not in resolved["wheel"]  # written out as the values it stands for
    assert set(NEEDED_WHEEL_KEYS) <= set(resolved["wheel"])
    assert parse_design(resolved) == (design, settings)


# --- errors -------------------------------------------------------------------------

def test_missing_mass_properties_name_the_preset_and_the_keys():
    with pytest.raises(InputError) as exc:
        parse_design(_design({"preset": "honeywell_hr16_100nms"}))
    msg = str(exc.value)
    assert "\n" not in msg and "wheel.preset = 'honeywell_hr16_100nms'" in msg
    for key in ("flywheel_mass_kg", "flywheel_inertia_kg_m2", "base_mass_kg",
                "base_inertia_kg_m2"):
        assert f"wheel.{key}" in msg
    assert "speed_range_rpm" not in msg and "does not give them" in msg
    with pytest.raises(InputError, match=r"does not give wheel\.speed_range_rpm: its source "
                                         r"\(MIT NEXUS"):
        parse_design(_design({"preset": "ithaco_e_wheel", **MASS}))


@pytest.mark.parametrize(("value", "match"), [
    ("hr16", r"'hr16' is not a known preset; did you mean 'honeywell_hr16_100nms' or "),
    ("honeywel_hr16_100nms", r"did you mean 'honeywell_hr16_100nms'\? known: "
                             r"zhou_li_2012_mwa, "),
    ("nothing_like_it", r"'nothing_like_it' is not a known preset; known: "),
    (3, r"wheel\.preset = 3: a preset is named by a string"),
])
def test_unknown_preset_is_one_line_with_the_known_ones(value, match):
    with pytest.raises(InputError, match=match) as exc:
        parse_design(_design({"preset": value, **MASS}))
    assert "\n" not in str(exc.value) and "ithaco_e_wheel" in str(exc.value)


def test_a_misspelt_key_is_named_before_the_missing_ones():
    with pytest.raises(InputError, match=r"unknown key 'wheel.flywheel_mass_g'; did you mean "
                                         r"'flywheel_mass_kg'"):
        parse_design(_design({"preset": "honeywell_hr16_100nms", "flywheel_mass_g": 4.0}))


def test_an_error_in_a_preset_value_says_it_came_from_the_preset():
    """An MWA cannot run the HR16's negative speeds: the message names the preset."""
    with pytest.raises(InputError, match=r"wheel\.speed_range_rpm from wheel\.preset = "
                                         r"'honeywell_hr16_100nms'; give the key in \[wheel\]"):
        parse_design(_design({"preset": "honeywell_hr16_100nms", **MASS, "kind": "MWA"}))


def test_a_preset_table_and_a_disturbance_table_are_refused():
    rows = [{"harmonic": 2.0, "axial_force_kg_m": 1e-7}]
    data = _design({"preset": "ithaco_e_wheel", **MASS, "speed_range_rpm": [-1.0, 1.0]},
                   disturbance={"harmonics": rows})
    with pytest.raises(InputError, match=r"brings a harmonic table and \[disturbance\] "
                                         r"gives another"):
        parse_design(data)
    # a wheel preset without a table leaves [disturbance] alone
    data = _design({"preset": "zhou_li_2012_mwa"}, disturbance={"harmonics": rows})
    assert parse_design(data)[0].disturbances[3].axial_force == (1e-7,)


def test_needed_keys_are_the_schemas_keys_without_default():
    """NEEDED_WHEEL_KEYS against the design-file schema: dropping one fails as missing,
    dropping any other [wheel] key of the template keeps the design readable."""
    base = tomllib.loads(template_text())["wheel"]
    for key in base:
        w = {k: v for k, v in base.items() if k != key}
        if key in NEEDED_WHEEL_KEYS:
            with pytest.raises(InputError, match=rf"missing key wheel\.{key}"):
                parse_design(_design(w))
        else:
            parse_design(_design(w))
    assert set(NEEDED_WHEEL_KEYS) < set(base)


@pytest.mark.parametrize(("change", "match"), [
    (lambda d: d["source"].pop("licence"), r"source\.licence must be a non-empty string"),
    (lambda d: d["harmonics"]["axial_force_N_per_rpm2"].pop(), r"axial_force_N_per_rpm2 has "
                                                              r"8 values, axial_force_harmonic 9"),
    (lambda d: d["harmonics"].pop("radial_force_harmonic"), r"give radial_force_harmonic with "
                                                            r"exactly one"),
    (lambda d: d["harmonics"].update(radial_force_kg_m=[1.0]), r"exactly one radial_force_"),
    (lambda d: d["harmonics"]["axial_force_harmonic"].__setitem__(1, 1.0), r"repeats an order"),
    (lambda d: d["wheel"].update(preset="zhou_li_2012_mwa"), r"cannot name another preset"),
    (lambda d: d.update(colour="blue"), r"unknown key 'colour'"),
])
def test_a_malformed_preset_is_refused(change, match):
    path = ROOT / "src" / "wheeliso" / "data" / "presets" / "ithaco_e_wheel.toml"
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    change(data)
    with pytest.raises(InputError, match=match):
        _parse(data)


def test_preset_lookup_by_name():
    assert preset("ithaco_e_wheel") is presets()["ithaco_e_wheel"]
    with pytest.raises(InputError, match=r"^presets 'x' is not a known preset"):
        preset("x", where="presets ")
    assert zhou_li_2012().wheel == paper_wheel()  # the preset tests' reference wheel
