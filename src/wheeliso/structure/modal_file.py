"""The structure file: a :class:`ModalStructure` saved and loaded, netCDF-3 or CSV.

:func:`save_structure` writes netCDF-3 through xarray's scipy engine (as ``analyze
--netcdf`` and the results' ``save`` do: no HDF5 library; the ``netcdf`` extra brings
xarray), :func:`load_structure` reads it with scipy's reader under that engine (no xarray
imported), or the CSV variant (:mod:`wheeliso.structure.modal_csv`) when the path ends in
``.csv``. :func:`load_structure` tells the two apart from the file's first bytes.

The netCDF file (docs/structure.md, "The file"): dimensions ``mode`` (N), ``node``,
``axis`` (x y z) and, with residual flexibility, ``interface_dof`` and
``interface_dof_col`` (6 per interface node); every variable carries ``units``, checked on
loading:

========================  ============================  ==================================
variable                  dims                          units
========================  ============================  ==================================
``frequency``             mode                          ``Hz``
``damping_ratio``         mode                          ``1``
``node_position``         node, axis                    ``m``
``translation_shape``     node, axis, mode              ``kg-1/2``
``rotation_shape``        node, axis, mode              ``rad kg-1/2 m-1``
``generalised_mass``      mode (optional)               ``1``
``residual_flexibility``  interface_dof, _col (opt.)    :data:`FLEXIBILITY_UNITS`
========================  ============================  ==================================

and the coordinate ``node`` (the names); attributes ``format`` (:data:`FORMAT`), ``name``,
``interface_nodes`` and ``output_nodes`` (names separated by spaces).

Reading a file someone else made: it must be a regular file and not a symbolic link
(opened with ``O_NOFOLLOW``: a structure file is binary data handed between teams, and a
link in a shared folder could point anywhere), at most :data:`MAX_STRUCTURE_BYTES`; the
dimensions are bounded by :data:`~wheeliso.structure.modal_model.MAX_MODES` and
:data:`~wheeliso.structure.modal_model.MAX_NODES`; every value is checked as
:class:`ModalStructure` checks it. Errors are one line naming the file and the variable;
no file content is echoed but the numbers and node names found wrong.
"""

from __future__ import annotations

import errno
import io
import os
import stat
import struct
from pathlib import Path
from typing import Any

import numpy as np

from wheeliso.errors import InputError, quoted
from wheeliso.reading import MAX_QUOTED_PATH
from wheeliso.structure.modal_model import (
    MAX_MODES,
    MAX_NODES,
    MAX_SHAPE_VALUES,
    FloatArray,
    ModalStructure,
)

__all__ = ["FLEXIBILITY_UNITS", "FORMAT", "MAX_STRUCTURE_BYTES", "UNITS", "file_label",
           "load_structure", "read_structure_bytes", "save_structure", "write_new_bytes"]

#: The ``format`` attribute of a structure file.
FORMAT = "wheeliso-structure-1"
#: The units of the residual flexibility's entries, by the dofs they relate.
FLEXIBILITY_UNITS = "m N-1 | rad N-1 | rad N-1 m-1 (force->translation | cross | moment->rotation)"
#: The ``units`` each variable must carry.
UNITS: dict[str, str] = {
    "frequency": "Hz", "damping_ratio": "1", "node_position": "m",
    "translation_shape": "kg-1/2", "rotation_shape": "rad kg-1/2 m-1",
    "generalised_mass": "1", "residual_flexibility": FLEXIBILITY_UNITS,
}
_DIMS: dict[str, tuple[str, ...]] = {
    "frequency": ("mode",), "damping_ratio": ("mode",), "node_position": ("node", "axis"),
    "translation_shape": ("node", "axis", "mode"), "rotation_shape": ("node", "axis", "mode"),
    "generalised_mass": ("mode",), "residual_flexibility": ("interface_dof",
                                                            "interface_dof_col"),
}
_OPTIONAL = ("generalised_mass", "residual_flexibility")
#: ModalStructure's field -> the file's variable, to name the variable in its errors.
_FIELD_VAR = {"frequencies_hz": "frequency", "damping_ratios": "damping_ratio",
              "generalised_masses": "generalised_mass", "node_positions_m": "node_position"}
#: Largest structure file [bytes]: the shapes at MAX_SHAPE_VALUES doubles (96 MB) and
#: room for the rest (the names, the residual flexibility of up to 100 interface nodes).
MAX_STRUCTURE_BYTES = 8 * MAX_SHAPE_VALUES + 32_000_000
_NETCDF3 = (b"CDF\x01", b"CDF\x02")
_HDF5 = b"\x89HDF"


def file_label(path: str | Path) -> str:
    """``structure file '/path/bus.nc'``: how errors name a structure file."""
    return f"structure file {quoted(str(path), MAX_QUOTED_PATH)}"


def _xarray(what: str) -> Any:
    try:
        import xarray
    except ImportError:
        raise InputError(f"{what} needs xarray: pip install 'wheeliso[netcdf]'") from None
    return xarray


# --------------------------------------------------------------------------- files
def read_structure_bytes(path: str | Path, max_bytes: int = MAX_STRUCTURE_BYTES) -> bytes:
    """The bytes of the regular file ``path`` (not a symbolic link), at most
    ``max_bytes``; opened non-blocking so a FIFO swapped in cannot hang the read."""
    p = Path(path)
    name = file_label(p)
    flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY
    try:
        st = os.lstat(p)
        if stat.S_ISLNK(st.st_mode):
            raise InputError(f"{name} is a symbolic link; a structure file is read only "
                             "from a regular file (links are not followed)")
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{name} is not a regular file (a folder, FIFO, device or "
                             "socket)")
        fd = os.open(p, flags)
    except InputError:
        raise
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError(f"{name} is a symbolic link; links are not followed") from None
        if exc.errno in (errno.ENOENT, errno.ENOTDIR):
            raise InputError(f"{name} does not exist") from None
        raise InputError(f"{name} cannot be read ({exc.strerror})") from None
    except ValueError:  # a NUL in the path
        raise InputError(f"{name}: a path cannot hold NUL characters") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{name} is not a regular file")
        if st.st_size > max_bytes:
            raise InputError(f"{name} has {st.st_size} bytes; a structure file has at "
                             f"most {max_bytes} (MAX_STRUCTURE_BYTES)")
        chunks: list[bytes] = []
        total = 0
        while total <= max_bytes and (chunk := os.read(fd, min(1 << 20,
                                                               max_bytes + 1 - total))):
            chunks.append(chunk)
            total += len(chunk)
        if total > max_bytes:
            raise InputError(f"{name} has more than {max_bytes} bytes "
                             "(MAX_STRUCTURE_BYTES)")
        return b"".join(chunks)
    finally:
        os.close(fd)


def write_new_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` (created or replaced), never through a symbolic link."""
    out = Path(path)
    try:
        fd = os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW
                     | os.O_CLOEXEC, 0o644)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise InputError(f"{file_label(out)} is a symbolic link; nothing is written "
                             "through one") from None
        raise InputError(f"{file_label(out)} cannot be written ({exc.strerror})") from None
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    return out


# ------------------------------------------------------------------------- netCDF
def _dataset(s: ModalStructure) -> Any:
    xr = _xarray("save_structure()")
    u = UNITS
    data: dict[str, Any] = {
        "frequency": (("mode",), s.frequencies_hz, {"units": u["frequency"]}),
        "damping_ratio": (("mode",), s.damping_ratios, {"units": u["damping_ratio"]}),
        "node_position": (("node", "axis"), s.node_positions_m,
                          {"units": u["node_position"]}),
        "translation_shape": (("node", "axis", "mode"), s.shapes[:, :3, :],
                              {"units": u["translation_shape"]}),
        "rotation_shape": (("node", "axis", "mode"), s.shapes[:, 3:, :],
                           {"units": u["rotation_shape"]}),
    }
    if s.generalised_masses is not None:
        data["generalised_mass"] = (("mode",), s.generalised_masses,
                                    {"units": u["generalised_mass"]})
    if s.residual_flexibility is not None:
        data["residual_flexibility"] = (_DIMS["residual_flexibility"],
                                        s.residual_flexibility,
                                        {"units": u["residual_flexibility"]})
    attrs = {"format": FORMAT, "name": s.name,
             "interface_nodes": " ".join(s.interface_nodes),
             "output_nodes": " ".join(s.output_nodes),
             "comment": "mass-normalised mode shapes of a structure; wheeliso "
                        "docs/structure.md describes every variable"}
    return xr.Dataset(data, coords={"node": ("node", np.array(s.node_names))},
                      attrs=attrs)


def save_structure(s: ModalStructure, path: str | Path) -> Path:
    """Write ``s`` to ``path``: the CSV variant when ``path`` ends in ``.csv``, netCDF-3
    otherwise (module docstring); never through a symbolic link. Returns the path."""
    if str(path).lower().endswith(".csv"):
        from wheeliso.structure.modal_csv import structure_csv_text

        return write_new_bytes(path, structure_csv_text(s).encode("utf-8"))
    ds = _dataset(s)
    raw = ds.to_netcdf(engine="scipy", format="NETCDF3_64BIT",
                       encoding={k: {"_FillValue": None} for k in ds.data_vars})
    return write_new_bytes(path, bytes(raw))


def load_structure(path: str | Path) -> ModalStructure:
    """Read a structure file (netCDF-3 or the CSV variant, told apart by its first
    bytes; module docstring). Every refusal is one line naming the file."""
    raw = read_structure_bytes(path)
    name = file_label(path)
    if raw[:4] in _NETCDF3:
        return _from_netcdf(raw, name)
    if raw[:4] == _HDF5:
        raise InputError(f"{name} is HDF5 (netCDF-4); wheeliso reads netCDF-3 structure "
                         "files (save with format='NETCDF3_64BIT') or the CSV variant")
    from wheeliso.structure.modal_csv import structure_from_csv

    return structure_from_csv(raw, name)


def _char_names(v: Any, name: str) -> tuple[str, ...]:
    """The node names of the ``node`` coordinate (a char array in netCDF-3)."""
    a = np.asarray(v.values)
    try:
        if a.dtype.kind == "S" and a.ndim == 2:
            return tuple(b"".join(row).decode("ascii") for row in a)
        if a.dtype.kind in "SU" and a.ndim == 1:
            return tuple(x.decode("ascii") if isinstance(x, bytes) else str(x) for x in a)
    except UnicodeDecodeError:
        raise InputError(f"{name}: the node names are not ASCII") from None
    raise InputError(f"{name}: coordinate 'node' must hold the node names (text)")


def _variable(ds: Any, var: str, name: str) -> FloatArray | None:
    """The checked array of ``var`` (dims, units, numbers, finite), None if optional and
    absent."""
    if var not in ds.variables:
        if var in _OPTIONAL:
            return None
        raise InputError(f"{name}: variable {var!r} is missing")
    v = ds.variables[var]
    if tuple(v.dims) != _DIMS[var]:
        raise InputError(f"{name}: variable {var!r} has dims {tuple(v.dims)}; must be "
                         f"{_DIMS[var]}")
    units = v.attrs.get("units")
    if units is None:
        raise InputError(f"{name}: variable {var!r} has no 'units' attribute; must be "
                         f"{UNITS[var]!r}")
    if units != UNITS[var]:
        raise InputError(f"{name}: variable {var!r} has units {quoted(units)}; must be "
                         f"{UNITS[var]!r} (no conversion is made)")
    a = np.asarray(v.values)
    if a.dtype.kind not in "fiu":
        raise InputError(f"{name}: variable {var!r} must hold numbers, not {a.dtype}")
    a = a.astype(np.float64)
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        where = ",".join(str(int(i)) for i in bad[0])
        raise InputError(f"{name}: {var}[{where}] = {a[tuple(bad[0])]}; must be finite")
    return a


def _nodes_attr(ds: Any, key: str, name: str) -> tuple[str, ...]:
    text = ds.attrs.get(key)
    if not isinstance(text, str):
        raise InputError(f"{name}: attribute {key!r} is missing (node names separated by "
                         "spaces)")
    return tuple(text.split())


class _Netcdf3:
    """A netCDF-3 file read by scipy's own reader (``scipy.io.netcdf_file``, the reader
    under xarray's scipy engine, without importing xarray: 0.5 s of a run): its global
    ``attrs``, dimension ``sizes`` and ``variables`` (name -> :class:`_Var`), read whole.
    The attributes are read from the reader's own table (``_attributes``, as xarray's
    scipy backend reads them): a file's attribute named like one of the reader's fields
    (``data``, ``dimensions``) cannot stand in for it."""

    def __init__(self, raw: bytes) -> None:
        from scipy.io import netcdf_file

        f = netcdf_file(io.BytesIO(raw), "r", mmap=False, maskandscale=False)
        try:
            _unshadowed(f._attributes, "a global attribute")
            self.attrs = _texts(f._attributes)
            self.variables = {k: _Var(k, v) for k, v in f.variables.items()}
            self.sizes = {d: n if n is not None else _record_count(self.variables, d)
                          for d, n in f.dimensions.items()}
        finally:
            f.close()


class _Var:
    """One variable of a :class:`_Netcdf3`: ``dims``, ``attrs`` and its ``values``."""

    def __init__(self, var: str, v: Any) -> None:
        _unshadowed(v._attributes, f"variable {var!r}'s attribute")
        self.dims = tuple(v.dimensions)
        self.attrs = _texts(v._attributes)
        self.values = np.asarray(v.data)


#: The reader's fields a file's attribute of the same name would stand in for.
_READER_FIELDS = frozenset({"data", "dimensions", "variables", "shape"})


def _unshadowed(attrs: dict[str, Any], what: str) -> None:
    """Refuse an attribute named like a field of scipy's reader (its value would be read
    in place of the field's), as a damaged file."""
    clash = sorted(_READER_FIELDS & set(attrs))
    if clash:
        raise ValueError(f"{what} is named {clash[0]!r}")


def _texts(attrs: dict[str, Any]) -> dict[str, Any]:
    """netCDF-3 text attributes (bytes) as str, undecodable bytes replaced (as xarray)."""
    return {k: v.decode("utf-8", "replace") if isinstance(v, bytes) else v
            for k, v in attrs.items()}


def _record_count(variables: dict[str, _Var], dim: str) -> int:
    """The length of the unlimited dimension ``dim``: its variables' records."""
    return next((v.values.shape[v.dims.index(dim)] for v in variables.values()
                 if dim in v.dims), 0)


def _from_netcdf(raw: bytes, name: str) -> ModalStructure:
    try:
        ds = _Netcdf3(raw)
    except (OSError, ValueError, TypeError, IndexError, KeyError, MemoryError,
            struct.error, OverflowError) as exc:
        raise InputError(f"{name}: not a readable netCDF-3 file ({type(exc).__name__})"
                         ) from None
    if ds.attrs.get("format") != FORMAT:
        raise InputError(f"{name}: not a structure file (attribute 'format' must be "
                         f"{FORMAT!r})")
    sizes = ds.sizes
    for dim, cap, const in (("mode", MAX_MODES, "MAX_MODES"),
                            ("node", MAX_NODES, "MAX_NODES")):
        if sizes.get(dim, 0) > cap:
            raise InputError(f"{name}: dimension {dim!r} has {sizes[dim]} entries; at "
                             f"most {cap} ({const})")
    if sizes.get("axis") != 3:
        raise InputError(f"{name}: dimension 'axis' must have 3 entries (x y z)")
    if "node" not in ds.variables:
        raise InputError(f"{name}: coordinate 'node' (the node names) is missing")
    try:
        arrays = {var: _variable(ds, var, name) for var in _DIMS}
    except InputError:
        raise
    except (ValueError, TypeError, IndexError, OSError, MemoryError) as exc:
        raise InputError(f"{name}: a damaged netCDF-3 file ({type(exc).__name__})"
                         ) from None
    fields = dict(
        name=ds.attrs.get("name", ""), node_names=_char_names(ds.variables["node"], name),
        interface_nodes=_nodes_attr(ds, "interface_nodes", name),
        output_nodes=_nodes_attr(ds, "output_nodes", name))
    shapes = np.concatenate([arrays["translation_shape"], arrays["rotation_shape"]],
                            axis=1)
    return structure_or_refusal(name, dict(
        fields, frequencies_hz=arrays["frequency"], damping_ratios=arrays["damping_ratio"],
        node_positions_m=arrays["node_position"], shapes=shapes,
        generalised_masses=arrays["generalised_mass"],
        residual_flexibility=arrays["residual_flexibility"]))


def structure_or_refusal(name: str, fields: dict[str, Any],
                         field_names: dict[str, str] | None = None) -> ModalStructure:
    """``ModalStructure(**fields)``, its refusal prefixed by the file ``name`` and naming
    the file's variable (``field_names``: field -> variable; the netCDF names by
    default)."""
    try:
        return ModalStructure(**fields)
    except InputError as exc:
        msg = str(exc)
        for field, var in (field_names or _FIELD_VAR).items():
            msg = msg.replace(f"ModalStructure {field}", var)
        msg = msg.replace("ModalStructure ", "")
        raise InputError(f"{name}: {msg}") from None
