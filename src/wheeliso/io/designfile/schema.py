"""The design-file schema as data: each table's keys as rows.

A :class:`Key` is one row: the key with its unit, default, bounds, the reason a refusal
gives, the text docs/input.md shows and how the resolved design writes it back. A
:class:`Table` holds the rows of one design-file table. Three things read the rows:

* the parsers (:func:`read`, :func:`check_table`): the key's type, range and default,
  with the message naming ``table.key``, the value in the key's unit and the rule;
* the resolved-design writer (:func:`record`): every row either writes its value from
  the parsed object or says why it does not (``unwritten``), so a key cannot be dropped
  silently (tests/cli/test_run_contract.py);
* the docs (``python docs/make_input.py``): the key tables of docs/input.md.

The rows themselves live beside the tables they describe (``schema_wheel.py``,
``schema_run.py``); :data:`wheeliso.io.designfile.schema_tables.TABLES` lists them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile import bounds
from wheeliso.io.designfile.values import (
    check_keys,
    kind_of,
    read_flag,
    read_number,
    read_orders,
    read_vector,
    read_whole,
)

__all__ = ["Limit", "Key", "Table", "REQUIRED", "OMIT", "KINDS", "limit", "value_of",
           "default_of", "read", "check_table", "record", "in_unit", "floats"]


class _Marker:
    def __init__(self, name: str) -> None:
        self._name = name

    def __repr__(self) -> str:
        return self._name


#: A key's default when the design file must give it.
REQUIRED: Any = _Marker("REQUIRED")
#: What a row's ``write`` returns when the resolved design leaves the key out (a rule
#: applies, or another form of the table is written).
OMIT: Any = _Marker("OMIT")

#: How a key's value is read: a finite number, a list of ``size`` numbers, a whole
#: number, one of ``choices``, a boolean, a list of harmonic orders, or a value its own
#: parser reads (a string, a sub-table, rows, a file name: ``other``).
KINDS = ("number", "vector", "whole", "choice", "flag", "orders", "other")


@dataclass(frozen=True)
class Limit:
    """A bound that is a named constant (docs name it): of
    :mod:`wheeliso.io.designfile.bounds` unless ``module`` names another file."""

    name: str
    value: float
    module: str = ""


def limit(name: str) -> Limit:
    """The bound ``name`` of :mod:`wheeliso.io.designfile.bounds` with its value."""
    return Limit(name, getattr(bounds, name))


def value_of(b: Limit | float | None) -> Any:
    """A bound's number (``None`` stays ``None``)."""
    return b.value if isinstance(b, Limit) else b


def in_unit(x: float) -> float:
    """A value converted back from SI to the key's unit: 15 significant digits drop the
    last-bit round-off of the two conversions (3000.0000000000005 rpm -> 3000.0)."""
    return float(f"{float(x):.15g}")


def floats(values: Any) -> list[float]:
    """A vector as the list of floats a design file holds."""
    return [float(v) for v in values]


def default_of(cls: type, field: str) -> Any:
    """The default of the dataclass ``cls``'s ``field``: a default written once, there."""
    for f in dataclasses.fields(cls):
        if f.name == field:
            if f.default is not dataclasses.MISSING:
                return f.default
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
    raise KeyError(f"{cls.__name__}.{field} has no default")


@dataclass(frozen=True)
class Key:
    """One key of a design-file table.

    ``lo``/``hi`` bound the value (each element of a vector); ``lo_open`` makes the lower
    bound strict. ``why`` is the reason a refusal gives (short, as today's messages);
    ``reason`` the longer one docs/input.md gives (default ``why``). ``doc`` says what
    the key is. ``allowed`` words the allowed values where the bounds are not all of it
    (a rule against other keys); ``default_doc`` words a default that is a rule.
    ``write`` gives the key's resolved value from the table's parsed object (``OMIT``
    leaves it out); without it, ``unwritten`` says why the resolved design has no such
    key (its value is written in another key).
    """

    name: str
    kind: str = "number"
    unit: str = ""
    default: Any = REQUIRED
    lo: Limit | float | None = None
    hi: Limit | float | None = None
    lo_open: bool = False
    size: Limit | int | None = None
    names: tuple[str, ...] | None = None
    choices: tuple[str, ...] = ()
    why: str = ""
    reason: str = ""
    doc: str = ""
    allowed: str = ""
    rule: str = ""
    also: tuple[Limit, ...] = ()
    default_doc: str = ""
    write: Callable[[Any], Any] | None = None
    unwritten: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Key {self.name}: kind {self.kind!r} is not one of {KINDS}")
        if (self.write is None) == (not self.unwritten):
            raise ValueError(f"Key {self.name}: give either write or unwritten")


@dataclass(frozen=True)
class Table:
    """The rows of one design-file table (``name`` as in the file: ``wheel.bearing``)."""

    name: str
    keys: tuple[Key, ...]
    doc: str = ""
    #: an array of tables (``[[name]]``): each entry holds these keys
    array: bool = False

    @property
    def names(self) -> set[str]:
        """The keys a design file may give in this table."""
        return {k.name for k in self.keys}

    def __getitem__(self, name: str) -> Key:
        for k in self.keys:
            if k.name == name:
                return k
        raise KeyError(f"{self.name}.{name} is not a row of the schema")


def check_table(table: dict[str, Any], schema: Table) -> None:
    """Refuse a key of ``table`` that is not a row of ``schema``, naming the nearest."""
    check_keys(table, schema.names, f"{schema.name}.")


def read(table: dict[str, Any], schema: Table, name: str, *, where: str | None = None,
         **override: Any) -> Any:
    """The value of ``schema.name.key`` in ``table`` by its row: checked, or the default.

    ``where`` names the table in messages when it is not ``schema.name`` (an entry of an
    array of tables: ``control.compare[2]``). ``override`` replaces fields of the row for
    this reading: a bound that depends on another key (``hi=`` the imbalance a flywheel
    allows), or a default another key gives.
    """
    k = schema[name]
    if override:
        k = dataclasses.replace(k, **override)
    where = schema.name if where is None else where
    default: Any = None if k.default is REQUIRED else k.default
    if k.default is None and k.name not in table:
        return None  # an optional key: absent, a rule or nothing stands for it
    lo, hi = value_of(k.lo), value_of(k.hi)
    if k.kind == "number":
        return read_number(table, k.name, where, default, lo=lo, hi=hi, lo_open=k.lo_open,
                           unit=k.unit, why=k.why)
    if k.kind == "vector":
        return read_vector(table, k.name, where, int(value_of(k.size)), names=k.names, lo=lo,
                           hi=hi, lo_open=k.lo_open, unit=k.unit, why=k.why)
    if k.kind == "whole":
        return read_whole(table, k.name, where, default, lo=1 if lo is None else lo, hi=hi,
                          why=k.why)
    if k.kind == "choice":
        v = table.get(k.name, default)
        if v is not None and (not isinstance(v, str) or v not in k.choices):
            allowed = k.allowed or f"one of {', '.join(k.choices)}"
            raise InputError(f"{where}.{k.name} must be {allowed}, got {kind_of(v)}")
        return v
    if k.kind == "flag":
        return read_flag(table, k.name, where, default)
    if k.kind == "orders":
        return read_orders(table, k.name, where, list(default), hi, int(value_of(k.size)),
                           lo=lo)
    raise TypeError(f"{where}.{k.name} is read by its own parser, not by schema.read")


def record(schema: Table, source: Any) -> dict[str, Any]:
    """The resolved ``[schema.name]`` of ``source`` (the table's parsed object): each
    written row's value, in the rows' order; rows that say ``OMIT`` are left out."""
    out: dict[str, Any] = {}
    for k in schema.keys:
        if k.write is not None:
            v = k.write(source)
            if v is not OMIT:
                out[k.name] = v
    return out
