"""An isolator's parameters are study parameters by its own schema rows (issue 25 §3).

A study parameter of ``[platform]`` is a numeric row of the base design's isolator's
table (:mod:`wheeliso.study.key_rows`): its unit, default and bounds are the row's. Checked
here on the hexapod (``isolator = "hexapod"``, examples/zhou_li_2012_hexapod.toml) and on
a toy isolator registered by this file only, with its own table of rows (no wheeliso file
changed).

Number checked, from a closed form: every stiffness of a rod strut (its ``EA``, ``EI``,
``GJ``) is proportional to the strut stiffness ``k`` and its mass is not, so
``K = k K_1`` and every undamped natural frequency scales as ``sqrt(k)``. Without
damping (Rayleigh 0) the frequencies at rest are the undamped ones, and the modal
reduction spans the same modes for every ``k`` (its static correction ``K^-1 F`` only
scales), so the ratio holds to the eigensolver's round-off: 1e-9 relative.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import pytest

from wheeliso.errors import InputError
from wheeliso.fe.hexapod import Hexapod
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.strut_geometry import CubicLayout
from wheeliso.io.designfile.isolators import ISOLATORS, IsolatorFormat, register_isolator
from wheeliso.io.designfile.schema import Key, Table, check_table, read, record
from wheeliso.io.designfile.schema_platform import ISOLATOR, MOUNTING
from wheeliso.spec import PlatformDesign
from wheeliso.study.design_points import parse_point
from wheeliso.study.evaluate import evaluate
from wheeliso.study.study_file import load_study

HEXAPOD = Path(__file__).resolve().parents[2] / "examples" / "zhou_li_2012_hexapod_rods.toml"


def _study(tmp_path: Path, design: Path | str, parameter: str, kind: str = "grid") -> Path:
    p = tmp_path / "study.toml"
    p.write_text(f'[study]\nkind = "{kind}"\ndesign = "{design}"\n'
                 f"[[study.parameters]]\n{parameter}\n", encoding="utf-8")
    return p


# ------------------------------------------------------------------ the hexapod's rows
@pytest.mark.parametrize(("parameter", "nominal", "unit", "label"), [
    ('key = "platform.strut_stiffness_N_per_m"\nvalues = [1e5, 3e5]', 2.0e5, "N/m",
     "strut stiffness [N/m]"),
    ('key = "platform.cube_edge_mm"\nvalues = [110.0, 130.0]', 120.0, "mm", "cube edge [mm]"),
    # not in the base design file: the row's default (docs/input.md: 0.5 mm, 0 N s/m)
    ('key = "platform.rod_radius_mm"\nvalues = [1.0, 2.0]', 0.5, "mm", "rod radius [mm]"),
    ('key = "platform.strut_damping_N_s_per_m"\nvalues = [0.0, 10.0]', 0.0, "N s/m",
     "strut damping [N s/m]"),
])
def test_a_hexapod_key_is_a_study_parameter_with_its_rows_unit(tmp_path, parameter, nominal,
                                                               unit, label):
    (p,) = load_study(_study(tmp_path, HEXAPOD, parameter)).parameters
    assert (p.nominal, p.unit, p.label) == (nominal, unit, label)


@pytest.mark.parametrize(("parameter", "message"), [
    # the row's bounds (strut stiffness >= 1 N/m), in the design file's own words
    ('key = "platform.strut_stiffness_N_per_m"\nvalues = [0.5, 1e5]',
     "study.parameters platform.strut_stiffness_N_per_m: min(values) = 0.5 N/m is outside "
     "the key's range: platform.strut_stiffness_N_per_m must be >= 1 N/m and <= 1e+12 N/m"),
    ('key = "platform.strut_damping_N_s_per_m"\ntolerance = 5.0',
     "nominal - tolerance = -5 N s/m is outside the key's range"),
    # a whole-number row, absent from the base design (no int there to say so)
    ('key = "platform.elements_per_strut"\nvalues = [4, 4.5]',
     "max(values) = 4.5 is outside the key's range: platform.elements_per_strut must be a "
     "whole number in [1, 64]"),
    # a row that is not a number: refused with the table's numeric keys
    ('key = "platform.layout"\nvalues = [1.0, 2.0]',
     "study.parameters platform.layout: platform.layout is a choice key (cubic, "
     "joint_circles); the numeric keys of [platform] are platform.cube_edge_mm, "),
    # a list row without its entry, a number with one
    ('key = "wheel.speed_range_rpm"\nvalues = [6000.0, 7000.0]',
     "wheel.speed_range_rpm is a list: vary one entry, wheel.speed_range_rpm[0]"),
    ('key = "platform.strut_mass_kg[0]"\nvalues = [0.004, 0.006]',
     "platform.strut_mass_kg is a number, not a list"),
    # a misspelt key: the nearest rows of the hexapod's table
    ('key = "platform.strut_stifness_N_per_m"\nvalues = [1e5, 2e5]',
     "close keys: platform.strut_stiffness_N_per_m"),
])
def test_a_hexapod_parameter_outside_its_row_is_refused(tmp_path, parameter, message):
    kind = "tolerance" if "tolerance" in parameter else "grid"
    with pytest.raises(InputError) as err:
        load_study(_study(tmp_path, HEXAPOD, parameter, kind))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_whole_row_absent_from_the_base_design_is_written_whole(tmp_path):
    s = load_study(_study(tmp_path, HEXAPOD, 'key = "platform.elements_per_strut"\n'
                                             "values = [2, 3]"))
    (p,) = s.parameters
    assert p.whole and p.nominal == 4.0  # the row's default
    design, _ = parse_point(s.design_document, s.design_path.parent, s.parameters, [3.0])
    assert design.platform is not None
    assert design.platform.platform.elements_per_strut == 3


# -------------------------------------------------- a toy isolator with its own rows
@dataclass(frozen=True)
class ToyStruts:
    """A toy: the cubic hexapod of the example with one parameter of its own, the strut
    stiffness ``k`` [N/m] (rods of 0.5 mm, 5 g, two elements each)."""

    k: float = 2.0e5

    kind: ClassVar[str] = "toy_struts"

    def _hexapod(self) -> Hexapod:
        return Hexapod(CubicLayout(0.12, 0.10, 0.035), self.k, strut_mass_kg=0.005,
                       struts="rods", elements_per_strut=2, rod_radius_m=5e-4)

    @property
    def label(self) -> str:
        return "toy_struts"

    @property
    def interface_radius(self) -> float:
        return self._hexapod().interface_radius

    @property
    def mesh_density(self) -> None:
        return None

    def describe(self) -> str:
        return "toy of six struts"

    def lowest_z(self) -> float:
        return self._hexapod().lowest_z()

    def mesh(self, *, master_height: float = 0.0) -> FrameMesh:
        return self._hexapod().mesh(master_height=master_height)

    def strips(self) -> None:
        return None

    def unsupported(self, feature: str) -> str | None:
        return self._hexapod().unsupported(feature)


TOY = Table("platform", (
    ISOLATOR,
    Key("toy_k_N_per_m", unit="N/m", default=2.0e5, lo=1.0, hi=1e9, why="a toy's spring",
        doc="each strut's stiffness", write=lambda pd: pd.platform.k),
    Key("toy_finish", kind="choice", default="matt", choices=("matt", "gloss"),
        doc="no effect", write=lambda pd: "matt"),
    *MOUNTING))


def _parse(p: dict[str, Any], folder: Path | None, wheel: Any) -> PlatformDesign:
    check_table(p, TOY)
    return PlatformDesign(ToyStruts(read(p, TOY, "toy_k_N_per_m")),
                          h_AF=read(p, TOY, "h_AF_m"), h_AO=read(p, TOY, "h_AO_m"),
                          rayleigh=(read(p, TOY, "rayleigh_alpha_per_s"),
                                    read(p, TOY, "rayleigh_beta_s")))


@pytest.fixture
def toy() -> Iterator[IsolatorFormat]:
    fmt = register_isolator(IsolatorFormat(ToyStruts.kind, _parse,
                                           lambda pd: {"isolator": ToyStruts.kind,
                                                       **record(TOY, pd)}, table=TOY))
    try:
        yield fmt
    finally:
        del ISOLATORS[ToyStruts.kind]


TOY_DESIGN = """schema_version = 1
name = "toy: the MWA on toy struts"

[wheel]
preset = "zhou_li_2012_mwa"

[platform]
isolator = "toy_struts"
h_AO_m = 0.065
rayleigh_alpha_per_s = 0.0
rayleigh_beta_s = 0.0

[analysis]
n_speeds = 50
"""


def test_a_registered_isolators_rows_are_study_parameters(tmp_path, toy):
    design = tmp_path / "toy.toml"
    design.write_text(TOY_DESIGN, encoding="utf-8")
    s = load_study(_study(tmp_path, design, 'key = "platform.toy_k_N_per_m"\n'
                                            "values = [5e4, 2e5]"))
    (p,) = s.parameters
    assert (p.nominal, p.unit) == (2.0e5, "N/m")  # the row's default and unit
    with pytest.raises(InputError, match=r"min\(values\) = 0.1 N/m is outside the key's "
                                         r"range: platform.toy_k_N_per_m must be >= 1 N/m"):
        load_study(_study(tmp_path, design, 'key = "platform.toy_k_N_per_m"\n'
                                            "values = [0.1, 2e5]"))
    with pytest.raises(InputError, match=r"platform.toy_finish is a choice key \(matt, "
                                         r"gloss\); the numeric keys of \[platform\] are "
                                         r"platform.toy_k_N_per_m, platform.h_AF_m"):
        load_study(_study(tmp_path, design, 'key = "platform.toy_finish"\nvalues = [1, 2]'))
    # the values reach the toy's model: its frequencies scale as sqrt(k) (module docstring)
    designs = [parse_point(s.design_document, design.parent, s.parameters, [k])[0]
               for k in (5e4, 2e5)]
    soft, stiff = evaluate(designs, metrics=["frequencies"], nominal=designs[1])
    assert soft.error is None and stiff.error is None
    for i in range(1, 7):
        ratio = stiff.values[f"f{i}_Hz"] / soft.values[f"f{i}_Hz"]
        assert ratio == pytest.approx(math.sqrt(2e5 / 5e4), rel=1e-9), i


# ----------------------------------------------------- the mass metric of any isolator
def _hexapod_design(struts: str = "rods") -> Any:
    from dataclasses import replace

    from wheeliso.io.designfile.config import load_design

    design, _ = load_design(HEXAPOD)
    pd = design.platform
    iso = replace(pd.platform, struts=struts)
    return replace(design, platform=replace(pd, platform=iso))


@pytest.mark.parametrize("struts", ["rods", "axial"])
def test_the_isolator_mass_of_a_hexapod_is_its_six_struts(struts):
    # the example's struts weigh 5 g each (examples/zhou_li_2012_hexapod.toml): along a
    # rod's beam elements (rho A L), or lumped half at each end of an axial strut (the
    # discrete elements' mass; beams: none); the rigid plate has no mass in the mesh
    (row,) = evaluate([_hexapod_design(struts)], metrics=["mass"])
    assert row.error is None
    assert row.values["isolator_mass_kg"] == pytest.approx(6 * 0.005, rel=1e-12)
    beams = 6 * 0.005 if struts == "rods" else 0.0
    assert row.values["platform_beam_mass_kg"] == pytest.approx(beams, abs=1e-15)


@pytest.mark.slow
def test_a_viscoelastic_design_is_evaluated_as_wheeliso_analyze_analyses_it():
    """A design whose stiffness follows a complex modulus (the mounts example): the batch
    evaluation takes the eigen stages on its realisation and the forces on its K(f), as
    the pipeline does, so its frequencies and peak force equal analyze_design's (a
    separate path: the pipeline's own basis selection and sweeps) to the basis
    tolerance; not the reference modulus's (which the frequencies would show: the
    material stiffens with frequency)."""
    import numpy as np

    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline.run import analyze_design

    design, settings = load_design(HEXAPOD.with_name("zhou_li_2012_mounts.toml"))
    (row,) = evaluate([design], metrics=["frequencies", "peaks"], settings=settings)
    assert row.error is None
    full = analyze_design(design, settings)
    f = np.sort(full.at_rest.frequencies_hz)[:6]
    got = np.array([row.values[f"f{i}_Hz"] for i in range(1, 7)])
    assert np.allclose(got, f, rtol=1e-3)
    peak = full.peaks_in_range["combined"]["Fx_out"].amplitude
    assert row.values["peak_Fx_out_N"] == pytest.approx(peak, rel=1e-3)


def test_a_file_key_is_refused_as_not_a_number(tmp_path):
    """A row of kind "other" (a file name, a table) reads "is not a number" (it read "is a
    other key", the schema's kind name)."""
    design = HEXAPOD.parent / "zhou_li_2012_from_bdf.toml"
    with pytest.raises(InputError) as err:
        load_study(_study(tmp_path, design, 'key = "platform.bdf"\nvalues = [1.0, 2.0]'))
    assert ("study.parameters platform.bdf: platform.bdf is not a number; the numeric keys "
            "of [platform] are ") in str(err.value)
