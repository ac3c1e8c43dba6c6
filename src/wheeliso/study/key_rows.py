"""A study parameter's schema row: what the design-file schema says about a varied key.

A ``[platform]`` key is a row of the base design's isolator's table
(``IsolatorFormat.table`` of :data:`wheeliso.io.designfile.isolators.ISOLATORS`, the
isolator chosen as the parser chooses it: ``platform.isolator`` or the keys), any other
table's key a row of :data:`wheeliso.io.designfile.schema_tables.TABLES`. So every
numeric key of every registered isolator (the hexapod's strut stiffness, its heights,
a mount set's stiffnesses, a toy's) is a study parameter with no list here: its unit,
its bounds and its default come from its row. A key of no row (an isolator registered
without a table, a sub-table with its own parser) stays a study parameter as before: the
unit from the key's suffix, its range checked by parsing its ends.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile.schema import OMIT, REQUIRED, Key, Table, read, value_of

__all__ = ["KeyRow", "check_in_row", "key_row", "numeric_keys", "row_keys"]

#: The row kinds a study can vary: a number, a whole number, an entry of a vector.
NUMERIC = ("number", "whole", "vector")


@dataclass(frozen=True)
class KeyRow:
    """The row of a varied key, read for a study.

    ``unit`` is the row's unit (the key's suffix when the row names none), ``default``
    its number when the design file leaves the key out (``None``: the row's default is a
    rule or required), ``whole`` a whole-number key; its bounds are the row's
    (:func:`check_in_row`)."""

    table: str
    key: Key
    unit: str
    default: float | None
    whole: bool


def _tables(document: Mapping[str, Any]) -> list[Table]:
    from wheeliso.io.designfile.isolators import table_format
    from wheeliso.io.designfile.schema_tables import TABLES

    out = list(TABLES)
    p = document.get("platform")
    if isinstance(p, Mapping):
        fmt = table_format(p)
        if fmt.table is not None:
            out.append(fmt.table)
    return out


def _split(key: str) -> tuple[str, str, bool]:
    base, bracket, _ = key.partition("[")
    table, _, leaf = base.rpartition(".")
    return table, leaf, bool(bracket)


def key_row(document: Mapping[str, Any], key: str) -> KeyRow | None:
    """The row of ``key`` (``platform.strut_stiffness_N_per_m``) in the base design
    ``document``, or None when no schema row describes it. A row that is not a number
    (a choice, a flag, a file name, a sub-table) is refused in one line naming the key."""
    from wheeliso.study.seam import key_unit

    table, leaf, indexed = _split(key)
    row = next((t for t in _tables(document) if t.name == table and leaf in t.names), None)
    if row is None:
        return None
    k = row[leaf]
    if k.kind not in NUMERIC or (k.kind == "vector") != indexed:
        what = (f"a list: vary one entry, {key}[0]" if k.kind == "vector" else
                "a number, not a list" if indexed and k.kind in NUMERIC else
                f"a {k.kind} key ({', '.join(k.choices)})" if k.choices else
                "not a number" if k.kind == "other" else f"a {k.kind} key, not a number")
        numbers = ", ".join(numeric_keys(row)) or "none"
        raise InputError(f"study.parameters {key}: {table}.{leaf} is {what}; the numeric "
                         f"keys of [{table}] are {numbers}")
    default = value_of(k.default)
    number = (not isinstance(default, bool) and isinstance(default, int | float)
              and default is not REQUIRED and default is not OMIT)
    return KeyRow(table=table, key=k, unit=k.unit or key_unit(key),
                  default=float(default) if number and not indexed else None,
                  whole=k.kind == "whole")


def numeric_keys(table: Table) -> tuple[str, ...]:
    """The keys of ``table`` a study can vary (its number, whole-number and vector rows;
    a vector's by its entries, ``key[i]``)."""
    return tuple(f"{table.name}.{k.name}" + ("[i]" if k.kind == "vector" else "")
                 for k in table.keys if k.kind in NUMERIC)


def row_keys(document: Mapping[str, Any]) -> tuple[str, ...]:
    """Every key of a schema row a study of ``document`` can vary (``[platform]``'s by
    the base design's isolator), for the hint of a misspelt key."""
    return tuple(k for t in _tables(document) for k in numeric_keys(t))


def check_in_row(row: KeyRow, document: Mapping[str, Any], key: str, label: str,
                 v: float) -> None:
    """Refuse ``v`` (an end of the parameter's range, its ``label``) that the key's row
    refuses, in one line naming the key, with the design file's own words for it (the row
    read alone, :func:`wheeliso.io.designfile.schema.read`: its type and its bounds; a
    rule coupling it with other keys is left to the design's parse)."""
    table, leaf, indexed = _split(key)
    value: Any = v
    if indexed:  # the entry in the base design's list (or the row's default list)
        node: Any = document
        for part in table.split("."):
            node = node.get(part, {}) if isinstance(node, Mapping) else {}
        base = node.get(leaf) if isinstance(node, Mapping) else None
        base = list(base) if isinstance(base, list) else list(value_of(row.key.default) or ())
        index = int(key.rsplit("[", 1)[1].rstrip("]"))
        if index >= len(base):
            return  # no such entry: the parse of the nominal design says so
        base[index] = v
        value = base
    elif row.whole and float(v).is_integer():
        value = int(v)
    try:
        read({leaf: value}, Table(table, (row.key,)), leaf)
    except InputError as exc:
        unit = "" if row.unit == "-" else f" {row.unit}"
        raise InputError(f"study.parameters {key}: {label} = {v:g}{unit} is outside the "
                         f"key's range: {exc}") from None
