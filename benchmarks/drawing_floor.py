"""What drawing a run's figures costs at the least: the same axes with nothing on them
(issue 11, "Faster drawing": the floor under the figures-on / figures-off ratio).

Run: ``PYTHONPATH=src python benchmarks/drawing_floor.py DESIGN.toml`` (a fresh process).
It runs ``wheeliso analyze`` into a temporary folder and, for each report figure, right
after its files are written, builds an empty twin: a figure of the same size with each
axes at the same place and of the same kind (2-D or 3-D), with the same scales, limits,
title and axis labels, tick labels only where the figure shows them, and no ticks where
the figure has none, but no curve, marker,
patch, legend, colour bar content nor annotation. The twin is saved the way a report
figure is (:class:`wheeliso.io.reports.figure_files.FigureWriter`: lean drawing and text,
PNG at ``PNG_DPI`` by the lean canvas, then the report's SVG) and its CPU timed. The
import of matplotlib is timed in a fresh child process. Printed: each figure's twin CPU,
their sum, the import, and the
floor = import + twins: drawing the run's figures cannot cost less CPU than that with
matplotlib, whatever is drawn on the axes. ``bench_drawing.py --floor`` runs it for each
example and prints the smallest ratio that floor allows. One BLAS thread. Not part of the
test suite.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from io import BytesIO
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

# numpy and scipy first: the run without figures imports them too, so only what drawing
# adds is timed
_IMPORT = ("import numpy, scipy.linalg, time; t = time.process_time(); "
           "import matplotlib.figure, matplotlib.backends.backend_agg, mpl_toolkits.mplot3d; "
           "print(time.process_time() - t)")


def import_seconds() -> float:
    """CPU [s] of importing matplotlib's figure, Agg backend and 3-D toolkit in a fresh
    process where numpy and scipy are imported already."""
    out = subprocess.run([sys.executable, "-c", _IMPORT], check=True, capture_output=True,
                         text=True)
    return float(out.stdout)


def empty_twin(fig: Any) -> Any:
    """A figure laid out as ``fig``: same axes (place, kind, scales, limits, title, axis
    labels, no ticks where ``fig`` has none), nothing drawn on them."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import NullLocator

    twin = Figure(figsize=fig.get_size_inches(), dpi=fig.dpi)
    if fig._suptitle is not None:
        twin.suptitle(fig._suptitle.get_text(), fontsize=fig._suptitle.get_fontsize())
    for ax in fig.axes:
        three_d = ax.name == "3d"
        new = twin.add_axes(ax.get_position().bounds,
                            projection="3d" if three_d else None)
        names = ("x", "y", "z") if three_d else ("x", "y")
        for n in names:
            axis = getattr(ax, f"{n}axis")
            new_axis = getattr(new, f"{n}axis")
            if not three_d:
                getattr(new, f"set_{n}scale")(axis.get_scale())
            getattr(new, f"set_{n}lim")(getattr(ax, f"get_{n}lim")())
            getattr(new, f"set_{n}label")(axis.get_label().get_text())
            if isinstance(axis.get_major_locator(), NullLocator):
                new_axis.set_major_locator(NullLocator())
            elif not three_d:  # tick labels hidden as on ``ax`` (shared axes: outer only)
                for which, ticks in (("major", axis.get_major_ticks(1)),
                                     ("minor", axis.get_minor_ticks(1))):
                    one, two = ("labelbottom", "labeltop") if n == "x" else \
                        ("labelleft", "labelright")
                    new.tick_params(axis=n, which=which,
                                    **{one: ticks[0].label1.get_visible(),
                                       two: ticks[0].label2.get_visible()})
        new.set_title(ax.get_title())
        if not ax.axison:
            new.set_axis_off()
    return twin


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.splitlines()[0], file=sys.stderr)
        print("usage: drawing_floor.py DESIGN.toml", file=sys.stderr)
        return 2
    import wheeliso.io.reports.figure_files as ff
    from wheeliso.cli import main as cli
    from wheeliso.plot.lean import lean_figure
    from wheeliso.plot.lean_png import LeanCanvasAgg
    from wheeliso.plot.style import plain_log_labels

    rows: list[tuple[str, int, float]] = []
    save = ff.FigureWriter.save

    def floor_save(self: Any, fig: Any, stem: Path) -> list[str]:
        names = save(self, fig, stem)
        t0 = time.process_time()
        twin = empty_twin(fig)
        plain_log_labels(twin)
        lean_figure(twin)
        LeanCanvasAgg(twin)  # as FigureWriter.save draws a figure
        twin.savefig(BytesIO(), format="png", dpi=ff.PNG_DPI)
        ff.svg_bytes(twin, stem.name)
        rows.append((stem.name, len(fig.axes), time.process_time() - t0))
        return names

    ff.FigureWriter.save = floor_save  # type: ignore[method-assign]
    with tempfile.TemporaryDirectory() as tmp:
        # one process draws every figure: the early drawers are forks whose CPU and whose
        # saves this patch would not see
        code = cli(["analyze", argv[0], "--out", str(Path(tmp) / "out"), "--quiet",
                    "--figure-workers", "1"])
    imp = import_seconds()
    print(f"{'figure':32s} {'axes':>5s} {'empty twin [s]':>15s}")
    for name, n_axes, cpu in rows:
        print(f"{name:32s} {n_axes:5d} {cpu:15.3f}")
    twins = sum(r[2] for r in rows)
    print(f"{'all twins':32s} {sum(r[1] for r in rows):5d} {twins:15.3f}")
    print(f"import of matplotlib {imp:.3f} s; floor {imp + twins:.3f} s CPU")
    return int(code or 0)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
