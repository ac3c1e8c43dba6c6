"""Frozen records that are JSON objects: ``to_json()`` and ``from_json()`` from their types.

Every section of ``summary.json`` is a frozen dataclass deriving from :class:`Record`. Its
fields, in declaration order, are the object's keys (a field's ``key`` metadata names a key
that is not a Python name; ``omit`` drops a key whose value is ``None``; ``flatten`` merges
a ``dict`` field's keys into the object). :meth:`Record.from_json` checks every value
against the field's type (``bool``, ``int``, ``float``, ``str``, ``None``, unions, ``tuple``,
``dict[str, ...]``, nested records, :data:`JsonValue`) and raises :class:`SummaryError`, one
line naming the key's path, on anything else: a summary read back is either the object
that wrote it or an error.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar, TypeVar

from wheeliso.errors import InputError

__all__ = ["JsonValue", "Record", "SummaryError", "key"]

if TYPE_CHECKING:
    from typing import TypeAlias

    JsonValue: TypeAlias = (None | bool | int | float | str | list["JsonValue"]
                            | dict[str, "JsonValue"])
else:
    class JsonValue:
        """Any JSON value (the type checker sees the union): kept as parsed, checked for
        kind and depth only."""

#: Deepest nesting a :data:`JsonValue` may have (a resolved design is 3 deep).
MAX_DEPTH = 32

R = TypeVar("R", bound="Record")


class SummaryError(InputError):
    """A summary that is not one wheeliso writes: the message names the key and the rule."""


def key(name: str | None = None, *, omit: bool = False, flatten: bool = False) -> Any:
    """A field with its JSON key ``name`` (default: the field's name); ``omit``: absent
    when ``None`` (the field defaults to ``None``); ``flatten``: a ``dict`` whose keys
    stand in the object itself, where the field is declared."""
    meta = {"key": name, "omit": omit, "flatten": flatten}
    if omit:
        return dataclasses.field(default=None, metadata=meta)
    return dataclasses.field(metadata=meta)


def _dump(v: Any) -> JsonValue:
    if isinstance(v, Record):
        return v.to_json()
    if isinstance(v, tuple | list):
        return [_dump(x) for x in v]
    if isinstance(v, dict):
        return {k: _dump(x) for k, x in v.items()}
    return v


class Record:
    """Base of the frozen dataclasses that are JSON objects (see the module docstring)."""

    __dataclass_fields__: ClassVar[dict[str, dataclasses.Field[Any]]]

    def to_json(self) -> dict[str, JsonValue]:
        """The record as plain JSON types, keys in field order."""
        out: dict[str, JsonValue] = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.metadata.get("omit") and v is None:
                continue
            if f.metadata.get("flatten"):
                out.update({k: _dump(x) for k, x in v.items()})
                continue
            out[f.metadata.get("key") or f.name] = _dump(v)
        return out

    @classmethod
    def from_json(cls: type[R], data: object, where: str = "summary") -> R:
        """The record ``data`` (what :meth:`to_json` returned, or ``json.loads`` of it)
        holds; :class:`SummaryError` naming the key under ``where`` when it holds
        anything else."""
        if not isinstance(data, Mapping):
            raise SummaryError(f"{where}: expected an object, got {_kind(data)}")
        hints = _hints(cls)
        values: dict[str, Any] = {}
        rest = dict(data)
        flat = None
        for f in dataclasses.fields(cls):
            if f.metadata.get("flatten"):
                flat = f.name
                continue
            name = f.metadata.get("key") or f.name
            if name not in rest:
                if f.metadata.get("omit"):
                    continue
                raise SummaryError(f"{where}: missing key {name!r}")
            values[f.name] = _load(hints[f.name], rest.pop(name), f"{where}.{name}")
        if flat is not None:
            values[flat] = _load(hints[flat], rest, where)
        elif rest:
            raise SummaryError(f"{where}: unknown key {_shown(next(iter(rest)))}; allowed: "
                               + ", ".join(f.metadata.get("key") or f.name
                                           for f in dataclasses.fields(cls)))
        return cls(**values)


_HINTS: dict[type, dict[str, Any]] = {}


def _hints(cls: type) -> dict[str, Any]:
    """The resolved field types of ``cls`` (resolved once per class)."""
    if cls not in _HINTS:
        _HINTS[cls] = typing.get_type_hints(cls)
    return _HINTS[cls]


def _kind(v: object) -> str:
    return {dict: "an object", list: "a list", str: "a string", bool: "a boolean",
            int: "an integer", float: "a number", type(None): "null"}.get(
                type(v), type(v).__name__)


def _shown(k: object) -> str:
    text = repr(k)
    return text if len(text) <= 40 else text[:37] + "..."


def _key(k: object, where: str) -> str:
    if not isinstance(k, str):
        raise SummaryError(f"{where}: a key is {_kind(k)}, not a string")
    return k


def _load(tp: Any, v: object, where: str) -> Any:  # noqa: PLR0911 (one return per kind)
    origin = typing.get_origin(tp)
    if isinstance(tp, type) and issubclass(tp, Record):
        return tp.from_json(v, where)
    if origin is typing.Union or origin is types.UnionType:
        return _union(typing.get_args(tp), v, where)
    if origin is tuple:
        if not isinstance(v, list):
            raise SummaryError(f"{where}: expected a list, got {_kind(v)}")
        item = typing.get_args(tp)[0]
        return tuple(_load(item, x, f"{where}[{i}]") for i, x in enumerate(v))
    if origin is dict:
        if not isinstance(v, dict):
            raise SummaryError(f"{where}: expected an object, got {_kind(v)}")
        item = typing.get_args(tp)[1]
        return {_key(k, where): _load(item, x, f"{where}[{_shown(k)}]") for k, x in v.items()}
    if tp is JsonValue:
        _check_json(v, where, 0)
        return v
    return _scalar(tp, v, where)


def _union(options: tuple[Any, ...], v: object, where: str) -> Any:
    if v is None and type(None) in options:
        return None
    errors = []
    for tp in options:
        if tp is type(None):
            continue
        try:
            return _load(tp, v, where)
        except SummaryError as e:
            errors.append(str(e))
    raise SummaryError(errors[0] if len(errors) == 1 else
                       f"{where}: {_kind(v)} is none of the allowed kinds")


def _scalar(tp: Any, v: object, where: str) -> Any:
    if tp is float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise SummaryError(f"{where}: expected a number, got {_kind(v)}")
        if not math.isfinite(v):
            raise SummaryError(f"{where}: {v} is not a finite number")
        return v  # an integer stays one: written back, it is the same text
    if tp is int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise SummaryError(f"{where}: expected an integer, got {_kind(v)}")
        return v
    if tp in (bool, str):
        if not isinstance(v, tp):
            raise SummaryError(f"{where}: expected {_kind(tp())}, got {_kind(v)}")
        return v
    if tp is type(None):
        if v is not None:
            raise SummaryError(f"{where}: expected null, got {_kind(v)}")
        return None
    raise TypeError(f"{where}: no JSON form for the type {tp!r}")  # our bug, not the file's


def _check_json(v: object, where: str, depth: int) -> None:
    if depth > MAX_DEPTH:
        raise SummaryError(f"{where}: nested deeper than {MAX_DEPTH} levels")
    if isinstance(v, dict):
        for k, x in v.items():
            _check_json(x, f"{where}[{_shown(_key(k, where))}]", depth + 1)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            _check_json(x, f"{where}[{i}]", depth + 1)
    elif isinstance(v, float) and not math.isfinite(v):
        raise SummaryError(f"{where}: {v} is not a finite number")
    elif v is not None and not isinstance(v, bool | int | float | str):
        raise SummaryError(f"{where}: {_kind(v)} is not a JSON value")
