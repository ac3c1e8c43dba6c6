"""The run-up's files: ``run_up.csv`` (the instantaneous record) and its figure.

Called by :mod:`wheeliso.io.reports.write`, which lists the files in ``report_files``; nothing
here computes (the record, envelope and steady amplitude come from the pipeline).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.run_up import RunUpResult

__all__ = ["RUN_UP_COLUMNS", "run_up_figure", "write_run_up_csv"]

#: Columns of ``run_up.csv``: time, speed and the outputs at O with their units.
RUN_UP_COLUMNS = ("time_s", "speed_rpm", *(c.key for c in TRANSMITTED_OUTPUTS))


def write_run_up_csv(result: RunUpResult, path: Path) -> None:
    """One row per sample: time [s], spin speed [rpm], the six outputs at O (instantaneous
    values, N and N m), ten significant digits."""
    cols = [result.times, np.asarray(to_rpm(result.speeds))]
    cols += [result.output(c.name) for c in TRANSMITTED_OUTPUTS]
    with path.open("w", encoding="utf-8", newline="") as fh:
        np.savetxt(fh, np.column_stack(cols), fmt="%.10g", delimiter=",",
                   header=",".join(RUN_UP_COLUMNS), comments="")


def run_up_figure(result: RunUpResult, design_name: str, *, log: bool) -> Any:
    """The envelope figure of :func:`wheeliso.plot.run_up.plot_run_up`, titled."""
    from wheeliso.plot.run_up import plot_run_up
    from wheeliso.plot.style import fixed_figure, fixed_suptitle

    fig = fixed_figure((13.0, 5.0), top=0.8)
    plot_run_up(result, fig, log=log)
    fixed_suptitle(fig, f"Run-up transient at O, {result.description} "
                   f"({design_name}); dashed: steady state", 110)
    return fig
