"""The structure file read by scipy's netCDF-3 reader (structure/modal_file._Netcdf3), not
through xarray: the same arrays as xarray reads from the example bus (an independent
reader over the same file), no xarray imported by the reading, and a file whose
attribute is named like a field of the reader (``data``: scipy would hand the
attribute's values out as the variable's) refused, not read."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.structure.modal_file import load_structure

BUS = Path(__file__).parents[2] / "examples" / "zhou_li_2012_bus.nc"


def test_the_arrays_are_those_xarray_reads():
    xr = pytest.importorskip("xarray")
    s = load_structure(BUS)
    with xr.open_dataset(BUS, engine="scipy", decode_cf=False) as ds:
        assert np.array_equal(s.frequencies_hz, ds["frequency"].values)
        assert np.array_equal(s.damping_ratios, ds["damping_ratio"].values)
        assert np.array_equal(s.node_positions_m, ds["node_position"].values)
        assert np.array_equal(s.shapes[:, :3], ds["translation_shape"].values)
        assert np.array_equal(s.shapes[:, 3:], ds["rotation_shape"].values)
        assert s.interface_nodes == tuple(ds.attrs["interface_nodes"].split())
        assert s.name == ds.attrs["name"]


def test_reading_does_not_import_xarray():
    code = ("import sys; from wheeliso.structure.modal_file import load_structure; "
            f"load_structure({str(BUS)!r}); print('xarray' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout.strip()
    assert out == "False"


def _copy_with(path: Path, extra: dict[str, object]) -> Path:
    """The example bus rewritten by scipy's writer, ``frequency`` carrying ``extra``."""
    from scipy.io import netcdf_file

    src = netcdf_file(BUS, "r", mmap=False, maskandscale=False)
    dst = netcdf_file(path, "w", version=2)
    for d, n in src.dimensions.items():
        dst.createDimension(d, n)
    for k, v in src._attributes.items():
        setattr(dst, k, v)
    for name, v in src.variables.items():
        out = dst.createVariable(name, v.typecode(), v.dimensions)
        out[...] = v.data
        for k, a in v._attributes.items():
            setattr(out, k, a)
    dst.variables["frequency"]._attributes.update(extra)  # written as an attribute
    dst.close()
    src.close()
    return path


def test_an_attribute_named_like_the_readers_data_is_refused(tmp_path):
    plain = load_structure(_copy_with(tmp_path / "plain.nc", {}))
    assert np.array_equal(plain.frequencies_hz, load_structure(BUS).frequencies_hz)
    fake = np.full(plain.frequencies_hz.size, 1.0)  # would stand in for the frequencies
    with pytest.raises(InputError) as err:
        load_structure(_copy_with(tmp_path / "hostile.nc", {"data": fake}))
    assert "not a readable netCDF-3 file" in str(err.value)
    assert "\n" not in str(err.value)
