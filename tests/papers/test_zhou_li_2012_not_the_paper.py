"""A design that names the paper but changes its inputs is not called a reproduction.

A user who starts from the shipped paper template (``init-config``), changes the flywheel
mass and the stiffness and keeps ``reference = "zhou_li_2012"`` must not read "Reproduced
from the paper's stated inputs" above 6.96 Hz set beside the paper's 8.74 Hz. The inputs
compared are the paper's own (Table 1, section 3.3.1): the expected differences below are
the values the test itself changes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from wheeliso import analyze_design, zhou_li_2012
from wheeliso.io.designfile.config import load_design
from wheeliso.io.reports.summary import summary_dict, summary_markdown
from wheeliso.models.support import ElasticSupport
from wheeliso.papers.types import input_differences
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.comparison import NOTE, design_differences
from wheeliso.wheel import RigidBody

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@dataclass(frozen=True)
class _Inner:
    k: tuple[float, float]
    label: str | None = None


@dataclass(frozen=True)
class _Outer:
    name: str
    inner: _Inner
    mass: float


def test_input_differences_walks_fields_and_compares_numbers_to_rtol() -> None:
    a = _Outer("a", _Inner((1.0, 2.0)), 3.0)
    assert input_differences(a, a, "x") == []
    # within 1e-9 relative: the same input (a value read back from a file)
    assert input_differences(a, replace(a, mass=3.0 * (1 + 1e-12)), "x") == []
    assert input_differences(a, replace(a, mass=3.1), "x") == [("x.mass", 3.0, 3.1)]
    b = replace(a, name="b", inner=_Inner((1.0, 2.5), "s"))
    assert input_differences(a, b, "x") == [("x.name", "a", "b"),
                                            ("x.inner.k", (1.0, 2.0), (1.0, 2.5)),
                                            ("x.inner.label", None, "s")]
    assert input_differences(a, b, "x", ignore=frozenset({"name", "label"})) == [
        ("x.inner.k", (1.0, 2.0), (1.0, 2.5))]
    assert input_differences(a, _Inner((1.0, 2.0)), "x") == [("x", "_Outer", "_Inner")]


def test_every_shipped_paper_example_but_the_optimised_one_is_the_papers_design() -> None:
    for path in sorted(EXAMPLES.glob("zhou_li_2012*.toml")):
        design, _ = load_design(path)
        if design.reference is None:  # the BDF example cannot name the paper
            continue
        found = {k for k, _, _ in design_differences(design)}
        if path.stem == "zhou_li_2012_optimised":  # its platform is the optimiser's
            assert found == {"platform.platform.lh1", "platform.platform.lh4",
                             "platform.platform.width", "platform.platform.thickness"}
        else:
            assert found == set(), path.name


def test_an_edited_paper_design_says_it_is_not_a_reproduction() -> None:
    paper = zhou_li_2012()
    flywheel = RigidBody(8.0, paper.wheel.flywheel.inertia, name="flywheel")
    ks = (80e3, 80e3, 90e3) + tuple(p.KS_PAPER[3:])
    design = replace(paper, wheel=replace(paper.wheel, flywheel=flywheel),
                     support=ElasticSupport.proportional(
                         ks, h_AS=p.H_AS_PAPER_M, h_AF=p.H_AF_M, h_AO=p.H_AO_M,
                         beta=p.RAYLEIGH[1]))
    diffs = {k: (a, b) for k, a, b in design_differences(design)}
    assert diffs["wheel.flywheel.mass"] == (8.0, p.FLYWHEEL_MASS_KG)
    assert np.allclose(np.asarray(diffs["support.stiffness"][0])[:3], (80e3, 80e3, 90e3))
    # Cs = 1e-4 s Ks follows the new Ks; nothing else was changed
    assert set(diffs) == {"wheel.flywheel.mass", "support.stiffness", "support.damping"}
    a = analyze_design(design)
    assert a.reference is not None
    assert a.reference.note.startswith("Not a reproduction: this design's inputs differ "
                                       "from the paper's (wheel.flywheel.mass = 8 (paper 4)")
    assert "more" not in a.reference.note.split(", SI units")[0]  # all three named
    assert NOTE not in a.reference.note
    md = summary_markdown(summary_dict(a))
    assert "Not a reproduction" in md and "Reproduced from the paper's stated inputs" not in md


def test_the_papers_own_design_keeps_the_reproduction_note(paper_analysis) -> None:  # type: ignore[no-untyped-def]
    assert paper_analysis.reference is not None
    assert paper_analysis.reference.note.startswith(NOTE)


def test_the_note_names_four_inputs_and_counts_the_rest() -> None:
    from wheeliso.papers.zhou_li_2012.comparison import differences_note

    diffs = [(f"wheel.q{i}", float(i), 0.5) for i in range(6)]
    note = differences_note(diffs)
    assert "wheel.q3 = 3 (paper 0.5); and 2 more, SI units)" in note
    assert "wheel.q4" not in note


def test_the_note_prints_inputs_that_are_not_numbers() -> None:
    from wheeliso.papers.zhou_li_2012.comparison import differences_note

    note = differences_note([("platform.platform.width_orientation", "radial", None),
                             ("platform.platform", "MeshPlatform", "FoldedBeamPlatform")])
    assert "width_orientation = radial (paper none)" in note
    assert "platform.platform = MeshPlatform (paper FoldedBeamPlatform)" in note


def test_control_inputs_of_section_4_are_compared_and_evaluation_settings_are_not() -> None:
    """The intelligent example's [control] is the paper's section 4; a lower gain or
    thicker actuators change the printed rows (critical speed with layers, Table 4), a
    longer record or another evaluation speed do not."""
    design, _ = load_design(EXAMPLES / "zhou_li_2012_intelligent.toml")
    assert design.control is not None and design_differences(design) == []
    ctl = replace(design.control, gain=50.0, actuator_thickness=1e-3)
    found = {k: (a, b) for k, a, b in design_differences(replace(design, control=ctl))}
    assert found == {"control.gain": (50.0, 200.0),
                     "control.actuator_thickness": (1e-3, 2.5e-4)}
    ctl = replace(design.control, imbalance_duration=5.0, n_modes=12)
    assert design_differences(replace(design, control=ctl)) == []


def test_a_platform_from_a_mesh_is_one_difference_its_type() -> None:
    """A mesh platform cannot name the paper (the design file refuses it); were one
    compared, its geometry would be one difference, not silently the paper's."""
    design, _ = load_design(EXAMPLES / "zhou_li_2012_from_bdf.toml")
    assert design.reference is None
    assert design_differences(design) == [("platform.platform", "MeshPlatform",
                                           "FoldedBeamPlatform")]


def test_the_note_prints_arrays_and_flags_as_a_reader_would() -> None:
    from wheeliso.papers.zhou_li_2012.comparison import differences_note

    note = differences_note([("support.stiffness", (8e4, 8e4, 9e4), (1.0, 2.0, 3.0)),
                             ("platform.include_beam_mass", False, True)])
    assert "support.stiffness = [80000, 80000, 90000] (paper [1, 2, 3])" in note
    assert "platform.include_beam_mass = false (paper true)" in note
