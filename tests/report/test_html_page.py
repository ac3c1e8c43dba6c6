"""``report.html`` made ready while the figures are drawn (io/reports/html.HtmlPage,
io/reports/write.write_report) is the page :func:`html_report` builds in one go from the
files as they were written; a figure's SVG (io/reports/figure_files.svg_bytes, written
into text) is the bytes matplotlib writes into a binary file with the same settings."""

from __future__ import annotations

import json
from io import BytesIO
from pathlib import Path

from matplotlib import rc_context
from matplotlib.figure import Figure

from wheeliso.io.designfile.provenance import provenance
from wheeliso.io.reports.figure_files import svg_bytes
from wheeliso.io.reports.figures import FIGURES
from wheeliso.io.reports.html import REPORT_HTML, HtmlPage, html_report
from wheeliso.io.reports.write import write_report
from wheeliso.pipeline import DesignAnalysis


def test_report_page_is_the_page_built_from_the_files_written(
        paper_analysis: DesignAnalysis, tmp_path: Path) -> None:
    """The reference: html_report from summary.md and summary.json read back from the
    folder, each figure's SVG from its ``.svg`` file (the same bytes the page holds,
    figure_files' docstring) and the list of files written, as the report built it
    before its page was made while the figures were drawn."""
    prov = provenance(["analyze", "a test"], None, paper_analysis.design,
                      paper_analysis.settings)
    written, _ = write_report(paper_analysis, tmp_path, formats=("svg",), provenance=prov)
    assert written[-1] == REPORT_HTML
    summary = json.loads((tmp_path / "summary.json").read_text(encoding="utf-8"))
    resolved = summary["provenance"]["design_resolved"]
    assert resolved  # the page's section "Design as resolved" is made from it
    figures = [(n[:-4], (tmp_path / n).read_bytes()) for n in written if n.endswith(".svg")]
    assert len(figures) == 3  # campbell, transmission_static, transmission_dynamic
    expected = html_report(resolved, (tmp_path / "summary.md").read_text(encoding="utf-8"),
                           figures, written[:-1],
                           tables={f.stem: f.csv for f in FIGURES if f.table})
    assert (tmp_path / REPORT_HTML).read_text(encoding="utf-8") == expected


def test_a_page_renders_alike_for_every_set_of_figures_it_is_given() -> None:
    """One page made once, rendered with no figure, then with one (and the run without
    figures saying so), holds each time what a page made for that call holds: what
    render is given does not stay behind in the page (the sections' ids included)."""
    md = "# A design\n\nIntro.\n\n## Figures\n\nA section named as the page's own.\n"
    page = HtmlPage({"name": "x", "support": {"k_N_per_m": 1.0}}, md)
    svg = b"<?xml version='1.0'?>\n<svg width='1' height='1'><g/></svg>"
    calls = [([], ["a.csv"], True), ([("campbell", svg)], ["campbell.svg"], True),
             ([], ["a.csv"], False), ([], ["a.csv"], True)]
    for figures, files, drawn in calls:
        fresh = HtmlPage({"name": "x", "support": {"k_N_per_m": 1.0}}, md)
        assert page.render(figures, files, figures_drawn=drawn) == fresh.render(
            figures, files, figures_drawn=drawn)
    text = page.render([("campbell", svg)], ["campbell.svg"])
    # the Markdown's own "Figures" section keeps its id, the figures get the next one
    assert 'id="figures"' in text and 'id="figures-2"' in text


def _figure() -> Figure:
    fig = Figure(figsize=(3.0, 2.0))
    ax = fig.subplots()
    ax.loglog([1.0, 10.0, 100.0], [3.0, 0.2, 5.0], label="a curve, µrad & <x>")
    ax.set_title("title: 6.17 Hz")
    ax.legend()
    return fig


def test_svg_written_into_text_is_the_bytes_of_a_binary_file() -> None:
    """The reference: matplotlib's own SVG into a binary buffer (a codec writer), with
    the settings svg_bytes states (text as text, ids salted by the name, no date)."""
    reference = BytesIO()
    with rc_context({"svg.fonttype": "none", "svg.hashsalt": "wheeliso-fig"}):
        _figure().savefig(reference, format="svg", metadata={"Date": None})
    assert svg_bytes(_figure(), "fig") == reference.getvalue()
    assert "µrad &amp; &lt;x&gt;" in reference.getvalue().decode("utf-8")
