"""CPU time of each report figure of one ``wheeliso analyze`` run: building it, drawing
its PNG, drawing the SVG that ``report.html`` holds (issue 11, "Faster drawing").

Run: ``PYTHONPATH=src python benchmarks/figure_times.py DESIGN.toml`` (a fresh process).
matplotlib and the plotting modules are imported first, as the drawing processes of
``wheeliso analyze`` import them before drawing (``figure_files._warm_up``), and that CPU
is printed on its own line, not in the first figure's build. Before it, the modules the
``wheeliso analyze`` process holds when it forks its drawer are imported (the pipeline and
the report writer, with numpy and scipy; their CPU printed on a line of its own): the
run imports them anyway, and the plotting modules import some of them (``plot.style``
reads ``analysis.modal``), so timing the warm-up first would count them as drawing. The
run writes into a temporary folder, every figure drawn in this process
(``--figure-workers 1``). "build" is the CPU since the previous figure was saved (the
first: since the figures began), so it also holds each plotting function's own
computing; "PNG" is ``savefig`` of the PNG with
the lean drawing applied; "SVG" is :func:`svg_bytes`. One BLAS thread. Not part of the
test suite; ``bench_drawing.py --per-figure`` runs it for each example.

``figure_times.py --path DESIGN.toml`` traces the critical path instead: the run as
``wheeliso analyze`` makes it (the early drawing process, its siblings), each stage
stamped with its wall time from the start and its CPU in its own process (the analysis,
the drawer's matplotlib warm-up, the job handed over, each figure drawn and saved and
by which process, the CSVs, the page made ready, the wait, the page written, the output
folder's commit), then where the wall time went: how long the drawer waited for the
job, how long after the analysis the drawing began, each process' drawing share, the
tail after the last figure.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def main(argv: list[str]) -> int:
    if len(argv) == 2 and argv[0] == "--path":
        return critical_path(argv[1])
    if len(argv) != 1:
        print(__doc__.splitlines()[0], file=sys.stderr)
        print("usage: figure_times.py [--path] DESIGN.toml", file=sys.stderr)
        return 2
    import wheeliso.io.reports.figure_files as ff
    from wheeliso.cli import main as cli

    rows: list[tuple[str, float, float, float]] = []
    clock = {"last": 0.0, "svg": 0.0}
    svg_bytes, save, finish = ff.svg_bytes, ff.FigureWriter.save, ff.FigurePool.finish

    def timed_svg(fig: Any, name: str) -> bytes:
        t = time.process_time()
        try:
            return svg_bytes(fig, name)
        finally:
            clock["svg"] = time.process_time() - t

    def timed_save(self: Any, fig: Any, stem: Path) -> list[str]:
        t0 = time.process_time()
        names = save(self, fig, stem)
        t1 = time.process_time()
        rows.append((stem.name, t0 - clock["last"], t1 - t0 - clock["svg"], clock["svg"]))
        clock["last"] = time.process_time()
        return names

    def timed_finish(self: Any) -> list[str]:
        clock["last"] = time.process_time()
        return finish(self)

    ff.svg_bytes, ff.FigureWriter.save, ff.FigurePool.finish = (
        timed_svg, timed_save, timed_finish)
    start = time.process_time()
    import wheeliso.io.reports.write  # noqa: F401  (what the run's process holds at the fork)
    import wheeliso.pipeline  # noqa: F401

    held = time.process_time()
    ff._warm_up()
    warm = time.process_time() - held
    with tempfile.TemporaryDirectory() as tmp:
        code = cli(["analyze", argv[0], "--out", str(Path(tmp) / "out"), "--quiet",
                    "--figure-workers", "1"])
    total = time.process_time() - start
    print(f"the run's own modules (pipeline, report writer; imported anyway): "
          f"{held - start:.3f} s CPU")
    print(f"matplotlib warm-up (imports, font list): {warm:.3f} s CPU")
    print(f"{'figure':32s} {'build [s]':>10s} {'PNG [s]':>8s} {'SVG [s]':>8s}")
    for name, build, png, svg in rows:
        print(f"{name:32s} {build:10.3f} {png:8.3f} {svg:8.3f}")
    sums = [sum(r[i] for r in rows) for i in (1, 2, 3)]
    print(f"{'all figures':32s} {sums[0]:10.3f} {sums[1]:8.3f} {sums[2]:8.3f}"
          f"   (the whole run: {total:.2f} s CPU in this process)")
    return int(code or 0)


#: What ``--path`` stamps: (module, attribute, label); a ``Class.method`` is wrapped on
#: the class, so the forked drawing processes stamp it too.
_STAGES = (("wheeliso.pipeline.run", "analyze_design", "analysis"),
           ("wheeliso.io.reports.figure_files", "_warm_up", "matplotlib warm-up"),
           ("wheeliso.io.reports.early_drawers", "EarlyDrawers.hand", "job handed over"),
           ("wheeliso.io.reports.figure_files", "SharedFigures.draw", "drawing share"),
           ("wheeliso.io.reports.figure_files", "FigureWriter.save", "saved"),
           ("wheeliso.io.reports.write", "_write_data", "CSVs"),
           ("wheeliso.io.reports.write", "_html_page", "page made ready"),
           ("wheeliso.io.reports.early_drawers", "HandedPool.finish", "waiting for drawers"),
           ("wheeliso.io.reports.write", "_write_html", "report.html"),
           ("wheeliso.io.outfolder.folder", "OutputFolder.commit", "output folder commit"))


def _stamped(log: Path, label: str, fn: Any) -> Any:
    def stamped(*args: Any, **kw: Any) -> Any:
        w0, c0 = time.perf_counter(), time.process_time()
        try:
            return fn(*args, **kw)
        finally:
            name = label + (f" {args[2].name}" if label == "saved" else "")
            with log.open("a") as fh:
                fh.write(f"{os.getpid()}\t{name}\t{w0}\t{time.perf_counter()}\t"
                         f"{time.process_time() - c0}\n")
    return stamped


def critical_path(design: str) -> int:
    """``--path``: the stamped run and where its wall time went (module docstring)."""
    import importlib

    from wheeliso.cli import main as cli

    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "stamps.tsv"
        log.touch()
        for module, attr, label in _STAGES:
            owner: Any = importlib.import_module(module)
            if "." in attr:
                cls, attr = attr.split(".")
                owner = getattr(owner, cls, None)
            if owner is not None and hasattr(owner, attr):
                setattr(owner, attr, _stamped(log, label, getattr(owner, attr)))
        start = time.perf_counter()
        code = cli(["analyze", design, "--out", str(Path(tmp) / "out"), "--quiet"])
        end = time.perf_counter()
        rows = [line.split("\t") for line in log.read_text().splitlines()]
    names: dict[str, str] = {str(os.getpid()): "run"}
    stamps = sorted((float(w0) - start, float(w1) - start, float(c), pid, what)
                    for pid, what, w0, w1, c in rows)
    for *_, pid, _what in stamps:
        names.setdefault(pid, f"drawer {len(names)}")
    print(f"{'process':9s} {'from [s]':>8s} {'to [s]':>7s} {'CPU [s]':>8s}  stage")
    for w0, w1, c, pid, what in stamps:
        print(f"{names[pid]:9s} {w0:8.3f} {w1:7.3f} {c:8.3f}  {what}")
    _where(stamps, names, end - start)
    return int(code or 0)


def _where(stamps: list[Any], names: dict[str, str], wall: float) -> None:
    """Where the run's wall time went, from the stamps of :func:`critical_path`."""
    def first(what: str, pid: str | None = None) -> Any:
        return next((s for s in stamps if s[4] == what and pid in (None, s[3])), None)

    analysis, handed = first("analysis"), first("job handed over")
    shares = [s for s in stamps if s[4] == "drawing share"]
    warm = first("matplotlib warm-up")
    if analysis is None or handed is None or not shares or warm is None:
        print(f"whole run {wall:.2f} s wall (no early drawers: nothing more to say)")
        return
    last = max(s[1] for s in shares)
    print(f"analysis ends at {analysis[1]:.2f} s; the drawer's warm-up ends at "
          f"{warm[1]:.2f} s, so it waits {max(0.0, handed[1] - warm[1]):.2f} s for the job; "
          f"the drawing begins {min(s[0] for s in shares) - analysis[1]:.3f} s after the "
          "analysis")
    for s in shares:
        print(f"  {names[s[3]]}: draws {s[0]:.2f}-{s[1]:.2f} s ({s[2]:.2f} s CPU), then "
              f"idle {last - s[1]:.2f} s")
    print(f"the last figure is saved at {last:.2f} s; the tail (collecting, report.html, "
          f"commit, the table) takes {wall - last:.2f} s; whole run {wall:.2f} s wall in "
          "this process (the interpreter's start and end not counted)")


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
