"""The actuator-limit and placement files: CSVs and figures (format only).

``actuator_voltage.csv`` / figure (every ``[control]`` design), ``clipped_run_up.csv`` /
figure (``clipped_simulation = true``), ``placements.csv`` / figure (``placement =
true``): rows of ``FIGURES`` in :mod:`wheeliso.io.reports.figures`.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.control.limits.clipped import ClippedSimulation
    from wheeliso.control.limits.placement import PlacementRanking
    from wheeliso.control.limits.voltage import VoltageDemand

__all__ = ["write_voltage_csv", "write_clipped_csv", "write_placements_csv",
           "PLACEMENT_COLUMNS", "limit_figure"]

#: Columns of ``placements.csv``.
PLACEMENT_COLUMNS = ("rank", "placement", "pairs", "n_pairs", "score", "missed_modes",
                     "uncontrollable_modes", "unobservable_modes", "min_damping_ratio")


def write_voltage_csv(d: VoltageDemand, path: Path) -> None:
    """One row per speed: ``speed_rpm``, ``Va_<loop>_V`` of every loop, ``limit_V``."""
    cols = [np.asarray(to_rpm(d.speeds)), *d.voltages.T, np.full(d.speeds.size, d.limit)]
    head = ["speed_rpm", *(f"Va_{m}_V" for m in d.loop_names), "limit_V"]
    with path.open("w", encoding="utf-8", newline="") as fh:
        np.savetxt(fh, np.column_stack(cols), fmt="%.10g", delimiter=",",
                   header=",".join(head), comments="")


def write_clipped_csv(c: ClippedSimulation, path: Path) -> None:
    """One row per sample: time, speed, each output at O linear and clipped, each
    actuator's voltage linear and applied."""
    cols: list[Any] = [c.times, np.asarray(to_rpm(c.speeds))]
    head = ["time_s", "speed_rpm"]
    for j, o in enumerate(c.output_names):
        unit = "N_m" if o.startswith("M") else "N"
        cols += [c.linear[:, j], c.clipped[:, j]]
        head += [f"{o}_{unit}_linear", f"{o}_{unit}_clipped"]
    for j, m in enumerate(c.loop_names):
        cols += [c.va_linear[:, j], c.va_applied[:, j]]
        head += [f"Va_{m}_V_linear", f"Va_{m}_V_clipped"]
    with path.open("w", encoding="utf-8", newline="") as fh:
        np.savetxt(fh, np.column_stack(cols), fmt="%.10g", delimiter=",",
                   header=",".join(head), comments="")


def write_placements_csv(r: PlacementRanking, path: Path) -> None:
    """One row per candidate, best first (:data:`PLACEMENT_COLUMNS`); lists ``;``-joined;
    ``pairs`` holds a patch's span: ``b0_s2[0-0.5]`` (fractions from the plate side)."""
    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(PLACEMENT_COLUMNS)
        for i, row in enumerate(r.rows):
            z = "" if row.min_damping is None else repr(row.min_damping)
            out.writerow([i + 1, row.name, ";".join(row.labels),
                          len(row.pairs), repr(row.score), ";".join(row.missed),
                          ";".join(row.uncontrollable), ";".join(row.unobservable), z])


def limit_figure(stem: str, analysis: Any) -> Any:
    """The figure of ``stem`` (``actuator_voltage``, ``clipped_run_up`` or ``placements``:
    ``FIGURES`` of :mod:`wheeliso.io.reports.figures`), titled with the design's name."""
    from wheeliso.plot.limits import plot_clipped, plot_placements, plot_voltage_demand
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    name = analysis.design.name
    if stem == "clipped_run_up":
        return plot_clipped(analysis.actuator_limits.clipped)
    if stem == "actuator_voltage":
        fig = fixed_figure((7.2, 4.6), top=0.9)
        plot_voltage_demand(analysis.actuator_limits.demand, ax=fig.add_subplot(1, 1, 1))
    else:
        fig = fixed_figure((7.2, 5.0), bottom=1.6, top=0.9)
        plot_placements(analysis.placement, ax=fig.add_subplot(1, 1, 1))
    fixed_suptitle(fig, f"{stem.replace('_', ' ')} ({name})", 80)
    return fig
