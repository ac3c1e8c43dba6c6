"""The ``[platform]`` keys as rows (io/designfile/schema_platform.py, issue 24 section 2):
each isolator's row carries the table its parser reads; the parsers accept exactly its
rows' keys, the resolved design writes exactly the written rows back, the bounds the rows
name are the constants, and docs/input.md lists every row under its isolator."""

from __future__ import annotations

import importlib.util
import json
import re
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from wheeliso.errors import InputError
from wheeliso.io.designfile import bounds
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.designfile.isolators import ISOLATORS, IsolatorFormat, register_isolator
from wheeliso.io.designfile.provenance import resolved_design
from wheeliso.io.designfile.schema import Key, Limit, Table, read, record
from wheeliso.io.designfile.schema_platform import GENERAL_KEYS, LENGTHS
from wheeliso.spec import PlatformDesign

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SHIPPED = ("folded_beam", "general", "mesh", "hexapod", "mounts")
# one example of each shipped isolator
BASE = {"folded_beam": "zhou_li_2012_platform.toml", "general": "three_fold_platform.toml",
        "mesh": "zhou_li_2012_from_bdf.toml", "hexapod": "zhou_li_2012_hexapod.toml",
        "mounts": "zhou_li_2012_mounts.toml"}
_MATERIAL = ("youngs_modulus_Pa", "shear_modulus_Pa", "density_kg_m3")


def _load(name: str) -> dict[str, Any]:
    data = tomllib.loads((EXAMPLES / name).read_text(encoding="utf-8"))
    data.pop("reference", None)  # the paper's studies need the template as it is
    return data


def _with(name: str, drop: tuple[str, ...] = (), **keys: Any) -> dict[str, Any]:
    data = json.loads(json.dumps(_load(name)))
    plat = {k: v for k, v in data["platform"].items() if k not in drop}
    data["platform"] = {**plat, **keys}
    return data


def _variants() -> list[dict[str, Any]]:
    """Designs that give the platform forms the examples do not: a width orientation, a
    preset and a custom material on the template, beam angles alone and with a hub."""
    t, g = BASE["folded_beam"], BASE["general"]
    return [
        _with(t, width_orientation="fold_plane"),
        _with(t, _MATERIAL, material="titanium"),
        _with(t, _MATERIAL, material={"name": "alloy", "youngs_modulus_Pa": 1e11,
                                      "poisson_ratio": 0.3, "density_kg_m3": 5000.0}),
        _with(t, ("n_beams",), beam_angles_deg=[0.0, 100.0, 200.0, 290.0]),
        _with(t, ("n_beams",), beam_angles_deg=[0.0, 120.0, 240.0], hub_radius_mm=24.0),
        _with(g, width_orientation="fold_plane", shear_deformation=True),
        _with(BASE["hexapod"], ("cube_edge_mm", "strut_length_mm", "cube_centre_depth_mm"),
              layout="joint_circles", base_radius_mm=110.0, top_radius_mm=60.0,
              base_depth_mm=60.0, top_depth_mm=5.0, base_pair_angle_deg=15.0,
              top_pair_angle_deg=30.0, strut_damping_N_s_per_m=20.0),
        _with(BASE["hexapod"], ("strut_K_B_N_per_m", "strut_C_A_N_s_per_m", "strut_damping"),
              struts="rods", elements_per_strut=3, rod_radius_mm=0.75),
        _with(BASE["hexapod"], ("strut_K_B_N_per_m", "strut_C_A_N_s_per_m"),
              strut_damping="material", material={"model": "prony", "E_0_MPa": 1.0,
                                                  "arm_E_MPa": [2.0], "arm_tau_s": [0.01]}),
        _with(BASE["mounts"], ("n_mounts", "radius_mm", "depth_mm", "tilt_deg"),
              mount=[{"position_mm": [100.0, 0.0, -30.0], "axis": [0.0, 0.2, 1.0]},
                     {"position_mm": [-50.0, 86.6, -30.0], "axial_N_per_m": 2.0e4},
                     {"position_mm": [-50.0, -86.6, -30.0]}],
              material={"model": "table", "frequency_Hz": [1.0, 10.0, 100.0],
                        "storage_modulus_MPa": [1.0, 1.2, 1.44],
                        "loss_factor": [0.05, 0.05, 0.05], "reference_hz": 10.0}),
    ]


def _designs() -> list[dict[str, Any]]:
    files = [_load(p.name) for p in sorted(EXAMPLES.glob("*.toml"))
             if not p.name.startswith("study_")]
    return [d for d in files if "platform" in d] + _variants()


def _parse(data: dict[str, Any]) -> Any:
    return parse_design(data, folder=EXAMPLES)


def _table(name: str) -> Table:
    table = ISOLATORS[name].table
    assert table is not None, name
    return table


def test_each_shipped_isolator_brings_the_table_of_its_keys():
    for name in SHIPPED:
        t = _table(name)
        assert t.name == "platform" and "isolator" in t.names
    # the general keys are the general table's own, and each makes a general platform
    assert _table("general").names - _table("folded_beam").names == GENERAL_KEYS
    for key in GENERAL_KEYS:
        assert ISOLATORS["general"].claims({key: None}), key
        assert not ISOLATORS["folded_beam"].claims({key: None}), key
    assert "h_AF_m" not in _table("mesh").names  # the deck's wheel node gives it


def test_the_resolved_platform_writes_exactly_the_written_rows():
    """Over the examples and the variants, each isolator's resolved ``[platform]`` keys
    are rows of its table, and together every row that writes itself: a writer
    forgotten, a key written without a row, fail here."""
    written: dict[str, set[str]] = {name: set() for name in SHIPPED}
    for data in _designs():
        design, settings = _parse(data)
        kind = design.platform.platform.kind
        plat = resolved_design(design, settings)["platform"]
        assert set(plat) <= _table(kind).names, kind
        written[kind] |= set(plat)
        # a resolved deck's path is absolute (a script's design: no folder, docs/input.md)
        back = (parse_design({**data, "platform": plat}) if "bdf" in plat
                else _parse({**data, "platform": plat}))
        if isinstance(data["platform"].get("material"), dict) and kind not in (
                "mounts", "hexapod"):
            # the template writes a custom material as its moduli: the name is not kept
            again = resolved_design(*back)["platform"]
            assert json.dumps(again) == json.dumps(plat)
        else:
            assert back == (design, settings)
    for name in SHIPPED:
        assert written[name] == {k.name for k in _table(name).keys if k.write}, name


def _base(name: str, key: str, value: object) -> dict[str, Any]:
    data = _load(BASE[name])
    data["platform"] = {**data["platform"], key: value}
    return data


@pytest.mark.parametrize("name", SHIPPED)
def test_every_row_is_a_key_its_parser_reads(name):
    """A value of the wrong kind in each row's key is refused for its value (or read),
    never as a key that is not allowed."""
    for k in _table(name).keys:
        try:
            _parse(_base(name, k.name, ["not a value"]))
        except InputError as exc:
            assert "unknown key" not in str(exc) and "cannot be set" not in str(exc), (
                name, k.name, str(exc))


@pytest.mark.parametrize("name", ["folded_beam", "general"])
def test_a_key_that_is_no_row_is_refused_naming_the_nearest_row(name):
    for key in ("n_beams", "lh1_m", "rayleigh_beta_s"):
        with pytest.raises(InputError, match=rf"unknown key 'platform\.{key[:-1]}'; did "
                                             rf"you mean '{key}'\?"):
            _parse(_base(name, key[:-1], 1.0))


def test_the_deck_refuses_a_key_that_is_no_row_of_its_table():
    allowed = ", ".join(sorted(_table("mesh").names - {"isolator"}))
    for key in ("h_AF_m", "n_beams", "strip_width_m"):
        with pytest.raises(InputError, match=rf"so platform\.{key} cannot be set beside "
                                             rf"it; allowed with bdf: {re.escape(allowed)}$"):
            _parse(_base("mesh", key, 0.01))


def test_the_parsers_take_each_default_from_its_row():
    """A row's default changed in a copy of the table is what ``read`` gives; the
    shipped parse of a table without the key gives the row's default (the values of
    the dataclasses, Zhou and Li 2012 Table 1 and section 4.3)."""
    pd = _parse(_load(BASE["folded_beam"]) | {"platform": {"h_AO_m": 0.055}})[0].platform
    t = _table("folded_beam")
    assert pd.h_AF == t["h_AF_m"].default == 0.02
    assert pd.rayleigh == (t["rayleigh_alpha_per_s"].default, t["rayleigh_beta_s"].default)
    assert pd.rayleigh == (1e-4, 1e-4) and pd.modal_tolerance == 1e-4
    geo = pd.platform
    assert [getattr(geo, n) for n in LENGTHS] == [t[f"{n}_m"].default for n in LENGTHS]
    assert [getattr(geo, n) for n in LENGTHS] == [0.020, 0.050, 0.030, 0.050, 0.020, 0.025]
    assert (geo.n_beams, geo.elements_per_segment, geo.layout) == (4, 4, "paper")


def test_each_bound_a_row_names_is_the_constant_of_that_name():
    for name in SHIPPED:
        for k in _table(name).keys:
            for b in (k.lo, k.hi, k.size, *k.also):
                if isinstance(b, Limit):
                    assert b.value == getattr(bounds, b.name), (name, k.name, b)


def _generator() -> Any:
    spec = importlib.util.spec_from_file_location("make_input", ROOT / "docs" / "make_input.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _section(block: str, name: str) -> str:
    head = f'### `[platform]` with `isolator = "{name}"`'
    assert head in block, name
    return block.split(head)[1].split("\n### ")[0]


def test_the_docs_list_every_platform_row_under_its_isolator():
    """Each row is a line of its isolator's section with the constants it names, or
    named in its "It also takes" line as a line an earlier section holds."""
    block = _generator().block()
    for name in SHIPPED:
        section = _section(block, name)
        for k in _table(name).keys:
            line = next((ln for ln in section.splitlines()
                         if ln.startswith(f"| `platform.{k.name}` |")), None)
            if line is None:
                also = next(ln for ln in section.splitlines() if ln.startswith("It also"))
                assert f"`{k.name}`" in also, (name, k.name)
                continue
            for b in (k.lo, k.hi, k.size, *k.also):
                if isinstance(b, Limit):
                    assert f"`{b.name}`" in line, (name, k.name, b.name)


@pytest.fixture
def later() -> Iterator[IsolatorFormat]:
    """An isolator registered after the shipped three, with a table of its own rows."""
    rows = Table("platform", (
        Key("spring_N_per_m", unit="N/m", lo=0.0, lo_open=True, hi=1e9, doc="the spring",
            write=lambda pd: 1.0),
        Key("isolator", kind="other", default=None, doc="its name",
            write=lambda pd: "later_spring"),
    ), doc="a later isolator")

    def parse(p: dict[str, Any], folder: Path | None, wheel: Any) -> PlatformDesign:
        read(p, rows, "spring_N_per_m")
        raise InputError("the later isolator builds nothing in this test")

    fmt = register_isolator(IsolatorFormat("later_spring", parse, lambda pd: record(rows, pd),
                                           table=rows))
    try:
        yield fmt
    finally:
        del ISOLATORS["later_spring"]


def test_an_isolator_registered_later_brings_its_own_table(later):
    gen = _generator()
    assert ("later_spring", later.table) in gen.platform_tables()
    section = _section(gen.block(), "later_spring")
    assert "| `platform.spring_N_per_m` | the spring | N/m | required | > 0, <= 1e9 |" in section
    data = _load(BASE["folded_beam"]) | {"platform": {"isolator": "later_spring",
                                                      "spring_N_per_m": -1.0}}
    with pytest.raises(InputError, match=r"platform\.spring_N_per_m must be > 0 N/m and "
                                         r"<= 1e\+09 N/m, got -1 N/m"):
        _parse(data)
