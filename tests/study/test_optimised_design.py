"""The optimised example design against the paper's: it meets every criterion of section
3.1 and transmits less force at O.

``examples/zhou_li_2012_optimised.toml`` is the optimum of ``examples/study_optimise.toml``
(regenerate: ``wheeliso study examples/study_optimise.toml --out optimise-out`` and copy
``optimise-out/optimum_design.toml`` with its header comment). Both designs are analysed
here by the full pipeline on their FE models (an independent path from the study's lean
evaluation); no number is typed in.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from wheeliso.design.settings import AnalysisSettings
from wheeliso.io.designfile.config import load_design
from wheeliso.pipeline import DesignAnalysis, analyze_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: 0 to 6600 rpm in 20 rpm steps: the range ends 3600 and 6000 rpm are grid speeds (the
#: peak force of an isolator sits at the top end), and the pipeline adds the critical
#: speeds to the response grid.
SETTINGS = AnalysisSettings(campbell_max_rpm=6600.0, n_speeds=331)


def _analysis(name: str) -> DesignAnalysis:
    design, _ = load_design(EXAMPLES / name)
    # the paper's studies and comparison are not what is checked here
    return analyze_design(replace(design, reference=None), SETTINGS)


def _peak(a: DesignAnalysis, output: str = "Fx_out") -> float:
    r = a.responses["combined"]  # static and dynamic imbalance together (Table 1 values)
    lo, hi = a.speed_range
    s = np.abs(r.speeds)
    inside = (s >= lo * (1 - 1e-12)) & (s <= hi * (1 + 1e-12))
    return float(r.amplitude(output)[inside].max())


@pytest.fixture(scope="module")
def paper() -> DesignAnalysis:
    return _analysis("zhou_li_2012_platform.toml")


@pytest.fixture(scope="module")
def optimised() -> DesignAnalysis:
    return _analysis("zhou_li_2012_optimised.toml")


def test_optimised_design_meets_every_criterion(optimised):
    assert optimised.platform is not None  # analysed on its FE model (seventh mode too)
    verdicts = {c.key: c.verdict for c in optimised.criteria}
    assert verdicts == dict.fromkeys(verdicts, "pass"), verdicts
    assert len(verdicts) == 4
    # the design's verdict: the reduced model beside the FE platform passes too (n/a:
    # its seventh frequency)
    assert [m.platform_model for m in optimised.verdict.models] == ["fe_platform",
                                                                    "reduced_model"]
    assert optimised.verdict.passes


def test_optimised_design_transmits_less_force_than_the_paper(paper, optimised):
    assert all(c.verdict == "pass" for c in paper.criteria)  # the paper's design passes too
    assert _peak(optimised) < _peak(paper)
    assert _peak(optimised, "Fy_out") < _peak(paper, "Fy_out")  # axisymmetric platform


def test_optimised_design_is_the_paper_platform_with_four_keys_changed():
    opt, _ = load_design(EXAMPLES / "zhou_li_2012_optimised.toml")
    ref, _ = load_design(EXAMPLES / "zhou_li_2012_platform.toml")
    assert opt.wheel == ref.wheel and opt.criteria == ref.criteria  # the paper's MWA
    po, pr = opt.platform.platform, ref.platform.platform
    changed = {k for k in ("lh1", "lv1", "lh2", "lv2", "lh3", "lh4", "width", "thickness")
               if getattr(po, k) != getattr(pr, k)}
    assert changed == {"lh1", "lh4", "width", "thickness"}  # the study's parameters
    assert replace(po, lh1=pr.lh1, lh4=pr.lh4, width=pr.width, thickness=pr.thickness) == pr
