"""The files of a control-law comparison (``[[control.compare]]``): writes, never computes.

=============================  ==============================================================
``control_laws.csv``           one row per law: ``law, peak_Fx_out_N, Fx_out_at_critical_N,
                               max_Va_V, min_damping_ratio, gain_margin_dB,
                               phase_margin_deg, stable_over_speed_range`` (margins at the
                               design speed, the smallest over the loops; ``inf``: none)
``control_laws_force.csv``     ``speed_rpm``, ``Fx_out_N_passive``,
                               ``Fx_out_N_uncontrolled`` and ``Fx_out_N_<law>`` per law
``control_laws_campbell.csv``  ``law, speed_rpm, mode, frequency_hz, damping_ratio``: every
                               oscillatory closed-loop eigenvalue of every law and speed
=============================  ==============================================================
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.io.reports.figure_data import _write_table
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.study.compare import LawComparison

__all__ = ["TABLE_FILE", "write_laws_table", "write_laws_force_csv",
           "write_laws_campbell_csv"]

#: The comparison table (the figures and their CSVs: :mod:`wheeliso.io.reports.figures`).
TABLE_FILE = "control_laws.csv"


def write_laws_table(cmp: LawComparison, path: Path) -> None:
    """``control_laws.csv`` (:data:`wheeliso.control.study.compare.CSV_COLUMNS`)."""
    from wheeliso.control.study.compare import CSV_COLUMNS

    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.DictWriter(fh, fieldnames=list(CSV_COLUMNS), lineterminator="\n")
        out.writeheader()
        for row in cmp.rows():
            out.writerow({k: (repr(float(v)) if isinstance(v, float) else v)
                          for k, v in row.items()})


def write_laws_force_csv(cmp: LawComparison, path: Path) -> None:
    """The curves of ``control_laws_force``."""
    cols: list[tuple[str, Any]] = [("speed_rpm", to_rpm(cmp.speeds))]
    if cmp.passive_Fx_out_N is not None:
        cols.append(("Fx_out_N_passive", cmp.passive_Fx_out_N))
    cols.append(("Fx_out_N_uncontrolled", cmp.uncontrolled_Fx_out_N))
    cols += [(f"Fx_out_N_{r.name}", r.Fx_out_N) for r in cmp.laws]
    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow([c for c, _ in cols])
        for i in range(cmp.speeds.size):
            out.writerow([repr(float(v[i])) for _, v in cols])


def write_laws_campbell_csv(cmp: LawComparison, path: Path) -> None:
    """The points of ``control_laws_campbell``."""
    rpm = np.asarray(to_rpm(cmp.speeds), dtype=float)
    parts = []
    for r in cmp.laws:
        f, z = np.asarray(r.sweep.frequencies_hz), np.asarray(r.sweep.damping)
        i, k = np.nonzero(np.isfinite(f))  # speed by speed, the modes in order
        parts.append(([r.name] * i.size, rpm[i], k + 1, f[i, k], z[i, k]))
    _write_table(path, ("law", "speed_rpm", "mode", "frequency_hz", "damping_ratio"),
                 [np.concatenate(c) for c in zip(*parts, strict=True)] if parts
                 else [[] for _ in range(5)])
