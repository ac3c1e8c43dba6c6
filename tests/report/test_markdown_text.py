"""Names from a design file (the design's, a fold's, a material's, a compared law's, a
placement candidate's) are shown in ``summary.md`` and ``compare.md`` as written: never
read as Markdown or raw HTML by a renderer (review: ``name = "<img src=x onerror=...>"``
reached summary.md as raw HTML, which GitHub renders; report.html escaped it).

Source of every expected value: the renderer, markdown-it-py in CommonMark mode with raw
HTML on (stricter than report.html's, which has it off) plus GFM tables and strikethrough,
an implementation independent of :mod:`wheeliso.user_text`: what it
shows must be the name, and it must make no element of the name's.
"""

from __future__ import annotations

import html
import random
import re
from dataclasses import replace
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

from wheeliso.cli import main
from wheeliso.design.settings import AnalysisSettings
from wheeliso.io.reports.compare_summary import CompareSummary
from wheeliso.io.reports.control_laws_summary import (
    DiskMarginRow,
    DiskMargins,
    LawRow,
    LawsSummary,
)
from wheeliso.io.reports.limits_summary import PlacementRowSummary, PlacementSummary
from wheeliso.pipeline.compare import compare
from wheeliso.user_text import md_code, md_text

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MD = MarkdownIt("commonmark", {"html": True}).enable(["table", "strikethrough"])
#: Raw HTML, an entity, emphasis, a link, a code span, table cell ends: each would be
#: read as Markdown or HTML if written as it is.
HOSTILE = ("A<B> & C <img src=x onerror=alert(1)> *e* __u__ [l](javascript:alert(1)) "
           "&amp; `c` |p| ~~s~~ <!-- x -->")
#: Elements the hostile name would make if it were read as Markdown or HTML.
MADE = ("<img", "<b>", "<em>", "<strong>e", "<a ", "<s>", "<del>", "<!--", "<code>c</code>")


def _shown(markdown: str) -> tuple[str, str]:
    """The HTML of ``markdown`` and its text (the tags dropped, the entities read)."""
    out = MD.render(markdown)
    return out, html.unescape(re.sub(r"<[^>]*>", "", out))


def _as_written(markdown: str, *names: str) -> None:
    out, text = _shown(markdown)
    made = [m for m in MADE if m in out]
    assert not made, (made, out)
    for name in names:
        assert " ".join(name.split()) in text


@pytest.mark.parametrize("name", [
    HOSTILE, "A<B> & C", "# heading", "1. a list", "2) another", "> quote", "[x]: /url",
    "![i](j)", "<http://example.com>", "a\\", "\\*", "__init__", "a_b_c", "&#42; &lt;",
])
def test_md_text_is_shown_as_written_in_a_paragraph_and_a_table_cell(name) -> None:
    for md in (md_text(name), f"x {md_text(name)} y", f"| a |\n|---|\n| {md_text(name)} |"):
        _, text = _shown(md)
        assert " ".join(name.split()) in text, (md, text)
    _as_written(md_text(name), name)


def test_md_text_leaves_a_plain_name_as_it_is() -> None:
    # every shipped example's name (examples/*.toml) has no character to escape
    for path in sorted(EXAMPLES.glob("*.toml")):
        m = re.search(r'^name = "(.*)"$', path.read_text(encoding="utf-8"), flags=re.M)
        if m:
            assert md_text(m.group(1)) == m.group(1)
    assert md_text("design_a, 3-4 kg (v2) + 12% & more") == "design_a, 3-4 kg (v2) + 12% & more"


def test_md_text_and_md_code_on_random_text_over_every_active_character() -> None:
    rng = random.Random(20261225)  # fixed: the same strings on every run
    alphabet = [*"ab 1<>&;#*_`[]()!|~\\:/-+=.?", "amp;", "#1;", "lt;", "http:"]
    for _ in range(3000):
        s = "".join(rng.choice(alphabet) for _ in range(rng.randint(1, 12))).strip()
        if not s:
            continue
        one = " ".join(s.split())
        assert _shown(md_text(s))[1] == one + "\n", (s, md_text(s))
        assert MD.renderInline(md_code(s)) == f"<code>{html.escape(one, quote=False)}</code>"


def test_a_design_fold_and_material_name_reach_summary_md_as_written(tmp_path) -> None:
    text = (EXAMPLES / "three_fold_platform.toml").read_text(encoding="utf-8")
    q = HOSTILE.replace("\\", "\\\\")
    for old, new in [('name = "three-fold"', f'name = "fold {q}"'),
                     ('material = "titanium"', f'material = {{name = "mat {q}", '
                      'youngs_modulus_Pa = 1.1e11, poisson_ratio = 0.34, '
                      'density_kg_m3 = 4430.0}')]:
        assert old in text
        text = text.replace(old, new, 1)
    text = re.sub(r"^name = .*$", lambda _: f'name = "design {q}"', text, count=1, flags=re.M)
    path = tmp_path / "d.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "o"
    assert main(["analyze", str(path), "--out", str(out), "--no-figures", "--quiet"]) == 0
    summary = (out / "summary.md").read_text(encoding="utf-8")
    _as_written(summary, f"design {HOSTILE}", f"fold {HOSTILE}", f"mat {HOSTILE}")
    assert summary.startswith(f"# wheeliso analysis: {md_text('design ' + HOSTILE)}\n")


def test_a_compared_laws_and_a_placement_candidates_name_as_written() -> None:
    disk = DiskMarginRow(3000.0, 0.5, 6.0, 30.0)
    row = LawRow(f"law {HOSTILE}", "velocity feedback, independent loops, Gc = 200", 1.0,
                 1.0, 1.0, 0.01, 4000.0, True, None, None, (), DiskMargins(disk, disk), None)
    laws = LawsSummary(3000.0, 3000.0, (0.0, 6000.0), 10, "static", 1.0, 1.0, None,
                       (row,), ())
    _as_written("\n".join(laws.markdown()), f"law {HOSTILE}")
    cand = PlacementRowSummary(1, f"cand {HOSTILE}", ((0, 1),), 1e-3, (), (), (), (), 0.01,
                               ())
    place = PlacementSummary("first six modes", "velocity feedback", 3000.0, (3000.0,), 6,
                             (cand,))
    _as_written("\n".join(place.markdown()), f"cand {HOSTILE}")


def test_compared_designs_names_reach_compare_md_as_written(paper_design) -> None:
    design = replace(paper_design, reference=None)
    comparison = compare([replace(design, name=f"one {HOSTILE}"),
                          replace(design, name=f"two {HOSTILE}")],
                         AnalysisSettings(n_speeds=41))
    _as_written(CompareSummary.of(comparison).markdown(), f"one {HOSTILE}", f"two {HOSTILE}")


def test_a_csv_files_name_reaches_summary_md_as_written(tmp_path) -> None:
    # a table's description names its file ("broadband PSD <name>.csv"): a file name is
    # anyone's text too; one with an escape sequence is written as its escape
    text = (EXAMPLES / "zhou_li_2012_spectra.toml").read_text(encoding="utf-8")
    head, rows = text.split("[[disturbance.broadband_psd]]", 1)
    cols = "frequency_hz,Fx_N2_per_Hz,Fy_N2_per_Hz,Fz_N2_per_Hz,Tx_N2_m2_per_Hz,Ty_N2_m2_per_Hz"
    psd = [cols, "1,1e-7,1e-7,1e-7,1e-9,1e-9", "1000,1e-7,1e-7,1e-7,1e-9,1e-9"]
    name = "psd <img src=x onerror=alert(1)> *e* \x1b]0;t\x07.csv"
    (tmp_path / name).write_text("\n".join(psd) + "\n", encoding="utf-8")
    assert "\n[" not in rows.replace("[[disturbance.broadband_psd]]", "")  # its last table
    path = tmp_path / "d.toml"
    toml = name.replace("\x1b", "\\u001b").replace("\x07", "\\u0007")
    path.write_text(head + f'broadband_psd_csv = "{toml}"\n', encoding="utf-8")
    out = tmp_path / "o"
    assert main(["analyze", str(path), "--out", str(out), "--no-figures", "--quiet"]) == 0
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "\x1b" not in summary and "\x07" not in summary
    _as_written(summary, "broadband PSD psd <img src=x onerror=alert(1)> *e* \\x1b]0;t\\x07.csv")


def _on_bus(tmp_path: Path, first_los: str) -> Path:
    for name in ("zhou_li_2012_on_bus.toml", "zhou_li_2012_bus.nc"):
        (tmp_path / name).write_bytes((EXAMPLES / name).read_bytes())
    csv = (EXAMPLES / "zhou_li_2012_telescope_los.csv").read_text(encoding="utf-8")
    assert "\ntip," in csv
    (tmp_path / "zhou_li_2012_telescope_los.csv").write_text(
        csv.replace("\ntip,", f"\n{first_los},", 1), encoding="utf-8")
    return tmp_path / "zhou_li_2012_on_bus.toml"


def test_a_line_of_sights_name_from_its_csv_reaches_summary_md_as_written(tmp_path) -> None:
    # the sensitivity CSV names the lines of sight: the LOS table, the requirements and
    # the criteria rows ("APE of the line of sight ...") show the name as written
    los = "tip <b>x</b> *e* [l](javascript:1)"
    out = tmp_path / "o"
    assert main(["analyze", str(_on_bus(tmp_path, los)), "--out", str(out), "--no-figures",
                 "--quiet"]) == 0
    summary = (out / "summary.md").read_text(encoding="utf-8")
    _as_written(summary, f"APE of the line of sight {los}")
    assert summary.count(md_text(los)) >= 4  # the criteria, the LOS and requirement rows


def test_a_line_of_sight_named_like_a_formula_is_refused(tmp_path, capsys) -> None:
    # it labels rows of the pointing CSVs: the label rule of a design's names
    out = tmp_path / "o"
    code = main(["analyze", str(_on_bus(tmp_path, "=cmd|' /C calc'!A0")), "--out", str(out),
                 "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and not out.exists()
    assert ("pointing.sensitivity: line of sight 1 = '=cmd|\\' /C calc\\'!A0' starts with '='"
            in err[0]), err[0]
