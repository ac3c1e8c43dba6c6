"""Write the report of an analysis: summaries, figures and ``report.html``, into one folder.

The figures, the CSV of their curves and their captions are the rows of
``FIGURES`` of :mod:`wheeliso.io.reports.figures`; this module loops over them.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso.io.exports.netcdf import NETCDF_FILE
from wheeliso.io.reports.early_drawers import EarlyDrawers, HandedPool
from wheeliso.io.reports.figure_data import WATERFALL_COLUMNS
from wheeliso.io.reports.figure_files import DEFAULT_FORMATS, FigurePool, FigureWriter
from wheeliso.io.reports.figures import FIGURES, compares_laws, drawing_order, figures_of
from wheeliso.io.reports.html import REPORT_HTML, HtmlPage
from wheeliso.io.reports.summary import Summary

if TYPE_CHECKING:
    from wheeliso.pipeline import DesignAnalysis
    from wheeliso.spec import Design

__all__ = ["WATERFALL_COLUMNS", "write_report", "report_files"]


def report_files(design: Design, formats: Sequence[str] = DEFAULT_FORMATS, *,
                 netcdf: bool = False) -> list[str]:
    """Names of the files :func:`write_report` writes for ``design``, in writing order,
    with the figures in ``formats`` (:data:`~wheeliso.io.reports.figure_files.FIGURE_FORMATS`;
    none: no figure files, the CSVs still).

    Known before the analysis runs, so an output folder can be checked first. ``netcdf``:
    also ``results.nc`` (:mod:`wheeliso.io.exports.netcdf`).
    """
    figs = figures_of(design)
    tables = [f.csv for f in figs if f.data is not None]
    tables += ["control_laws.csv"] if compares_laws(design) else []
    tables += [NETCDF_FILE] if netcdf else []
    figures = FigureWriter(formats)
    return ["summary.json", "summary.md", *tables] + [
        name for f in figs for name in figures.names(f.stem)] + [
        REPORT_HTML]


def write_report(
    analysis: DesignAnalysis, folder: Path, *, log: bool = True,
    provenance: dict[str, Any] | None = None, formats: Sequence[str] = DEFAULT_FORMATS,
    netcdf: bool = False, figure_workers: int = 1, drawers: EarlyDrawers | None = None,
) -> tuple[list[str], Summary]:
    """Write ``summary.json``, ``summary.md``, the CSV behind each figure and the figures
    (in ``formats``, PNG only by default; none: not drawn; amplitudes on logarithmic axes
    unless ``log`` is false) into ``folder``, then
    ``report.html`` (every figure drawn as inline SVG, text as text: the same SVG as
    ``<stem>.svg`` when SVG is written).

    ``figure_workers``: processes drawing the figures at once (1: this one only, the
    default; more: forks of this one, on Linux,
    :class:`~wheeliso.io.reports.figure_files.FigurePool`; the same files either way).
    ``drawers``: processes forked before the analysis that draw instead
    (:class:`~wheeliso.io.reports.early_drawers.EarlyDrawers`, ``wheeliso analyze``).

    Returns the names of the files written (:func:`report_files` of the design and
    ``formats``, in that order) and the summary written to ``summary.json``, with
    ``provenance`` in it.
    """
    written: list[str] = []
    out = FigureWriter(formats)
    # the workers start on the figures while this process writes the summary and CSVs
    with _pool(analysis, folder, out, log=log, workers=figure_workers,
               drawers=drawers) as pool:
        summary = Summary.of(analysis, provenance)
        (folder / "summary.json").write_text(
            json.dumps(summary.to_json(), indent=2, allow_nan=False) + "\n",
            encoding="utf-8")
        markdown = summary.markdown()
        (folder / "summary.md").write_text(markdown, encoding="utf-8")
        written += ["summary.json", "summary.md"]
        data = _write_data(analysis, folder)
        written += data
        if netcdf:
            from wheeliso.io.exports.netcdf import write_netcdf

            write_netcdf(analysis, folder / NETCDF_FILE, [folder / n for n in data])
            written.append(NETCDF_FILE)
        page = _html_page(summary, markdown)  # while the figures are drawn elsewhere
        written += pool.finish()
    written.append(_write_html(page, folder, written, out))
    expected = report_files(analysis.design, formats, netcdf=netcdf)
    if written != expected:  # report_files is what output folders are checked against
        raise RuntimeError(f"report wrote {written}, report_files promised {expected}")
    return written, summary


def _pool(analysis: DesignAnalysis, folder: Path, out: FigureWriter, *, log: bool,
          workers: int, drawers: EarlyDrawers | None = None) -> FigurePool | HandedPool:
    """The report's figures (none without a format) to draw with ``workers`` processes,
    started: handed to ``drawers`` where they wait for it."""
    figs = figures_of(analysis.design) if out.formats else []
    stems = [f.stem for f in figs]

    def draw(i: int) -> Any:
        return figs[i].draw(analysis, log)

    if figs and drawers is not None and drawers.hand(analysis, folder, out.formats, log):
        return HandedPool(drawers, draw, stems, folder, out)
    return FigurePool(draw, stems, folder, out, workers, drawing_order(figs))


def _figures(analysis: DesignAnalysis, folder: Path, out: FigureWriter, *,
             log: bool, workers: int = 1) -> list[str]:
    """Draw and save every figure of the report, in :func:`report_files` order, with
    ``workers`` processes."""
    with _pool(analysis, folder, out, log=log, workers=workers) as pool:
        return pool.finish()


def _write_data(analysis: DesignAnalysis, folder: Path) -> list[str]:
    """The CSV of each figure's curves, then ``control_laws.csv`` with
    ``[[control.compare]]``, in :func:`report_files` order."""
    names: list[str] = []
    for f in figures_of(analysis.design):
        if f.data is not None:
            f.data(analysis, folder / f.csv)
            names.append(f.csv)
    if analysis.control_laws is not None:
        from wheeliso.io.reports.control_laws_files import TABLE_FILE, write_laws_table

        write_laws_table(analysis.control_laws, folder / TABLE_FILE)
        names.append(TABLE_FILE)
    return names


def _html_page(summary: Summary, markdown: str) -> HtmlPage:
    """``report.html`` from the summary and its Markdown (``summary.md``), made ready for
    its figures."""
    resolved = None if summary.provenance is None else summary.provenance.design_resolved
    return HtmlPage(resolved, markdown,
                    tables={f.stem: f.csv for f in FIGURES if f.table})


def _write_html(page: HtmlPage, folder: Path, written: list[str], out: FigureWriter) -> str:
    """``report.html`` with the images of the figures just drawn (none with
    ``--no-figures``: the page says so) and links to the files ``written``."""
    text = page.render(out.images, written, figures_drawn=bool(out.formats))
    (folder / REPORT_HTML).write_text(text, encoding="utf-8")
    return REPORT_HTML
