"""Reading one design-file value: type, finiteness and range, errors naming the key.

Each reader takes the TOML table, the key and where the table sits (``"wheel"``), and
raises :class:`~wheeliso.errors.InputError` naming ``where.key``, the value in the key's
unit and what is allowed.
"""

from __future__ import annotations

import difflib
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.bounds import (
    MAX_LENGTH_M,
    MAX_SPEED_RPM,
)
from wheeliso.reading import MAX_QUOTED_PATH
from wheeliso.user_text import FORMULA_STARTS, check_text

__all__ = [
    "check_keys",
    "read_table",
    "kind_of",
    "as_float",
    "check_range",
    "read_number",
    "read_positive",
    "read_vector",
    "read_whole",
    "read_ints",
    "build",
    "read_choice",
    "read_flag",
    "check_speed_rpm",
    "read_height",
    "design_relative_file",
    "named_file",
    "FORMULA_STARTS",
    "check_label",
]


def check_keys(table: dict[str, Any], allowed: set[str], where: str) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, sorted(allowed), n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}? (units are part of the key)" if close else ""
            raise InputError(
                f"unknown key {quoted(where + key)}{hint}; allowed keys: "
                f"{', '.join(sorted(allowed))}"
            )


def check_label(value: Any, key: str, longest: int) -> str:
    """``value`` as a label the reports and CSVs show: a string that
    :func:`wheeliso.user_text.check_text` takes (one printable line of 1 to ``longest``
    characters not starting with one of :data:`FORMULA_STARTS`)."""
    if not isinstance(value, str):
        raise InputError(f"{key} must be a string, got {kind_of(value)}; allowed: one "
                         f"printable line of 1 to {longest} characters")
    return check_text(value, key, longest)


def read_table(data: dict[str, Any], key: str, required: bool) -> dict[str, Any]:
    if key not in data:
        if required:
            raise InputError(f"missing table [{key}]")
        return {}
    value = data[key]
    if not isinstance(value, dict):
        raise InputError(f"[{key}] must be a table, got {kind_of(value)}")
    return value


def kind_of(v: Any) -> str:
    """A value's TOML kind, for messages."""
    if isinstance(v, bool):
        return f"the boolean {str(v).lower()}"
    if isinstance(v, dict):
        return "a table"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, str):
        return f"the string {quoted(v)}"
    return quoted(v)


def as_float(v: Any, name: str) -> float:
    """A finite float from a TOML number (bool is not a number here)."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise InputError(f"{name} must be a number, got {kind_of(v)}")
    try:
        x = float(v)
    except OverflowError:
        raise InputError(f"{name} must be a finite number, got a {len(str(abs(v)))}-digit "
                         "integer") from None
    if not math.isfinite(x):
        raise InputError(f"{name} must be a finite number, got {quoted(v)}")
    return x


def check_range(x: float, name: str, lo: float | None, hi: float | None, *, lo_open: bool,
              unit: str, why: str) -> float:
    """Refuse ``x`` outside ``(lo or [lo) .. hi]``; the message gives the range and why."""
    low_bad = lo is not None and (x <= lo if lo_open else x < lo)
    if low_bad or (hi is not None and x > hi):
        u = f" {unit}" if unit else ""
        left = "" if lo is None else f"{'>' if lo_open else '>='} {lo:g}{u}"
        right = "" if hi is None else f"<= {hi:g}{u}"
        allowed = " and ".join(t for t in (left, right) if t)
        reason = f" ({why})" if why else ""
        raise InputError(f"{name} must be {allowed}{reason}, got {x:g}{u}")
    return x


def read_number(table: dict[str, Any], key: str, where: str, default: float | None = None, *,
            lo: float | None = None, hi: float | None = None, lo_open: bool = False,
            unit: str = "", why: str = "") -> float:
    """``where.key`` as a finite float in the given range (``default`` if absent)."""
    name = f"{where}.{key}"
    if key not in table:
        if default is None:
            raise InputError(f"missing key {name}")
        return default
    return check_range(as_float(table[key], name), name, lo, hi, lo_open=lo_open, unit=unit,
                     why=why)


def read_positive(table: dict[str, Any], key: str, where: str, default: float | None, hi: float,
              unit: str, why: str = "", lo: float = 0.0) -> float:
    """``where.key`` finite, > 0 (or >= ``lo`` when ``lo`` > 0) and <= ``hi``."""
    return read_number(table, key, where, default, lo=lo, hi=hi, lo_open=lo == 0.0, unit=unit,
                   why=why)


def read_vector(table: dict[str, Any], key: str, where: str, n: int, *,
            names: tuple[str, ...] | None = None, lo: float | None = None,
            hi: float | None = None, lo_open: bool = False, unit: str = "",
            why: str = "") -> tuple[float, ...]:
    """``where.key`` as a list of ``n`` finite numbers, each in the given range."""
    full = f"{where}.{key}"
    if key not in table:
        raise InputError(f"missing key {full}")
    v = table[key]
    if not isinstance(v, list) or len(v) != n:
        got = f"a list of {len(v)}: {quoted(v)}" if isinstance(v, list) else kind_of(v)
        raise InputError(f"{full} must be a list of {n} numbers, got {got}")
    out = []
    for i, x in enumerate(v):
        label = f"{full}[{i}]" + (f" ({names[i]})" if names else "")
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise InputError(f"{full} must be a list of {n} numbers, got {quoted(v)}")
        out.append(check_range(as_float(x, label), label, lo, hi, lo_open=lo_open, unit=unit,
                             why=why))
    return tuple(out)


def read_whole(table: dict[str, Any], key: str, where: str, default: int, lo: int = 1,
           hi: int | None = None, why: str = "") -> int:
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo or (hi is not None and v > hi):
        allowed = f"a whole number >= {lo}" if hi is None else f"a whole number in [{lo}, {hi}]"
        reason = f" ({why})" if why else ""
        raise InputError(f"{where}.{key} must be {allowed}{reason}, got {kind_of(v)}")
    return v


def read_ints(table: dict[str, Any], key: str, where: str, default: list[int], lo: int, hi: int,
          what: str, max_len: int | None = None) -> tuple[int, ...]:
    """A non-empty list of distinct whole numbers in [lo, hi]."""
    v = table.get(key, default)
    bad = (not isinstance(v, list) or not v
           or any(isinstance(k, bool) or not isinstance(k, int) or not lo <= k <= hi
                  for k in v))
    if bad:
        raise InputError(f"{where}.{key} must be a non-empty list of {what}, each "
                         f"{lo}-{hi}, got {quoted(v)}")
    if len(set(v)) != len(v):
        raise InputError(f"{where}.{key} must not repeat a value, got {quoted(v)}")
    if max_len is not None and len(v) > max_len:
        raise InputError(f"{where}.{key} may hold at most {max_len} values, got {len(v)}")
    return tuple(v)


def build(where: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
    try:
        return fn(*args, **kwargs)
    except InputError as exc:
        raise InputError(f"[{where}] {exc}") from None


def read_choice(table: dict[str, Any], key: str, where: str, allowed: tuple[str, ...],
            default: str | None) -> str | None:
    v = table.get(key, default)
    if v is not None and (not isinstance(v, str) or v not in allowed):
        raise InputError(f"{where}.{key} must be one of {', '.join(allowed)}, got {kind_of(v)}")
    return v


def read_flag(table: dict[str, Any], key: str, where: str, default: bool) -> bool:
    v = table.get(key, default)
    if not isinstance(v, bool):
        raise InputError(f"{where}.{key} must be true or false, got {kind_of(v)}")
    return v


def check_speed_rpm(x: float, name: str, kind: str) -> float:
    """A spin speed [rpm]: ``|x| <= MAX_SPEED_RPM``; an MWA spins one way (>= 0)."""
    check_range(abs(x), f"|{name}|", None, MAX_SPEED_RPM, lo_open=False, unit="rpm",
              why="above any built flywheel")
    if kind == "MWA" and x < 0:
        raise InputError(f"{name} = {x:g} rpm: an MWA spins in one direction, speeds must be "
                         f">= 0 (use wheel.kind = \"RWA\" for a wheel that reverses)")
    return x


def read_height(table: dict[str, Any], key: str, where: str, default: float | None, *,
            positive: bool = False, signed: bool = False) -> float:
    """A height on the spin axis [m]: ``|h| <= MAX_LENGTH_M``; >= 0 or > 0 unless signed."""
    lo = -MAX_LENGTH_M if signed else 0.0
    return read_number(table, key, where, default, lo=lo, hi=MAX_LENGTH_M, lo_open=positive,
                   unit="m")



def read_orders(table: dict[str, Any], key: str, where: str, default: list[float],
                hi: float, max_len: int, lo: float) -> tuple[float, ...]:
    """A non-empty list of at most ``max_len`` distinct finite numbers in [lo, hi], whole
    or fractional (harmonic orders), kept as given (ints stay ints)."""
    v = table.get(key, default)
    bad = (not isinstance(v, list) or not v
           or any(isinstance(k, bool) or not isinstance(k, int | float)
                  or not math.isfinite(k) or not lo <= k <= hi for k in v))
    if bad:
        raise InputError(f"{where}.{key} must be a non-empty list of numbers (whole or "
                         f"fractional), each >= {lo:g} and <= {hi:g}, got {quoted(v)}")
    if len(set(v)) != len(v):
        raise InputError(f"{where}.{key} must not repeat a value, got {quoted(v)}")
    if len(v) > max_len:
        raise InputError(f"{where}.{key} may hold at most {max_len} values, got {len(v)}")
    return tuple(v)


def named_file(value: str, key: str, folder: Path, by: str = "design file") -> Path:
    """``folder / value``: the file ``value`` that a file in ``folder`` (a ``by``: design
    file, study file) names at ``key``, when it lies inside that folder: a relative path,
    no ``..`` part, and no symbolic link among its folders below ``folder`` (the file
    itself is refused as a link by :func:`wheeliso.reading.read_input`). A file from
    someone else must not make wheeliso read ``~/.ssh/id_rsa`` (docs/input.md, "What
    wheeliso refuses, and why")."""
    shown = f"{key} = {quoted(value, MAX_QUOTED_PATH)}"
    copy = f"copy the file next to the {by} and name it there"
    parts = Path(value).parts
    if Path(value).is_absolute() or Path(value).drive:
        raise InputError(f"{shown} is an absolute path; a {by} names files in its own folder "
                         f"only (a relative path, no '..'): {copy}")
    if ".." in parts:
        raise InputError(f"{shown} leaves the {by}'s folder ('..'); a {by} names files in "
                         f"its own folder only: {copy}")
    here = folder
    for part in parts[:-1]:
        here = here / part
        if os.path.islink(here):  # False for a missing part: its reader says so
            raise InputError(f"{shown}: its folder {quoted(part, MAX_QUOTED_PATH)} is a "
                             "symbolic link; wheeliso reads no link it did not make: "
                             f"{copy}")
    return folder / value


def design_relative_file(value: Any, key: str, folder: Path | None,
                         what: str = "a CSV file") -> Path:
    """The file a design-file key names (``key`` as the user wrote it, e.g.
    ``disturbance.harmonics_csv``): inside the design file's ``folder``
    (:func:`named_file`); ``None`` when the design was not read from a file (a script's
    own design), when an absolute path is read as given. Whether it is a readable
    regular file is said by its reader (:func:`wheeliso.reading.read_input`)."""
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"{key} must be the name of {what}, got {kind_of(value)}")
    path = Path(value)
    if folder is not None:
        path = named_file(value, key, folder)
    elif not path.is_absolute():
        raise InputError(f"{key} = {quoted(value, MAX_QUOTED_PATH)} is relative, but the "
                         "design was not read from a file; give an absolute path")
    try:
        os.fsencode(path)
    except UnicodeEncodeError:  # a C locale without UTF-8 mode: ASCII file names only
        raise InputError(f"{key} = {quoted(value, MAX_QUOTED_PATH)} cannot be named in this "
                         f"system's file-name encoding ({sys.getfilesystemencoding()}, from "
                         "the locale); run wheeliso under a UTF-8 locale (LC_ALL=C.UTF-8) "
                         "or with PYTHONUTF8=1") from None
    return path


def rows_or_csv(d: dict[str, Any], section: str, rows_key: str, csv_key: str,
                folder: Path | None, read: Callable[..., Any], *, what: str, per: str) -> Any:
    """A table a design-file section gives either inline (``[[<section>.<rows_key>]]``
    rows) or as a CSV file (``<csv_key>``, relative to the design file), read by ``read``
    (rows or a path; ``description=`` for rows); ``None`` when it gives neither.
    ``what`` names the table ("harmonic table"), ``per`` what one row is ("harmonic")."""
    if csv_key in d and rows_key in d:
        raise InputError(f"give either {section}.{csv_key} (a CSV file) or "
                         f"[[{section}.{rows_key}]] rows, not both")
    if rows_key in d:
        rows = d[rows_key]
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            raise InputError(f"{section}.{rows_key} must be [[{section}.{rows_key}]] rows "
                             f"(one table per {per}), got {kind_of(rows)}")
        try:
            return read(rows, description=f"{what} (design file)")
        except InputError as exc:
            raise InputError(f"[[{section}.{rows_key}]]: {exc}") from None
    if csv_key not in d:
        return None
    path = design_relative_file(d[csv_key], f"{section}.{csv_key}", folder)
    try:
        return read(path)
    except InputError as exc:
        raise InputError(f"{section}.{csv_key}: {exc}") from None
