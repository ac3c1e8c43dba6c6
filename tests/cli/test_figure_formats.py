"""``wheeliso analyze --formats`` and ``--no-figures``: which figure files a run writes.

The file lists are the contract of :func:`wheeliso.io.reports.write.report_files` (the output
folder is checked against it before the run): PNG only by default, each asked format
once, none with ``--no-figures``; the CSV behind each figure is written in every case and
``report.html`` holds every figure drawn as inline SVG (text as text), the very bytes of
``<stem>.svg`` when SVG is written.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wheeliso.cli import main
from wheeliso.errors import InputError
from wheeliso.io.outfolder.folder import MANIFEST
from wheeliso.io.reports.figure_files import FIGURE_FORMATS, parse_formats
from wheeliso.io.reports.html import inline_svg
from wheeliso.io.reports.write import report_files
from wheeliso.papers.zhou_li_2012 import zhou_li_2012

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

STEMS = ("campbell", "transmission_static", "transmission_dynamic")  # the default design's
CSVS = {f"{s}.csv" for s in STEMS}


def _names(folder) -> set[str]:
    return {p.name for p in folder.iterdir()} - {MANIFEST}


def test_report_files_follow_the_formats():
    design = zhou_li_2012()
    assert {n for n in report_files(design) if n.rsplit(".", 1)[0] in STEMS} == (
        CSVS | {f"{s}.png" for s in STEMS})
    every = report_files(design, ("png", "svg", "pdf"))
    assert {f"{s}.{e}" for s in STEMS for e in FIGURE_FORMATS} <= set(every)
    bare = report_files(design, ())
    assert CSVS <= set(bare)
    assert not [n for n in bare if n.endswith((".png", ".svg", ".pdf"))]


@pytest.mark.parametrize("text,expected", [("png", ("png",)), ("svg, PNG", ("png", "svg")),
                                           ("pdf,png,pdf", ("png", "pdf"))])
def test_parse_formats_orders_and_deduplicates(text, expected):
    assert parse_formats(text) == expected


@pytest.mark.parametrize("text", ["gif", "png,", "", "png;svg"])
def test_a_bad_format_is_refused_naming_the_option(text):
    with pytest.raises(InputError, match=r"--formats .*allowed: .*png, svg, pdf"):
        parse_formats(text)


def test_cli_bad_format_is_one_line_exit_2(tmp_path, capsys):
    assert main(["analyze", "--out", str(tmp_path / "o"), "--formats", "png,jpg"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "--formats" in err and "'jpg'" in err and "png, svg, pdf" in err
    assert not (tmp_path / "o").exists()  # refused before anything was written


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_svg_and_pdf_only(tmp_path):
    out = tmp_path / "o"
    assert main(["analyze", "--out", str(out), "--quiet", "--formats", "svg,pdf"]) == 0
    names = _names(out)
    assert names == set(report_files(zhou_li_2012(), ("svg", "pdf")))
    assert {f"{s}.{e}" for s in STEMS for e in ("svg", "pdf")} <= names
    assert not [n for n in names if n.endswith(".png")]
    assert (out / "campbell.pdf").read_bytes().startswith(b"%PDF")
    html = (out / "report.html").read_text(encoding="utf-8")
    assert _inline(html) == [inline_svg((out / f"{s}.svg").read_bytes(), s) for s in STEMS]


def _inline(html: str) -> list[str]:
    """Every inline ``<svg>`` figure element of a report.html, in page order."""
    return re.findall(r'<svg [^>]*class="figure">.*?</svg>', html, flags=re.S)


def test_default_report_holds_inline_svg_figures_with_text_as_text(builtin_run):
    # builtin_run: `analyze --out <out> --quiet` (exit 0), shared (tests/conftest.py)
    out = builtin_run.out
    assert not [n for n in _names(out) if n.endswith(".svg")]  # the page's SVG, no file
    html = (out / "report.html").read_text(encoding="utf-8")
    figures = _inline(html)
    assert [re.search(r'aria-label="([^"]+)"', f).group(1) for f in figures] == list(STEMS)
    assert "data:image/" not in html  # no PNG embedded beside them
    for svg in figures:
        assert "<text" in svg and "font-family" in svg  # svg.fonttype "none": text as text
        assert "<metadata>" not in svg and 'width="' not in svg.split(">", 1)[0]
        assert "viewBox" in svg.split(">", 1)[0]  # scaled by the page
    ids = re.findall(r'\sid="([^"]+)"', "".join(figures))
    clip_ids = [i for i in ids if re.fullmatch(r"p[0-9a-f]{10}", i)]
    assert clip_ids and len(set(clip_ids)) == len(clip_ids)  # salted per figure: unique


@pytest.mark.slow  # a whole run; the fast default run stays under 2 min
def test_svg_written_is_what_the_report_holds(tmp_path):
    out = tmp_path / "o"
    assert main(["analyze", "--out", str(out), "--quiet", "--formats", "png,svg"]) == 0
    html = (out / "report.html").read_text(encoding="utf-8")
    assert _inline(html) == [inline_svg((out / f"{s}.svg").read_bytes(), s) for s in STEMS]
    assert b"<text" in (out / "campbell.svg").read_bytes()


def test_no_figures_writes_the_data_and_says_so(tmp_path):
    out = tmp_path / "o"
    assert main(["analyze", "--out", str(out), "--quiet", "--no-figures"]) == 0
    names = _names(out)
    assert names == set(report_files(zhou_li_2012(), ()))
    assert CSVS <= names
    assert not [n for n in names if n.endswith((".png", ".svg", ".pdf"))]
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "data:image/" not in html and "--no-figures" in html


def test_formats_and_no_figures_exclude_each_other(tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["analyze", "--out", str(tmp_path / "o"), "--no-figures", "--formats", "png"])
    assert exc.value.code == 2


@pytest.mark.parametrize("command", ["analyze", "compare"])
def test_an_empty_format_list_is_refused_not_read_as_the_default(command, tmp_path, capsys):
    # --formats "" names no format: refused as parse_formats refuses it (above), not
    # taken for the default png
    designs = [] if command == "analyze" else [str(EXAMPLES / "zhou_li_2012.toml")] * 2
    code = main([command, *designs, "--out", str(tmp_path / "o"), "--formats", ""])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "--formats = ''" in err and "png, svg, pdf" in err
    assert not (tmp_path / "o").exists()
