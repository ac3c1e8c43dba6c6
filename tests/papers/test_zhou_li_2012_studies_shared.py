"""The paper studies read what the pipeline already solved (issue 28, no work done twice).

The layout study's row of the design's own layout takes the pipeline's effective
stiffness, and the mesh study's row of the design's own mesh takes the pipeline's modes at
rest of the bare FE platform (:func:`~wheeliso.pipeline.platform.platform_modes`). Each
shared value is checked against the study's own separate computation (the code before the
share, called without the value), to the bit; a changed value handed in must change that
row and only that row (so the share is really read, not solved again).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import pytest

from wheeliso.errors import InputError
from wheeliso.fe.modes import nodal_mode_shapes
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.io.designfile.config import load_design
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.studies import layout_study, mesh_study, run_studies
from wheeliso.pipeline import design_model
from wheeliso.pipeline.stages import equivalent_support

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "zhou_li_2012_platform.toml"
#: Meshes of the fast checks: the example's own (4 elements per segment) and one other.
REFINEMENTS = (2, 4)


@pytest.fixture(scope="module")
def design():
    d = load_design(EXAMPLE)[0]
    assert d.platform is not None and d.platform.platform.elements_per_segment == 4
    return d


@pytest.fixture(scope="module")
def shared(design):
    """What the pipeline hands on: the effective stiffness and the bare model's modes,
    solved here the way the pipeline solves them (stages.reduced_beside, platform_modes)."""
    pd = design.platform
    return effective_stiffness(pd.platform), nodal_mode_shapes(
        design_model(design), n_modes=len(p.TABLE3_FEM_HZ))


def test_layout_row_from_the_pipeline_is_the_study_own(design, shared):
    own = layout_study(design.platform)
    got = layout_study(design.platform, effective=shared[0])
    assert got == own  # floats compared exactly (the dataclasses' ==)


def test_layout_study_reads_the_effective_stiffness_handed_in(design, shared):
    eff = shared[0]
    own = layout_study(design.platform)
    fake = replace(eff, Ks=2.0 * eff.Ks)
    got = layout_study(design.platform, effective=fake)
    layout = design.platform.platform.layout
    for a, b in zip(own, got, strict=True):
        if a.layout == layout:
            assert b.Ks == pytest.approx(tuple(2.0 * k for k in a.Ks), rel=1e-15)
        else:
            assert b == a


def test_mesh_row_from_the_pipeline_is_the_study_own(design, shared):
    own = mesh_study(design, refinements=REFINEMENTS)
    got = mesh_study(design, refinements=REFINEMENTS, design_modes=shared[1])
    assert got == own


def test_mesh_study_reads_the_modes_handed_in(design, shared):
    modes = shared[1]
    own = mesh_study(design, refinements=REFINEMENTS)
    fake = replace(modes, frequencies_hz=modes.frequencies_hz * 1.5)
    got = mesh_study(design, refinements=REFINEMENTS, design_modes=fake)
    changed = [a != b for a, b in zip(own, got, strict=True)]
    # only the design's mesh with beam mass (4, True): not 2, nor 4 without beam mass
    assert [(r.elements_per_segment, r.beam_mass) for r, c in zip(own, changed, strict=True)
            if c] == [(4, True)]
    row = got[REFINEMENTS.index(4)]
    assert row.frequencies_hz == pytest.approx(
        [1.5 * f for f in own[REFINEMENTS.index(4)].frequencies_hz], rel=1e-15)


def test_mesh_study_refuses_modes_too_few_or_damped(design, shared):
    modes = shared[1]
    few = replace(modes, frequencies_hz=modes.frequencies_hz[:6],
                  eigenvalues=modes.eigenvalues[:6])
    with pytest.raises(InputError, match="design_modes"):
        mesh_study(design, refinements=REFINEMENTS, design_modes=few)
    damped = replace(modes, eigenvalues=modes.eigenvalues - 0.1)
    with pytest.raises(InputError, match="design_modes"):
        mesh_study(design, refinements=REFINEMENTS, design_modes=damped)


@pytest.mark.parametrize("with_control", [pytest.param(False, marks=pytest.mark.slow), True])
def test_run_studies_hands_on_the_bare_platform(design, shared, with_control):
    """Without ``[control]`` the analysed platform is the bare one (``platform.modes``);
    with it the bare one's modes are ``platform.bare.modes`` and ``platform.modes`` those
    of the laminated platform, which the mesh study must not read (here: wrong ones)."""
    eff, modes = shared
    wrong = replace(modes, frequencies_hz=modes.frequencies_hz * 1.5)
    platform = (SimpleNamespace(effective=eff, modes=wrong, bare=SimpleNamespace(modes=modes))
                if with_control else SimpleNamespace(effective=eff, modes=modes, bare=None))
    analysis = SimpleNamespace(control=None, platform=platform)
    got = run_studies(design, equivalent_support(design.platform, eff),
                      analysis)  # type: ignore[arg-type]
    assert got.layouts == layout_study(design.platform)
    own = {(r.elements_per_segment, r.beam_mass): r
           for r in mesh_study(design, refinements=REFINEMENTS)}
    rows = {(r.elements_per_segment, r.beam_mass): r for r in got.mesh}
    assert rows[(4, True)] == own[(4, True)] and rows[(4, False)] == own[(4, False)]
    assert rows[(2, True)] == own[(2, True)]
