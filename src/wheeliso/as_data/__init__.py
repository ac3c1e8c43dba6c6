"""Results leave Python as data, and come back: the one seam behind every result type's
``to_xarray``, ``to_dataframe``, ``save``/``load``, short ``repr`` and ``_repr_html_``.

A result type is a frozen dataclass that inherits :class:`AsData` and declares, as data,
the dimension names and the unit of its array fields (``_dims``, ``_units``). Nothing
else is written per type: the conversion walks the dataclass tree (nested dataclasses,
dicts, lists, tuples, numpy arrays and scalars, scipy sparse arrays, python-control
state-space systems, pandas DataFrames of numbers and text,
``str``/``int``/``float``/``complex``/``bool``/``None``).

**The file** (``save``) is netCDF-3, written by scipy's writer (no HDF5 library): one
variable per numeric array, named by its path in the tree (``campbell.eigenvalues``;
a complex array as ``<path>.real`` and ``<path>.imag``), with its ``units``; and the
tree's structure, its labels and scalars in the dataset attribute ``wheeliso_tree``
(JSON, ASCII). Floats are written with all their digits (JSON's ``repr``), arrays as
their doubles, so :meth:`AsData.load` gives back every array bit for bit and every
scalar and label exactly. No pickle: a file names the wheeliso dataclasses it holds, and
loading accepts only those (nothing else is imported, no constructor or solver runs:
the saved fields are set as they were).
"""

from __future__ import annotations

import dataclasses
import html
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import numpy as np

from wheeliso.as_data.codec import _Decoder, _dumps, _Encoder
from wheeliso.errors import InputError

__all__ = ["AsData", "TREE_ATTR", "load_result"]

#: The dataset attribute holding the tree (module docstring).
TREE_ATTR = "wheeliso_tree"
_FORMAT = "wheeliso-result-1"
_EXTRA = "pip install 'wheeliso[netcdf]'"

T = TypeVar("T", bound="AsData")


def _xarray(what: str) -> Any:
    try:
        import xarray
    except ImportError:
        raise InputError(f"{what} needs xarray: {_EXTRA}") from None
    return xarray


class AsData:
    """Mixin of a frozen result dataclass: its data out of Python and back.

    Class attributes (data, not code) a result type may declare:

    ``_dims``
        ``{field: (dimension, ...)}``: the dimension names of an array field (each
        prefixed with the object's path in the dataset, so two objects' speed grids stay
        apart). Undeclared arrays get ``<path>.d0``, ``<path>.d1``, ...
    ``_units``
        ``{field: unit}``: the ``units`` attribute of the field's variable.
    ``_coords``
        ``{dimension: field}``: the field that labels a dimension (``"output":
        "output_names"``, ``"speed": "speeds"``), its coordinate in :meth:`to_xarray`.
    """

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {}
    _units: ClassVar[Mapping[str, str]] = {}
    _coords: ClassVar[Mapping[str, str]] = {}

    # -- tables -----------------------------------------------------------------------
    def _table(self) -> dict[str, Any]:
        """Columns of :meth:`to_dataframe`, units in the names (a result that is one table
        declares it here)."""
        raise InputError(f"{type(self).__name__} has no single table; use to_xarray()")

    def to_dataframe(self) -> Any:
        """The result's table as a ``pandas.DataFrame``, units in the column names
        (``speed_rpm``, ``Fx_out_N``, ...; needs the ``netcdf`` extra's pandas)."""
        _xarray("to_dataframe()")
        import pandas as pd

        return pd.DataFrame(self._table())

    def to_xarray(self) -> Any:
        """Every array of the result as one ``xarray.Dataset`` (complex arrays kept
        complex), each with its ``units``; scalars and labels in ``attrs`` under their
        path, and the whole tree in ``attrs["wheeliso_tree"]``."""
        xr = _xarray("to_xarray()")
        enc = _Encoder(for_file=False)
        tree = enc.node(self, "")
        ds = xr.Dataset({k: (dims, a, attrs) for k, (dims, a, attrs) in enc.arrays.items()},
                        attrs={**enc.scalars, TREE_ATTR: _dumps(tree)})
        return ds

    # -- file -------------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Write the result as netCDF-3 (module docstring); returns the path.

        :meth:`load` of the file gives back an equal result, every array bit for bit."""
        xr = _xarray("save()")
        enc = _Encoder(for_file=True)
        tree = enc.node(self, "")
        ds = xr.Dataset({k: (dims, a, attrs) for k, (dims, a, attrs) in enc.arrays.items()},
                        attrs={TREE_ATTR: _dumps(tree), "format": _FORMAT})
        out = Path(path)
        if out.is_symlink():
            raise InputError(f"{out}: is a symbolic link; save() writes through none")
        ds.to_netcdf(out, engine="scipy", format="NETCDF3_64BIT",
                     encoding={k: {"_FillValue": None} for k in ds.data_vars})
        return out

    @classmethod
    def load(cls: type[T], path: str | Path) -> T:
        """Read a file written by :meth:`save`; it must hold a ``cls``."""
        obj = load_result(path)
        if not isinstance(obj, cls):
            raise InputError(f"{path}: holds a {type(obj).__name__}, not a {cls.__name__}")
        return obj

    # -- display ----------------------------------------------------------------------
    def _summary(self) -> list[tuple[str, str]]:
        """``(label, value)`` rows of the short ``repr`` and of ``_repr_html_``; by
        default one row per field, an array by its dtype and shape."""
        return [(f.name, _brief(getattr(self, f.name)))
                for f in dataclasses.fields(self)]  # type: ignore[arg-type]

    def __repr__(self) -> str:
        rows = self._summary()
        width = max((len(k) for k, _ in rows), default=0)
        body = "".join(f"\n  {k:<{width}}  {v}" for k, v in rows)
        return f"{type(self).__name__}:{body}"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th>"
                       f"<td style='text-align:left'>{html.escape(v)}</td></tr>"
                       for k, v in self._summary())
        return (f"<table><caption style='text-align:left'><b>"
                f"{html.escape(type(self).__name__)}</b></caption>{rows}</table>")


def _brief(v: Any, limit: int = 60) -> str:
    """A value in a few characters: an array as dtype and shape, a result by its type."""
    if isinstance(v, np.ndarray):
        return f"array {v.dtype} {v.shape}"
    if dataclasses.is_dataclass(v):
        return type(v).__name__
    if isinstance(v, dict):
        keys = ", ".join(map(str, v))
        return f"dict of {len(v)}: {keys[:limit]}{'...' if len(keys) > limit else ''}"
    if isinstance(v, list | tuple) and any(dataclasses.is_dataclass(x) for x in v):
        return f"{type(v).__name__} of {len(v)} {type(v[0]).__name__}"
    text = repr(v)
    return text if len(text) <= limit else text[:limit] + "..."


def load_result(path: str | Path) -> Any:
    """The result saved in ``path`` by :meth:`AsData.save`, whatever its type."""
    xr = _xarray("load()")
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file")
    try:
        with xr.open_dataset(p, engine="scipy", decode_cf=False,
                             mask_and_scale=False) as ds:
            ds.load()
    except (OSError, ValueError, TypeError) as exc:
        raise InputError(f"{p}: not a netCDF-3 file ({type(exc).__name__})") from None
    if ds.attrs.get("format") != _FORMAT or TREE_ATTR not in ds.attrs:
        raise InputError(f"{p}: not a result written by save() (no {TREE_ATTR!r})")
    try:
        tree = json.loads(ds.attrs[TREE_ATTR])
    except (ValueError, RecursionError):
        raise InputError(f"{p}: its {TREE_ATTR!r} is not JSON of a result") from None
    try:
        return _Decoder(ds, str(p)).node(tree)
    except InputError:
        raise
    except (KeyError, TypeError, ValueError, AttributeError, IndexError,
            RecursionError) as exc:
        raise InputError(f"{p}: damaged tree ({type(exc).__name__}); "
                         "not a file written by save()") from None
