"""The figure table (io.report_figures.FIGURES) is the one source of the report's figures:
their files, the CSVs beside them and their captions."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wheeliso.io.designfile.config import load_design
from wheeliso.io.reports.captions import FIGURE_CAPTIONS, caption
from wheeliso.io.reports.figures import FIGURES, figures_of
from wheeliso.io.reports.write import report_files

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.toml")  # design files, not studies
                  if not p.name.startswith("study_"))
STEMS = [f.stem for f in FIGURES]


def test_each_stem_is_one_row():
    assert len(STEMS) == len(set(STEMS))
    assert all(re.fullmatch(r"[a-z0-9_]+", s) for s in STEMS)  # a file name as it is


@pytest.mark.parametrize("cfg", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_file_the_report_writes_comes_from_one_row(cfg):
    design = load_design(cfg)[0]
    names = report_files(design, ("png", "svg"))
    rows = figures_of(design)
    for ext in ("png", "svg"):
        stems = [n[:-len(ext) - 1] for n in names if n.endswith("." + ext)]
        assert stems == [f.stem for f in rows]  # the rows that apply, in their order
        assert all(STEMS.count(s) == 1 for s in stems)
    # the CSVs: one per row that declares data, then the control-law table
    tables = [n[:-4] for n in names if n.endswith(".csv")]
    laws = ["control_laws"] if design.control is not None and design.control.compare else []
    assert tables == [f.csv[:-4] for f in rows if f.data is not None] + laws


def test_the_examples_reach_every_row_but_the_run_up():
    # so the example test above checks nearly every row's `applies` against a design
    # that has the figure (the run-up's: tests/verification/test_run_up_report.py; the
    # random LOS on a structure's: tests/report/test_los_figures.py; a harmonic table's
    # at the payload: tests/report/test_payload_waterfall.py)
    reached = {f.stem for cfg in EXAMPLES for f in figures_of(load_design(cfg)[0])}
    assert set(STEMS) - reached <= {"run_up", "los_psd", "los_psd_distributed",
                                    "waterfall_payload"}


def test_every_row_has_its_caption_and_no_caption_is_without_a_row():
    assert list(FIGURE_CAPTIONS) == STEMS
    for f in FIGURES:
        assert caption(f.stem) == f.caption
        assert len(f.caption) > 40 and f.caption.endswith(".")  # a sentence, not a stub


def test_a_finished_run_wrote_the_csv_of_exactly_the_rows_that_declare_data(example_run):
    # `analyze examples/zhou_li_2012.toml` (tests/conftest.py): the files on disk
    design = load_design(ROOT / "examples" / "zhou_li_2012.toml")[0]
    on_disk = {p.stem for p in example_run.out.glob("*.csv")}
    assert on_disk == {f.csv[:-4] for f in figures_of(design) if f.data is not None}
    assert {p.stem for p in example_run.out.glob("*.png")} == {
        f.stem for f in figures_of(design)}


def test_no_figure_stem_is_written_out_in_the_report_module():
    # the hand-kept lists of stems (_figure_stems, _DATA_STEMS) are gone: a stem named
    # in io/reports/write.py would be a second source
    text = (ROOT / "src" / "wheeliso" / "io" / "reports" / "write.py").read_text(encoding="utf-8")
    assert not [s for s in STEMS if f'"{s}' in text]
