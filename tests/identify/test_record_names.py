"""A record file's name is anyone's text: read, it must be a label (one printable line,
not starting like a spreadsheet formula: OWASP's "CSV injection", ``=cmd|' /C calc'!A0``),
refused in one line naming it otherwise; written back (``write_test``), a record's name
splits no cell off its comment line, so no cell of the file starts a formula.

Source of the expected values: the label rule (wheeliso.user_text.check_text, the one
design-file names follow) and the CSV format's own cell separators."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.identify import Record, TestData, read_test
from wheeliso.identify.write_csv import write_test
from wheeliso.user_text import FORMULA_STARTS

DDE = "=cmd|' /C calc'!A0"


def _record_file(path: Path) -> Path:
    t = np.arange(2000) / 1000.0
    rows = "\n".join(f"{x:.6g},{np.sin(2 * np.pi * 50 * x):.6g}" for x in t)
    path.write_text("# speed_rpm = 1000\ntime [s],Fx [N]\n" + rows + "\n", encoding="utf-8")
    return path


def _refused(path: Path) -> str:
    with pytest.raises(InputError) as err:
        read_test(path)
    msg = str(err.value)
    assert "\n" not in msg and "\x1b" not in msg and "\x07" not in msg
    return msg


@pytest.mark.parametrize("in_folder", [True, False])
def test_a_record_file_named_like_a_formula_is_refused(tmp_path, in_folder) -> None:
    p = _record_file(tmp_path / "=cmd|' calc'!A0 speed_1000rpm.csv")  # no "/" in a name
    msg = _refused(tmp_path if in_folder else p)
    assert msg.startswith("test record file name = '=cmd|\\' calc\\'!A0 speed_1000rpm.csv' "
                          "starts with '='"), msg  # quoted as messages quote (errors.quoted)
    assert "allowed: a label not starting with = + - @" in msg


def test_a_record_file_name_with_an_escape_sequence_is_refused(tmp_path) -> None:
    _record_file(tmp_path / "speed_1000rpm.csv")
    _record_file(tmp_path / "speed_2000rpm\x1b]0;x\x07.csv")  # the terminal's set-title
    msg = _refused(tmp_path)
    assert msg.startswith("test record file name must be one printable line of 1 to 255 "
                          "characters"), msg
    assert "speed_2000rpm\\x1b]0;x\\x07.csv" in msg  # shown escaped


def test_a_formula_character_inside_a_record_file_name_is_text(tmp_path) -> None:
    _record_file(tmp_path / "bench A = B + 2 @ 1000rpm.csv")
    assert read_test(tmp_path).records[0].speed_rpm == 1000.0


def test_a_written_records_name_starts_no_cell(tmp_path) -> None:
    data = np.zeros((20, 1))
    names = [f"x,{DDE}", f"y;{DDE}", f"z\n{DDE}", f"w\t{DDE}"]
    test = TestData(records=tuple(Record(n, 1000.0, data, ("Fx",), 1000.0 * (i + 1), None)
                                  for i, n in enumerate(names)), source="api")
    for path in write_test(test, tmp_path / "out"):
        text = path.read_text(encoding="utf-8")
        for delimiter in (",", ";", "\t"):  # what a spreadsheet may split cells at
            for row in csv.reader(text.splitlines(), delimiter=delimiter):
                bad = [c for c in row if c.strip().startswith(FORMULA_STARTS)]
                assert not bad, (path.name, bad)
        assert text.startswith("# wheeliso test record: ") and text.count("\n") == 23
        assert read_test(path).records[0].n_samples == 20  # it reads back
