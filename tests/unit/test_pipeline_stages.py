"""The pipeline's stages (issue 24 section 5): plain functions with typed results.

The reduced model beside an FE platform is a result of its own (:class:`ReducedBeside`:
its support and a :class:`SystemAnalysis`, no design analysis inside another), and it is
exactly the analysis of the same wheel on that support run as a design of its own; the
equivalent support follows the effective-stiffness method's definition (Eq. 6 and the
damping ``Cs = bb Ks`` of section 4.3); design data classes solve nothing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import replace

import numpy as np
import pytest

from wheeliso import equivalent_support
from wheeliso.design.settings import AnalysisSettings
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import (
    DesignAnalysis,
    ReducedBeside,
    SystemAnalysis,
    analyze_design,
)
from wheeliso.spec import PlatformDesign

SETTINGS = AnalysisSettings(n_speeds=241)


@pytest.fixture(scope="module")
def fe() -> tuple:  # type: ignore[type-arg]
    d = replace(zhou_li_2012_platform(), reference=None)
    return d, analyze_design(d, SETTINGS)


def test_the_reduced_model_beside_is_the_reduced_designs_own_analysis(fe) -> None:  # type: ignore[no-untyped-def]
    # independent route: the public API on a design with that support and no platform;
    # a wrong support, speed grid, run-up or com height in the stage changes some number
    d, a = fe
    red = a.platform.reduced
    assert isinstance(red, ReducedBeside) and isinstance(red.analysis, SystemAnalysis)
    assert not isinstance(red.analysis, DesignAnalysis)
    alone = analyze_design(replace(d, platform=None, support=red.support), SETTINGS)
    np.testing.assert_array_equal(red.analysis.at_rest.eigenvalues, alone.at_rest.eigenvalues)
    assert [c.speed for c in red.analysis.critical] == [c.speed for c in alone.critical]
    assert [c.speed for c in red.analysis.critical_no_gyro] == [
        c.speed for c in alone.critical_no_gyro]
    for name, resp in alone.responses.items():
        for out in ("Fx_out", "Mx_out", "Fz_out"):
            np.testing.assert_array_equal(red.analysis.responses[name].amplitude(out),
                                          resp.amplitude(out))
    assert red.analysis.criteria == alone.criteria
    assert a.verdict.models[1].criteria == tuple(red.analysis.criteria)  # counted


def test_equivalent_support_is_the_effective_stiffness_diagonal(fe) -> None:  # type: ignore[no-untyped-def]
    # Eq. 6: Ks and h_AS of the effective stiffness at A, the heights of the platform
    # design, damping Cs = bb Ks (the stiffness-proportional Rayleigh part, section 4.3)
    d, a = fe
    pd = d.platform
    eff = effective_stiffness(pd.platform)
    np.testing.assert_array_equal(eff.Ks, a.platform.effective.Ks)
    support = equivalent_support(pd)  # computes the effective stiffness itself
    assert support == equivalent_support(pd, eff) == a.platform.reduced.support
    assert support.stiffness == pytest.approx(tuple(eff.Ks), rel=1e-15)
    assert support.damping == pytest.approx(tuple(pd.rayleigh[1] * k for k in eff.Ks),
                                            rel=1e-15)
    assert (support.h_AS, support.h_AF, support.h_AO) == (
        pytest.approx(float(eff.h_AS), rel=1e-15), pd.h_AF, pd.h_AO)


def test_design_data_classes_solve_nothing() -> None:
    # issue 24 section 5: the solving methods moved to the pipeline's stages
    own = {name for name, v in vars(PlatformDesign).items() if callable(v)}
    assert own <= {"__init__", "__post_init__", "__eq__", "__hash__", "__repr__",
                   "__setattr__", "__delattr__", "__getstate__", "__setstate__",
                   "__replace__"}, own


def test_every_system_field_is_a_design_analysis_field() -> None:
    # DesignAnalysis carries a SystemAnalysis's fields flat, under the same names
    system = {f.name: f.type for f in dataclasses.fields(SystemAnalysis)}
    design = {f.name: f.type for f in dataclasses.fields(DesignAnalysis)}
    assert {k: design.get(k) for k in system} == system
