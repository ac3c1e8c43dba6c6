"""The compare report's transmissibility panel: a design whose load has no in-plane force
on the hard mount (a pure moment) has no ratio to draw, and its legend entry says so."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso.design.settings import AnalysisSettings

pytest.importorskip("matplotlib")


def test_a_design_with_no_hard_mount_force_is_named_not_drawn(paper_design):
    from wheeliso.pipeline.compare import compare
    from wheeliso.plot.compare import plot_compare_transmissibility

    design = replace(paper_design, reference=None)
    both = compare([design, design], AnalysisSettings(n_speeds=241))
    first, second = both.columns
    # the second design's load as a pure moment: on the hard mount the force at O is the
    # force at the wheel (F_O = F), zero at every speed
    moment_only = replace(second, force_hard=np.zeros_like(second.force_hard))
    ax = plot_compare_transmissibility(replace(both, columns=(first, moment_only)))
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    name = f"{moment_only.name}: no hard-mount force to divide by (not drawn)"
    assert name in [t.get_text() for t in ax.get_legend().get_texts()]
    assert not np.any(np.isfinite(np.asarray(lines[name].get_ydata(), dtype=float)))
    drawn = np.asarray(lines[first.name].get_ydata(), dtype=float)
    assert np.any(np.isfinite(drawn))
