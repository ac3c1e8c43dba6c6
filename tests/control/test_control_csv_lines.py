"""The long CSVs' lines (io/reports/figure_data._float_lines, what the five control
records are written with): a flat orjson array whose every row-th comma becomes the line
end gives the bytes of the rows' ``[[..],[..]]`` with ``],[`` replaced (the rule before
issue 28's last round, written out here as the reference), for every shape that has rows,
the values that are not finite and random bit patterns."""

from __future__ import annotations

import numpy as np
import orjson
import pytest

from wheeliso.io.reports.figure_data import _float_lines


def _rows_replaced(data: np.ndarray) -> bytes:
    text = orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)[2:-2].replace(b"],[", b"\n")
    words = iter("nan" if np.isnan(v) else ("inf" if v > 0 else "-inf")
                 for v in data[~np.isfinite(data)])
    pieces = text.split(b"null")
    out = pieces[0]
    for p in pieces[1:]:
        out += next(words).encode() + p
    return out + b"\n"


@pytest.mark.parametrize("shape", [(1, 1), (1, 6), (6, 1), (2, 2), (257, 59)])
def test_lines_as_the_rows_replaced(shape):
    rng = np.random.default_rng(sum(shape))
    a = rng.normal(size=shape) * 10.0 ** rng.uniform(-300, 300, size=shape)
    assert bytes(_float_lines(a)) == _rows_replaced(a)
    a.flat[::5], a.flat[1::7], a.flat[2::9], a.flat[3::4] = np.nan, np.inf, -np.inf, -0.0
    assert bytes(_float_lines(a)) == _rows_replaced(a)


def test_random_bit_patterns():
    bits = np.random.default_rng(7).integers(0, 2**63, size=(400, 13), dtype=np.int64)
    a = bits.view(np.float64) * np.where(np.arange(13) % 2, -1.0, 1.0)
    assert bytes(_float_lines(a)) == _rows_replaced(a)
    assert _float_lines(np.zeros((0, 3))) == b""
