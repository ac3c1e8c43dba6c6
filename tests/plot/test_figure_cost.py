"""What keeps the report's drawing cheap (issue 11, "Faster drawing"), as checkable
structure: log axes labelled in plain text (no mathtext parser) and no mathtext in the
report's figures (the one drawing per figure file: tests/cli/test_figure_formats.py).

Expected labels are written out by hand from the definition ``x = c 10^e`` (``c`` in
[1, 10)); matplotlib's own default ``LogFormatterSciNotation`` gives the same numbers in
mathtext (``$\\mathdefault{3\\times10^{-4}}$``), checked below on the same ticks.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import pytest
from matplotlib.figure import Figure
from matplotlib.ticker import LogFormatterSciNotation

from wheeliso.io.reports.figure_files import FigureWriter
from wheeliso.plot.style import plain_log_labels, power_label


@pytest.mark.parametrize("x,label", [
    (1e-3, "10\u207b\u00b3"), (3e-4, "3\u00d710\u207b\u2074"), (1.0, "10\u2070"),
    (100.0, "10\u00b2"), (2e5, "2\u00d710\u2075"), (1e-14, "10\u207b\u00b9\u2074"),
    (7e-15, "7\u00d710\u207b\u00b9\u2075"), (50.0, "5\u00d710\u00b9")])
def test_power_label_writes_c_times_ten_to_the_e(x, label):
    assert power_label(x) == label


def test_power_label_other_base():
    assert power_label(8.0, 2.0) == "2\u00b3" and power_label(12.0, 2.0) == "1.5\u00d72\u00b3"


def _mathtext_number(text: str) -> float:
    """``$\\mathdefault{3\\times10^{-4}}$`` -> 3e-4 (matplotlib's default log label)."""
    m = re.fullmatch(r"\$\\mathdefault\{(?:([\d.]+)\\times)?10\^\{(-?\d+)\}\}\$", text)
    assert m, text
    return float(m.group(1) or 1.0) * 10.0 ** int(m.group(2))


def _plain_number(text: str) -> float:
    digits = str.maketrans("\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078"
                           "\u2079", "-0123456789")
    coeff, _, power = text.rpartition("\u00d7")
    return float(coeff or 1.0) * 10.0 ** int(power[2:].translate(digits))


def _log_figure() -> Figure:
    fig = Figure()
    ax, lin = fig.subplots(1, 2)
    ax.plot([1.0, 2.0], [3e-5, 4e-4])
    ax.set_yscale("log")  # less than two decades: minor ticks are labelled too
    ax.set_xscale("log")
    lin.plot([0.0, 1.0], [0.0, 1.0])
    fig.colorbar(ax.scatter([1.5], [1e-4], c=[1e-3], norm="log"), ax=lin)
    return fig


def test_plain_log_labels_keep_every_label_and_its_number():
    default, plain = _log_figure(), _log_figure()
    plain_log_labels(plain)
    for fig in (default, plain):
        fig.draw_without_rendering()
    for a, b in zip(default.axes, plain.axes, strict=True):
        for get in (lambda x: x.get_yticklabels(which="both"),
                    lambda x: x.get_xticklabels(which="both")):
            old = [t.get_text() for t in get(a)]
            new = [t.get_text() for t in get(b)]
            assert [o == "" for o in old] == [n == "" for n in new]  # same ticks labelled
            for o, n in zip(old, new, strict=True):
                if o and o.startswith("$"):
                    assert "$" not in n
                    assert _plain_number(n) == pytest.approx(_mathtext_number(o), rel=1e-12)
                else:
                    assert n == o  # linear axes untouched
    minor = [t.get_text() for t in plain.axes[0].get_yticklabels(minor=True) if t.get_text()]
    assert minor and all("\u00d7" in t for t in minor)  # e.g. 3x10^-4 between decades
    cbar = plain.axes[-1]  # the colour bar's log axis is relabelled too
    assert cbar.yaxis.get_scale() == "log"
    assert not isinstance(cbar.yaxis.get_major_formatter(), LogFormatterSciNotation)


def test_report_figures_carry_no_mathtext(tmp_path: Path, paper_design):
    """Every tick label of every figure the report writes is plain text."""
    from wheeliso.design.settings import AnalysisSettings
    from wheeliso.io.reports.write import _figures
    from wheeliso.pipeline import analyze_design

    class Keep(FigureWriter):
        figures: list = []

        def save(self, fig, stem):
            out = super().save(fig, stem)
            self.figures.append(fig)
            return out

    writer = Keep(("png",))
    design = replace(paper_design, reference=None)  # small and without the paper's studies
    analysis = analyze_design(design, AnalysisSettings(n_speeds=101))
    _figures(analysis, tmp_path, writer, log=True)
    assert len(writer.figures) == 3
    texts = [t.get_text() for fig in writer.figures for ax in fig.axes for t in
             (*ax.get_xticklabels(which="both"), *ax.get_yticklabels(which="both"))]
    assert any("10\u207b" in t for t in texts)  # log axes labelled 10^-n in plain text
    assert not [t for t in texts if "$" in t]
    legends = [t.get_text() for fig in writer.figures for ax in fig.axes
               if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert legends and not [t for t in legends if "$" in t]
