"""A user's text in a figure is drawn as written (io/reports/figure_files.py,
plot/style.plain_texts): a design name, a LOS or mode name with a ``$`` is no mathtext.
Before, ``name = "odd $\\frac$ name"`` made ``wheeliso analyze`` fail with exit 3."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from wheeliso.io.reports.figure_files import FigureWriter  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
ODD = r"odd $\frac$ name, $x^2$ and a lone $"


def test_a_dollar_in_a_title_is_written_not_parsed(tmp_path):
    fig, ax = plt.subplots()
    fig.suptitle(ODD)
    ax.set_title(ODD)
    ax.plot([0, 1], [0, 1], label=ODD)
    ax.legend()
    FigureWriter(("png", "svg")).save(fig, tmp_path / "odd")
    plt.close(fig)
    svg = (tmp_path / "odd.svg").read_text()
    # the text as text (svg.fonttype none): the dollars and the backslash are there
    assert svg.count("odd $\\frac$ name") >= 2
    assert (tmp_path / "odd.png").stat().st_size > 0


@pytest.mark.slow
def test_analyze_draws_a_design_whose_name_has_dollars(tmp_path):
    from wheeliso.cli import main

    text = (ROOT / "examples" / "zhou_li_2012.toml").read_text()
    lines = [f'name = "{ODD}"' if ln.startswith("name = ") else ln
             for ln in text.replace("\\", "\\\\").splitlines()]
    cfg = tmp_path / "odd.toml"
    cfg.write_text("\n".join(lines).replace(ODD, ODD.replace("\\", "\\\\")) + "\n")
    assert main(["analyze", str(cfg), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    assert (tmp_path / "out" / "campbell.png").is_file()


def test_a_dollar_in_a_tick_label_is_written_and_no_tick_is_made_for_it(tmp_path):
    """A user's name as a tick label (e.g. a layer's, a study parameter's) is drawn as
    written by the lean axis too (it copies its first tick's flag), and marking the texts
    makes no ``Tick`` per location on a lean axis (matplotlib's ``findobj`` made one for
    every location of both locators, only to set the flag)."""
    fig, (ax, logs) = plt.subplots(1, 2)
    ax.bar([0, 1], [1, 2])
    ax.set_xticks([0, 1], [r"odd $\frac$ name", "plain"])  # two $: mathtext, if parsed
    logs.loglog([1e-3, 1e3], [1e-3, 1e3])
    FigureWriter(("png", "svg")).save(fig, tmp_path / "ticks")
    svg = (tmp_path / "ticks.svg").read_text()
    plt.close(fig)
    assert "odd $\\frac$ name" in svg
    # the log axis' 6 decades have 26 minor locations in view: none became a Tick
    assert len(logs.xaxis.minorTicks) <= 1 and len(logs.yaxis.minorTicks) <= 1
