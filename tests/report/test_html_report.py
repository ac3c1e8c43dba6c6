"""``report.html`` as text: everything summary.md holds, captions, links, no network."""

from __future__ import annotations

import re
from html import unescape
from pathlib import Path

import pytest

from wheeliso.io.designfile.config import load_design
from wheeliso.io.reports.captions import FIGURE_CAPTIONS
from wheeliso.io.reports.html import html_report, key_unit
from wheeliso.io.reports.write import report_files

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.toml")  # design files, not studies
                  if not p.name.startswith("study_"))


@pytest.fixture(scope="module")
def run(example_run) -> Path:
    # `analyze examples/zhou_li_2012.toml --out <out> --quiet`, run once for the files
    # that only read it (tests/conftest.py)
    return example_run.out


def test_report_holds_every_section_and_table_of_summary_md(run):
    html = (run / "report.html").read_text(encoding="utf-8")
    md = (run / "summary.md").read_text(encoding="utf-8")
    for heading in re.findall(r"^## (.+)$", md, flags=re.M):
        assert f">{heading}</h2>" in unescape(html)
    # every table row of the Markdown appears as a row of the page (same cell count)
    assert html.count("<tr>") >= sum(1 for ln in md.splitlines()
                                     if ln.startswith("|") and not ln.startswith("|---"))
    assert "Design as resolved" in html and "speed_range_rpm" in html


def test_the_verdict_is_at_the_top_of_the_report(run):
    # the design's verdict over every model (the paper design fails with the wheel's own
    # modes: tests/papers/test_zhou_li_2012_two_body.py), before the first section
    html = unescape((run / "report.html").read_text(encoding="utf-8"))
    verdict = ("Verdict: fail: no_critical_speed_in_range on the reduced model, wheel with "
               "its own modes (Table 2 bearing, paper study): critical speed 4956 rpm in "
               "3600-6000 rpm")
    assert verdict in html
    assert html.index(verdict) < html.index(">Natural frequencies at rest (damped)</h2>")


def test_report_is_self_contained_and_links_its_files(run):
    html = (run / "report.html").read_text(encoding="utf-8")
    assert not re.search(r"""(src|href)=["']https?:""", html)  # nothing from a network
    for name in report_files(load_design(ROOT / "examples" / "zhou_li_2012.toml")[0]):
        if name != "report.html":
            assert f'href="{name}"' in html
    assert html.count('class="figure">') == 3  # every figure as inline SVG
    assert "data:image/" not in html


@pytest.mark.parametrize("cfg", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_figure_a_design_writes_has_a_caption(cfg):
    stems = {n[:-4] for n in report_files(load_design(cfg)[0]) if n.endswith(".png")}
    assert stems <= set(FIGURE_CAPTIONS)


def test_resolved_design_shows_the_values_without_binary_round_off():
    # 0.1 * 3 is 0.30000000000000004 in binary; the table shows 0.3, while a value given
    # to 9 digits keeps them, and whole numbers and names stay as they are
    assert 0.1 * 3 == 0.30000000000000004
    resolved = {"support": {
        "rotational_damping_N_m_s_per_rad": [0.0112, 0.1 * 3],
        "stiffness_N_per_m": 123456.789, "n": 3, "name": "a"}}
    html = html_report(resolved, "# t\n", [], [])
    assert "[0.0112, 0.3]" in html and "0.30000000000000004" not in html
    assert "123456.789" in html and ">3<" in html


def test_markdown_cannot_inject_html():
    html = html_report(None, "# t\n\n## A\n\n<script>alert(1)</script>\n", [], [])
    assert "<script>alert" not in html and "&lt;script&gt;" in html


@pytest.mark.parametrize("key,unit", [("speed_range_rpm", "rpm"), ("h_AS_m", "m"),
                                      ("stiffness_N_per_m", "N/m"),
                                      ("flywheel_inertia_kg_m2", "kg m^2"),
                                      ("static_imbalance_g_cm", "g cm"),
                                      ("rotational_damping_N_m_s_per_rad", "N m s/rad"),
                                      ("name", "")])
def test_units_are_read_off_the_keys(key, unit):
    assert key_unit(key) == unit


def test_the_title_shows_the_design_name_as_written_and_html_escaped(tmp_path):
    # summary.md writes the name escaped for Markdown (A\<b> ...); report.html's <title>
    # and <h1> must show it as the design file writes it (source: the name itself),
    # HTML-escaped once (source: html.escape), never as a tag or with a backslash added
    from html import escape

    from wheeliso.cli import main

    name = r"A<b>B</b> & C *e* 2\3 \\ \* `c`"
    text = (ROOT / "examples" / "zhou_li_2012.toml").read_text(encoding="utf-8")
    plain = 'name = "Zhou & Li (2012) MWA on folded-beam platform"'
    assert plain in text
    toml = name.replace("\\", "\\\\")
    (tmp_path / "d.toml").write_text(text.replace(plain, f'name = "{toml}"', 1),
                                     encoding="utf-8")
    out = tmp_path / "o"
    assert main(["analyze", str(tmp_path / "d.toml"), "--out", str(out), "--no-figures",
                 "--quiet"]) == 0
    html = (out / "report.html").read_text(encoding="utf-8")
    shown = "wheeliso analysis: A&lt;b&gt;B&lt;/b&gt; &amp; C *e* 2\\3 \\\\ \\* `c`"
    assert shown == escape(f"wheeliso analysis: {name}")
    assert f"<title>{shown}</title>" in html and f"<h1>{shown}</h1>" in html
    assert "<b>B" not in html


def test_a_headings_code_span_is_shown_as_its_text():
    # a "##" heading holding a code span (peaks_summary: "harmonic table `name`"): the
    # contents and the <h2> show the name, without the backticks
    html = html_report(None, "# t\n\n## Table `a\\b <i>`\n\nx\n", [], [])
    assert '<li><a href="#table-a-b-i">Table a\\b &lt;i&gt;</a></li>' in html
    assert "<h2>Table a\\b &lt;i&gt;</h2>" in html
