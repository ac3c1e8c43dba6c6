"""``results.nc``: the data behind the passive figures as one labelled xarray dataset.

Written with ``wheeliso analyze --netcdf`` (the optional extra ``wheeliso[netcdf]``
brings xarray; the file is netCDF-3, written by scipy's writer, so no HDF5 library is
needed). It holds the same numbers as the CSVs beside it (:mod:`wheeliso.io.reports.figure_data`):

==========================  =========================================  ====
variable                    dimensions                                 unit
==========================  =========================================  ====
``campbell_frequency``      ``(speed, branch)``                        Hz
``campbell_damping_ratio``  ``(speed, branch)``                        1
``force_amplitude``         ``(case, response_speed, force_output)``   N
``moment_amplitude``        ``(case, response_speed, moment_output)``  N m
==========================  =========================================  ====

Coordinates: ``speed`` and ``response_speed`` [rpm], ``branch`` with its ``label``,
``case`` (the imbalance cases: static, dynamic, combined), ``force_output``
(``Fx_out``, ``Fy_out``, ``Fz_out`` at O) and ``moment_output`` (``Mx_out``, ``My_out``,
``Mz_out``). Every variable carries ``units`` and ``long_name`` attributes; the dataset
carries the design's name and the wheeliso version.

Besides these, **every CSV the run writes** is in the dataset as it is, so the file holds
the data of every figure: ``<stem>__<column>`` over the dimension ``<stem>_row`` (e.g.
``run_up__Fx_out_N (run_up_row)``, ``spectra__source (spectra_row)``), with the unit the
column name carries in its ``units`` attribute. Nothing is computed here: the tables are
the CSVs just written, read back.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso._version import __version__
from wheeliso.errors import InputError
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.pipeline import DesignAnalysis

__all__ = ["NETCDF_FILE", "netcdf_available", "results_dataset", "write_netcdf"]

NETCDF_FILE = "results.nc"
_CASES = ("static", "dynamic", "combined")


def netcdf_available() -> None:
    """Raise a one-line :class:`InputError` when xarray (the ``netcdf`` extra) is missing."""
    try:
        import xarray  # noqa: F401
    except ImportError:
        raise InputError("--netcdf needs xarray: pip install 'wheeliso[netcdf]'") from None


def results_dataset(analysis: DesignAnalysis) -> Any:
    """The dataset of :data:`NETCDF_FILE` (module docstring), as an ``xarray.Dataset``."""
    import xarray as xr

    diag = analysis.campbell
    cases = [c for c in _CASES if c in analysis.responses]
    first = analysis.responses[cases[0]]
    forces = [c.name for c in TRANSMITTED_OUTPUTS if c.quantity == "force"]
    moments = [c.name for c in TRANSMITTED_OUTPUTS if c.quantity == "moment"]

    def amps(names: list[str]) -> np.ndarray:
        return np.array([[analysis.responses[c].amplitude(n) for n in names]
                         for c in cases]).transpose(0, 2, 1)

    ds = xr.Dataset(
        {
            "campbell_frequency": (("speed", "branch"), diag.frequencies_hz,
                                   {"units": "Hz", "long_name": "damped natural frequency"}),
            "campbell_damping_ratio": (("speed", "branch"), diag.damping_ratios,
                                       {"units": "1", "long_name": "damping ratio"}),
            "force_amplitude": (("case", "response_speed", "force_output"), amps(forces),
                                {"units": "N", "long_name": "steady force amplitude at O"}),
            "moment_amplitude": (("case", "response_speed", "moment_output"), amps(moments),
                                 {"units": "N m",
                                  "long_name": "steady moment amplitude at O"}),
        },
        coords={
            "speed": ("speed", np.asarray(to_rpm(diag.speeds)),
                      {"units": "rpm", "long_name": "spin speed (Campbell sweep)"}),
            "branch": ("branch", np.arange(diag.n_branches)),
            "label": ("branch", list(diag.labels), {"long_name": "branch label"}),
            "response_speed": ("response_speed", np.asarray(to_rpm(first.speeds)),
                               {"units": "rpm", "long_name": "spin speed (responses)"}),
            "case": ("case", cases, {"long_name": "imbalance case"}),
            "force_output": ("force_output", forces),
            "moment_output": ("moment_output", moments),
        },
        attrs={"design": analysis.design.name, "model": analysis.system.name,
               "wheeliso_version": __version__,
               "conventions": "units in each variable's 'units' attribute; SI but rpm"},
    )
    return ds


#: Unit suffixes of CSV column names, longest first (``Fx_out_N2_per_Hz`` -> N^2/Hz).
_COLUMN_UNITS = (("_N2_m2_per_Hz", "N^2 m^2/Hz"), ("_N2_per_Hz", "N^2/Hz"), ("_deg", "deg"),
                 ("_N_m", "N m"),
                 ("_rpm", "rpm"), ("_hz", "Hz"), ("_rad", "rad"), ("_N", "N"), ("_V", "V"),
                 ("_m", "m"), ("_s", "s"))


def _column_unit(column: str) -> str:
    base = column.removesuffix("_open_loop").removesuffix("_closed_loop")
    return next((u for suffix, u in _COLUMN_UNITS if base.endswith(suffix)), "")


def _tables(csv_files: Sequence[Path]) -> dict[str, Any]:
    """Every CSV as variables ``<stem>__<column>`` over ``<stem>_row`` (module docstring)."""
    out: dict[str, Any] = {}
    for path in csv_files:
        with path.open(encoding="utf-8", newline="") as fh:
            rows = list(csv.reader(fh))
        header, body = rows[0], rows[1:]
        stem = path.stem
        for j, col in enumerate(header):
            values = [r[j] for r in body]
            try:
                data: Any = np.array([float(v) if v != "" else np.nan for v in values])
            except ValueError:
                data = np.array(values, dtype=str)
            out[f"{stem}__{col}"] = ((f"{stem}_row",), data,
                                     {"units": _column_unit(col), "source": path.name})
    return out


def write_netcdf(analysis: DesignAnalysis, path: Path, csv_files: Sequence[Path] = ()) -> None:
    """Write :func:`results_dataset` and the tables of ``csv_files`` as netCDF-3 (scipy's
    writer)."""
    ds = results_dataset(analysis)
    ds = ds.assign(_tables(csv_files))
    ds.to_netcdf(path, engine="scipy")
