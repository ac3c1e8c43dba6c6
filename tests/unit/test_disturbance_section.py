"""``[disturbance]`` in design files: a harmonic table by CSV (relative path) or inline."""

from __future__ import annotations

import tomllib

import pytest

from wheeliso import InputError, load_design
from wheeliso.disturbance import IMBALANCES, HarmonicTable
from wheeliso.io.designfile.config import parse_design, template_text

CSV = "harmonic,axial_force_kg_m,axial_force_phase_deg\n2,1e-6,90\n-3,2e-6,0\n"


def _design_file(folder, extra: str):
    p = folder / "design.toml"
    p.write_text(template_text() + "\n" + extra, encoding="utf-8")
    return p


def test_csv_relative_to_the_design_file(tmp_path, monkeypatch):
    sub = tmp_path / "designs"
    sub.mkdir()
    (sub / "table.csv").write_text(CSV, encoding="utf-8")
    monkeypatch.chdir(tmp_path)  # not the design file's folder
    design, _ = load_design(_design_file(sub, '[disturbance]\nharmonics_csv = "table.csv"\n'))
    assert design.disturbances[:3] == IMBALANCES
    (table,) = design.disturbances[3:]
    assert isinstance(table, HarmonicTable)
    assert table.orders == (2.0, -3.0) and table.axial_force == (1e-6, 2e-6)
    assert table.loads == ("axial_force",)


def test_inline_rows():
    data = tomllib.loads(template_text() + "\n[[disturbance.harmonics]]\nharmonic = 1\n"
                         "radial_force_kg_m = 1e-6\n[[disturbance.harmonics]]\nharmonic = 2.9\n"
                         "radial_force_kg_m = 3e-7\n")
    design, _ = parse_design(data)
    table = design.disturbances[-1]
    assert isinstance(table, HarmonicTable) and table.orders == (1.0, 2.9)


def test_no_section_keeps_the_imbalances():
    design, _ = parse_design(tomllib.loads(template_text()))
    assert design.disturbances == IMBALANCES


@pytest.mark.parametrize(("extra", "match"), [
    ('[disturbance]\nharmonic_csv = "t.csv"\n', r"unknown key 'disturbance.harmonic_csv'"),
    ('[disturbance]\nharmonics_csv = "missing.csv"\n', r"harmonics_csv: harmonic table "
                                                       r"'.*missing.csv' does not exist"),
    ('[disturbance]\nharmonics_csv = 3\n', r"harmonics_csv must be the name of a CSV file"),
    ('[disturbance]\nharmonics_csv = "table.csv"\n[[disturbance.harmonics]]\nharmonic = 1\n',
     r"not both"),
    ("[[disturbance.harmonics]]\nharmonic = 1\nradial_force = 1e-6\n",
     r"\[\[disturbance.harmonics\]\]: harmonic table: column 'radial_force' has no unit"),
    ('[disturbance]\nharmonics = 1\n', r"must be \[\[disturbance.harmonics\]\] rows"),
])
def test_bad_sections_name_the_file_and_key(tmp_path, extra, match):
    (tmp_path / "table.csv").write_text(CSV, encoding="utf-8")
    p = _design_file(tmp_path, extra)
    with pytest.raises(InputError, match=match) as exc:
        load_design(p)
    assert str(exc.value).startswith(str(p)) and "\n" not in str(exc.value)


def test_bad_csv_named_through_the_design_file(tmp_path):
    (tmp_path / "table.csv").write_text("harmonic,axial_force_kg_m\n1,1\n1,2\n", "utf-8")
    with pytest.raises(InputError, match=r"harmonics_csv: harmonic table table.csv: row 2: "
                                         r"harmonic 1 already given in row 1"):
        load_design(_design_file(tmp_path, '[disturbance]\nharmonics_csv = "table.csv"\n'))


def test_relative_csv_without_a_design_file_is_refused():
    data = tomllib.loads(template_text() + '\n[disturbance]\nharmonics_csv = "t.csv"\n')
    with pytest.raises(InputError, match="relative, but the design was not read from a file"):
        parse_design(data)
