"""The ``[disturbance]`` section of a design file: a harmonic table beside the imbalance.

Either a CSV file, named relative to the design file's folder::

    [disturbance]
    harmonics_csv = "wheel_harmonics.csv"

or the rows inline, one TOML table per harmonic, columns as in the CSV::

    [[disturbance.harmonics]]
    harmonic = 1.0
    radial_force_kg_m = 1.2e-6

The columns and their units are those of :func:`wheeliso.disturbance.read_harmonic_table`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from wheeliso.disturbance import HarmonicTable, read_harmonic_table
from wheeliso.io.designfile.schema import check_table
from wheeliso.io.designfile.schema_run import DISTURBANCE
from wheeliso.io.designfile.values import rows_or_csv

__all__ = ["parse_disturbance"]


def parse_disturbance(table: dict[str, Any], folder: Path | None) -> HarmonicTable | None:
    """The harmonic table of ``[disturbance]``, or ``None`` when it gives none.

    Parameters
    ----------
    table : dict
        The parsed ``[disturbance]`` table.
    folder : Path or None
        The design file's folder, against which a relative ``harmonics_csv`` is read;
        ``None`` when the design was not read from a file (then the path must be absolute).
    """
    check_table(table, DISTURBANCE)  # the broadband keys: io/designfile/spectrum.py
    table_read: HarmonicTable | None = rows_or_csv(
        table, "disturbance", "harmonics", "harmonics_csv", folder, read_harmonic_table,
        what="harmonic table", per="harmonic")
    return table_read
