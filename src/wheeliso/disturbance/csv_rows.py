"""Reading the small CSV tables of disturbances (harmonic tables, broadband PSDs): rows as
mappings of stripped strings, cells as finite numbers, each error one line naming the file,
row and column."""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from wheeliso.errors import InputError

__all__ = ["decimal_number", "number_cell", "read_csv_rows", "table_rows"]

#: A number as a CSV cell writes it: ASCII digits with an optional sign, point and
#: exponent (and nan/inf, refused as not finite by the readers). Python's float() also
#: takes digit separators ("1_0" is 10) and non-ASCII digits (the full-width "\uff11" is
#: 1); a table is a file from someone else, so neither is a number here.
_DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
                      r"|[+-]?(?:nan|inf|infinity)", re.IGNORECASE | re.ASCII)


def decimal_number(text: str) -> float | None:
    """The number ``text`` writes in plain ASCII decimal (surrounding blanks allowed), or
    ``None`` when it writes none (digit separators, non-ASCII digits, words)."""
    t = text.strip()
    return float(t) if _DECIMAL.fullmatch(t) else None


def read_csv_rows(p: Path, what: str, max_bytes: int
                  ) -> tuple[list[str], list[Mapping[str, Any]]]:
    """The header and the rows of the CSV file ``p`` (``what``: "harmonic table", ...);
    blank lines are skipped, a file over ``max_bytes`` is refused."""
    try:
        size = p.stat().st_size
        if size > max_bytes:
            raise InputError(f"{what} {str(p)!r} has {size} bytes; at most {max_bytes}")
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {str(p)!r}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise InputError(f"{what} {str(p)!r} cannot be read ({exc.strerror})") from None
    lines = [row for row in csv.reader(io.StringIO(text)) if any(c.strip() for c in row)]
    if not lines:
        raise InputError(f"{what} {str(p)!r} is empty (no header, no rows)")
    cols = [c.strip() for c in lines[0]]
    rows: list[Mapping[str, Any]] = []
    for r, cells in enumerate(lines[1:], start=1):
        if len(cells) != len(cols):
            raise InputError(f"{what} {str(p)!r}: row {r} has {len(cells)} cells, "
                             f"the header has {len(cols)}")
        rows.append(dict(zip(cols, (c.strip() for c in cells), strict=True)))
    return cols, rows


def number_cell(value: Any, col: str, row: int, where: str) -> float:
    """The finite number in row ``row``, column ``col`` (``where`` prefixes the error)."""
    at = f"{where}row {row}, column {col!r}"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(f"{at}: expected a number, got {value!r}")
    try:
        x = float(value) if not isinstance(value, str) else decimal_number(value)
    except OverflowError:  # a TOML integer of hundreds of digits
        raise InputError(f"{at}: must be finite, got a {len(str(value))}-digit integer"
                         ) from None
    if x is None:
        raise InputError(f"{at}: expected a number in ASCII decimal (digits, point, "
                         f"exponent; no digit separators), got {str(value)[:40]!r}")
    if not math.isfinite(x):
        raise InputError(f"{at}: must be finite, got {value!r}")
    return x


def table_rows(source: str | Path | Iterable[Mapping[str, Any]], what: str, max_bytes: int,
               description: str | None
               ) -> tuple[list[str], list[Mapping[str, Any]], str, str]:
    """Columns, rows, error prefix and description of a table given as a CSV path or as
    rows (``{column: value}`` mappings, as a design file's inline rows)."""
    if isinstance(source, (str, Path)):
        p = Path(source)
        cols, rows = read_csv_rows(p, what, max_bytes)
        desc = f"{what} {p.name}" if description is None else description
        return cols, rows, f"{what} {p.name}: ", desc
    rows = list(source)
    if not all(isinstance(r, Mapping) for r in rows):
        raise InputError(f"{what} rows must be tables (column = value)")
    for i, r in enumerate(rows, start=1):  # a TOML string is no number, "1" neither
        for k, v in r.items():
            if isinstance(v, str):
                raise InputError(f"{what}: row {i}, column {str(k)!r}: expected a number, "
                                 f"got the string {v[:40]!r} (write it without quotes)")
    cols = list(dict.fromkeys(str(k) for r in rows for k in r))
    return cols, rows, f"{what}: ", what if description is None else description
