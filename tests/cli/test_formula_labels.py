"""Labels a design file writes into the CSVs and the console (its ``name``, a compared
law's ``control.compare[i].name``): refused when they start like a spreadsheet formula
(``=``, ``+``, ``-``, ``@``: OWASP's "CSV injection", where ``=cmd|' /C calc'!A0`` in a
cell runs a program when the CSV is opened) or hold a character that is not printable
(an escape sequence reaching the terminal), with one line naming the key, the value and
what is allowed; exit 2, nothing written. A formula character inside a label is text."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wheeliso.cli import main
from wheeliso.io.designfile.config import load_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
DDE = "=cmd|' /C calc'!A0"


def _named(tmp_path: Path, name: str) -> Path:
    text = (EXAMPLES / "zhou_li_2012.toml").read_text(encoding="utf-8")
    path = tmp_path / "d.toml"
    path.write_text(re.sub(r'^name = .*$', lambda _: f"name = {name}", text, count=1,
                           flags=re.M), encoding="utf-8")
    return path


def _law_named(tmp_path: Path, name: str) -> Path:
    text = (EXAMPLES / "zhou_li_2012_control_laws.toml").read_text(encoding="utf-8")
    head = "[[control.compare]]\n"
    assert head in text
    path = tmp_path / "d.toml"
    path.write_text(text.replace(head, f"{head}name = {name}\n", 1), encoding="utf-8")
    return path


def _refused(path: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    code = main(["analyze", str(path), "--out", str(tmp_path / "o"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "Traceback" not in err[0]
    assert not (tmp_path / "o").exists()
    return err[0]


@pytest.mark.parametrize("start", ["=", "+", "-", "@"])
def test_a_design_name_starting_like_a_formula_is_refused(start, tmp_path, capsys) -> None:
    err = _refused(_named(tmp_path, f'"{start}HYPERLINK(1)"'), tmp_path, capsys)
    assert f"name = '{start}HYPERLINK(1)' starts with '{start}'" in err
    assert "allowed: a label not starting with = + - @" in err


def test_a_compared_laws_name_is_a_label_too(tmp_path, capsys) -> None:
    err = _refused(_law_named(tmp_path, f'"{DDE}"'), tmp_path, capsys)
    assert "control.compare[0].name = " in err and "starts with '='" in err
    # an escape sequence (here the terminal's set-title) is refused, shown escaped
    err = _refused(_law_named(tmp_path, '"velocity \\u001b]0;x\\u0007"'), tmp_path, capsys)
    assert "control.compare[0].name must be one printable line" in err
    assert "\x1b" not in err and "\\x1b" in err


def test_a_formula_character_inside_a_label_is_text(tmp_path) -> None:
    design, _ = load_design(_named(tmp_path, '"Platform A = B + 2 @ 3000 rpm"'))
    assert design.name == "Platform A = B + 2 @ 3000 rpm"


def _general(tmp_path: Path, fold_name: str, material: str) -> Path:
    text = (EXAMPLES / "three_fold_platform.toml").read_text(encoding="utf-8")
    for old, new in [('name = "three-fold"', f"name = {fold_name}"),
                     ('material = "titanium"', f"material = {material}")]:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "d.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_fold_or_material_name_is_a_label_too(tmp_path, capsys) -> None:
    # both reach summary.md and report.html ("Layout ..., material ..."): an escape
    # sequence there would reach a terminal showing the summary
    err = _refused(_general(tmp_path, '"fold \\u001b]0;x\\u0007"', '"titanium"'), tmp_path,
                   capsys)
    assert "platform.fold.name must be one printable line" in err and "\\x1b" in err
    ti = ('{name = "@SUM(1)", youngs_modulus_Pa = 1.1e11, poisson_ratio = 0.34, '
          'density_kg_m3 = 4430.0}')
    err = _refused(_general(tmp_path, '"three-fold"', ti), tmp_path, capsys)
    assert "platform.material.name = '@SUM(1)' starts with '@'" in err


@pytest.mark.parametrize("name, message", [
    (' =cmd', "name = ' =cmd' starts with '='"),  # a leading blank hides no formula
    ('"   "', "name must be one printable line of 1 to 200 characters, got 3 characters"),
    ('"' + "x" * 201 + '"', "of 1 to 200 characters, got 201"),  # MAX_NAME_LENGTH
    ("12", "name must be a string, got"),
])
def test_a_blank_long_or_non_text_name_is_refused(name, message, tmp_path, capsys) -> None:
    value = f'" {name[1:]}"' if name.startswith(" ") else name
    assert message in _refused(_named(tmp_path, value), tmp_path, capsys)


def test_a_placement_candidates_name_is_a_label_too(tmp_path, capsys) -> None:
    # it labels a row of placements.csv (review1: it was only a non-empty string)
    text = (EXAMPLES / "zhou_li_2012_actuator_limits.toml").read_text(encoding="utf-8")
    head = "placement = true\n"
    assert head in text
    path = tmp_path / "d.toml"
    path.write_text(text.replace(head, head + "placement_candidates = [{name = \"" + DDE
                                 .replace('"', '\\"') + "\", patches = [[0, 1]]}]\n", 1),
                    encoding="utf-8")
    err = _refused(path, tmp_path, capsys)
    assert "control.placement_candidates[0].name = " in err and "starts with '='" in err
