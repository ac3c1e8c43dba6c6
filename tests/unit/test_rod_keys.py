"""A rod's keys (``elements_per_strut``, ``rod_radius_mm``) beside axial struts.

An ideal axial strut has no beam elements (``Hexapod.elements_per_strut`` is read only for
``struts = "rods"``, fe/hexapod.py), so a design file that gives either key with
``struts = "axial"`` is refused naming it, and the resolved design of axial struts leaves
both out (it reads back)."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import pytest

from wheeliso.errors import InputError
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.designfile.provenance import resolved_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _hexapod(**platform: Any) -> dict[str, Any]:
    # the example's struts are axial three-parameter struts
    data = tomllib.loads((EXAMPLES / "zhou_li_2012_hexapod.toml").read_text("utf-8"))
    data["platform"] = {**data["platform"], **platform}
    return data


@pytest.mark.parametrize("key, value, shown", [("elements_per_strut", 8, "8"),
                                               ("rod_radius_mm", 0.75, "0.75 mm")])
def test_a_rod_key_beside_axial_struts_is_refused_naming_it(key, value, shown):
    with pytest.raises(InputError) as err:
        parse_design(_hexapod(**{key: value}), folder=EXAMPLES)
    assert str(err.value) == (f"platform.{key} = {shown} needs platform.struts = \"rods\", "
                              "got 'axial': an ideal strut has no beam elements (drop the key)")


def test_a_rod_key_out_of_range_is_refused_for_its_range_first():
    with pytest.raises(InputError, match=r"^platform\.elements_per_strut must be a whole"):
        parse_design(_hexapod(elements_per_strut=0), folder=EXAMPLES)


def test_axial_struts_write_no_rod_keys_and_read_back():
    design, settings = parse_design(_hexapod(), folder=EXAMPLES)
    plat = resolved_design(design, settings)["platform"]
    assert plat["struts"] == "axial"
    assert "elements_per_strut" not in plat and "rod_radius_mm" not in plat
    again, _ = parse_design(resolved_design(design, settings), folder=EXAMPLES)
    assert again.platform.platform == design.platform.platform


def test_rods_write_their_keys_back():
    data = _hexapod(struts="rods", strut_damping="none", elements_per_strut=3,
                    rod_radius_mm=0.75)
    data["platform"] = {k: v for k, v in data["platform"].items()
                        if k not in ("strut_K_B_N_per_m", "strut_C_A_N_s_per_m")}
    design, settings = parse_design(data, folder=EXAMPLES)
    plat = resolved_design(design, settings)["platform"]
    assert (plat["elements_per_strut"], plat["rod_radius_mm"]) == (3, 0.75)
    assert design.platform.platform.elements_per_strut == 3
