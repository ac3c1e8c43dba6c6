"""The all-float CSV writer (``figure_data._write_columns``, orjson's shortest round-trip
text) is lossless: every double reads back as the same bits, signed zero included, and
``nan``, ``inf``, ``-inf`` are spelt as ``repr`` spells them.

Two readers that share no code with the writer check it: Python's ``float`` per cell and
``np.loadtxt``; and the general writer (``figure_data._write``: the csv module and ``repr``
per cell, what the record files were written with before issue 28) gives the same values
(not the same bytes: JSON spells ``1e-05`` as ``0.00001`` and ``1e-07`` as ``1e-7``).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from wheeliso.io.reports.figure_data import _write, _write_columns

#: values with their own spelling or rounding: signed zeros, the extremes and the subnormal
#: range, integers (which must stay float text), the decades where repr and JSON switch
#: between fixed and exponent notation, and the values that are not finite
SPECIAL = [0.0, -0.0, 1.0, -3.0, 100.0, 2.0**53, 2.0**53 + 2.0, 1e15, 1e16, 1e21, 1e22,
           123456789012345680.0, 0.1, 1e-4, 1e-5, 1.5e-5, 9.999999999999999e-5, 1e-6, 1e-7,
           5e-324, -5e-324, 2.225073858507201e-308, 2.2250738585072014e-308,
           1.7976931348623157e308, -1.7976931348623157e308, math.nan, math.inf, -math.inf]


def _cells(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(encoding="utf-8", newline="") as fh:
        header, *rows = list(csv.reader(fh))
    return header, rows


def _bits(values) -> np.ndarray:
    """The bits of each double, every NaN mapped to one pattern (``nan`` carries no
    payload, in either writer)."""
    a = np.asarray(values, dtype=np.float64).copy()
    a[np.isnan(a)] = math.nan
    return a.view(np.uint64)


def _random_doubles(n: int, seed: int) -> np.ndarray:
    """Uniform random bit patterns: every exponent equally likely, subnormals, both
    signs, and some NaNs and infinities (exponent all ones)."""
    rng = np.random.default_rng(seed)
    return rng.integers(0, 2**64, size=n, dtype=np.uint64, endpoint=False).view(np.float64)


def _table(n_rows: int, n_cols: int, seed: int) -> np.ndarray:
    data = _random_doubles(n_rows * n_cols, seed).reshape(n_rows, n_cols)
    flat = data.ravel()
    flat[: min(flat.size, len(SPECIAL))] = SPECIAL[: flat.size]
    return data


@pytest.mark.parametrize(("n_rows", "n_cols"), [(0, 3), (1, 1), (1, 7), (2000, 13)])
def test_every_double_reads_back_as_the_same_bits(tmp_path, n_rows, n_cols):
    data = _table(n_rows, n_cols, seed=n_rows + n_cols)
    header = [f"c{j}_N" for j in range(n_cols)]
    _write_columns(tmp_path / "t.csv", header, list(data.T))

    head, rows = _cells(tmp_path / "t.csv")
    assert head == header
    assert len(rows) == n_rows and all(len(r) == n_cols for r in rows)
    back = np.array([[float(c) for c in r] for r in rows]).reshape(n_rows, n_cols)
    np.testing.assert_array_equal(_bits(back), _bits(data))
    if n_rows:
        loaded = np.loadtxt(tmp_path / "t.csv", delimiter=",", skiprows=1, ndmin=2)
        np.testing.assert_array_equal(_bits(loaded), _bits(data))


def test_same_values_as_the_repr_writer(tmp_path):
    # the general writer, repr per cell, of the same table: every cell the same double
    data = _table(1000, 9, seed=7)
    header = ["time_s", *(f"x{j}_m" for j in range(8))]
    _write_columns(tmp_path / "new.csv", header, list(data.T))
    _write(tmp_path / "old.csv", header, data.tolist())
    new_head, new = _cells(tmp_path / "new.csv")
    old_head, old = _cells(tmp_path / "old.csv")
    assert new_head == old_head == header
    np.testing.assert_array_equal(_bits([[float(c) for c in r] for r in new]),
                                  _bits([[float(c) for c in r] for r in old]))


def test_spelling_of_special_values(tmp_path):
    # not finite: repr's words, which the readers of the old files expect; integer-valued
    # doubles stay float text (a '.' or an exponent), so no reader takes them for integers
    _write_columns(tmp_path / "t.csv", ["x"], [np.array(SPECIAL)])
    _, rows = _cells(tmp_path / "t.csv")
    text = dict(zip(map(repr, SPECIAL), (r[0] for r in rows), strict=True))
    assert (text["nan"], text["inf"], text["-inf"]) == ("nan", "inf", "-inf")
    assert (text["0.0"], text["-0.0"], text["1.0"], text["-3.0"]) == ("0.0", "-0.0", "1.0",
                                                                         "-3.0")
    for v in SPECIAL:
        if math.isfinite(v) and v == int(v):
            assert "." in text[repr(v)] or "e" in text[repr(v)], text[repr(v)]


def test_many_values_not_finite_keep_their_places(tmp_path):
    # a column of nan (a transmissibility where the rigid mount transmits none) and
    # infinities scattered over the table: each word lands in its own cell
    rng = np.random.default_rng(3)
    data = rng.standard_normal((3000, 6))
    data[:, 2] = math.nan
    data[rng.random(data.shape) < 0.1] = math.inf
    data[rng.random(data.shape) < 0.1] = -math.inf
    _write_columns(tmp_path / "t.csv", [f"c{j}" for j in range(6)], list(data.T))
    _, rows = _cells(tmp_path / "t.csv")
    np.testing.assert_array_equal(_bits([[float(c) for c in r] for r in rows]), _bits(data))


def test_columns_of_any_layout_and_type_are_written_as_doubles(tmp_path):
    # strided views, float32, integers and a list: written as the doubles they convert to
    base = np.arange(60.0).reshape(6, 10) / 7.0
    cols = [base[:, 3], base[::1, ::2][:, 1], np.float32([0.1, 1e-8, 3e38, -0.0, 1.5, 2.0]),
            np.arange(6), [1e-300, -2.5, 0.0, 7.0, 1e300, -1e-5]]
    _write_columns(tmp_path / "t.csv", [f"c{j}" for j in range(len(cols))], cols)
    _, rows = _cells(tmp_path / "t.csv")
    want = np.column_stack([np.asarray(c, dtype=np.float64) for c in cols])
    np.testing.assert_array_equal(_bits([[float(c) for c in r] for r in rows]), _bits(want))


def test_mixed_table_as_the_row_writer_writes_it(tmp_path):
    # floats, integers and text (one needing csv quotes) column by column against the
    # general writer row by row: text and integers byte for byte, floats the same doubles
    from wheeliso.io.reports.figure_data import _write_table

    x = _table(500, 2, seed=11)
    n = np.arange(500) - 250
    text = np.resize(np.array(["a", "b, c", 'say "hi"', "rocking (x)", ""]), 500)
    header = ["speed_rpm", "mode", "label", "f_hz"]
    _write_table(tmp_path / "new.csv", header, [x[:, 0], n, text, x[:, 1]])
    _write(tmp_path / "old.csv", header, zip(x[:, 0].tolist(), n.tolist(), text.tolist(),
                                             x[:, 1].tolist(), strict=True))
    new_head, new = _cells(tmp_path / "new.csv")
    old_head, old = _cells(tmp_path / "old.csv")
    assert new_head == old_head == header and len(new) == len(old) == 500
    assert [r[1:3] for r in new] == [r[1:3] for r in old]
    for j in (0, 3):
        np.testing.assert_array_equal(_bits([float(r[j]) for r in new]),
                                      _bits([float(r[j]) for r in old]))
    raw_new = (tmp_path / "new.csv").read_bytes().splitlines()
    raw_old = (tmp_path / "old.csv").read_bytes().splitlines()
    assert [line.count(b'"') for line in raw_new] == [line.count(b'"') for line in raw_old]


def test_empty_mixed_table_is_its_header(tmp_path):
    from wheeliso.io.reports.figure_data import _write_table

    _write_table(tmp_path / "t.csv", ["law", "mode"], [[], []])
    assert (tmp_path / "t.csv").read_bytes() == b"law,mode\n"
