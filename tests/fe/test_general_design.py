"""General platforms in design files (issue 10, section 2): the keys, their errors, the
examples run end to end, the resolved record, the Nastran export and the piezo layers."""

from __future__ import annotations

import copy
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from wheeliso import analyze_design
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.errors import InputError
from wheeliso.fe.fold import GeneralPlatform
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.material import MATERIALS
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.designfile.nastran_deck import read_platform
from wheeliso.io.designfile.writer import design_toml
from wheeliso.io.exports.nastran import bdf_text
from wheeliso.io.reports.summary import summary_dict, summary_markdown

ROOT = Path(__file__).resolve().parents[2]
THREE_FOLD = ROOT / "examples" / "three_fold_platform.toml"
UNEVEN = ROOT / "examples" / "uneven_four_beam.toml"
PAPER = ROOT / "examples" / "zhou_li_2012_platform.toml"


def _data(path: Path) -> dict:
    return tomllib.loads(path.read_text())


def _design(data: dict):
    return parse_design(data, folder=ROOT / "examples")


def _error(data: dict) -> str:
    with pytest.raises(InputError) as info:
        _design(data)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


# ---------------------------------------------------------------- keys
def test_three_fold_example_reads_to_its_geometry() -> None:
    """The file's numbers: 3 beams every 120 deg, hub 30 mm, seven segments, titanium
    preset; O in the plane of the clamps, 40 mm below A (the lowest point)."""
    design, _ = _design(_data(THREE_FOLD))
    g = design.platform.platform
    assert isinstance(g, GeneralPlatform) and g.layout == "three-fold"
    np.testing.assert_allclose(np.degrees(g.beam_angles()), [0, 120, 240], atol=1e-12)
    assert g.hub_radius == pytest.approx(0.030, rel=1e-15)
    assert g.material == MATERIALS["titanium"]
    assert [s.direction for s in g.beams[0].fold.segments] == [
        "out", "down", "out", "up", "out", "down", "out"]
    assert design.platform.h_AO == pytest.approx(0.040, rel=1e-12)
    np.testing.assert_allclose(g.clamp_points()[0], [0.085, 0.0, -0.040], atol=1e-15)


def test_uneven_example_overrides_beam_3() -> None:
    """Beams at 0, 100, 200, 290 deg with the paper's fold; beam 3 its own fold 'short'
    with a beryllium-copper 10 x 1.2 mm middle strip and its root 5 mm up."""
    design, _ = _design(_data(UNEVEN))
    g = design.platform.platform
    paper = FoldedBeamPlatform().general.beams[0].fold
    assert [b.fold for b in g.beams[:3]] == [paper] * 3 and g.beams[3].fold.name == "short"
    mid = g.beams[3].fold.segments[2]
    assert mid.material == MATERIALS["beryllium_copper"]
    assert (mid.section.width, mid.section.thickness) == pytest.approx((0.010, 0.0012))
    assert g.beams[3].root_height == pytest.approx(0.005)
    assert design.platform.h_AO == 0.055  # given


def test_only_angles_keep_the_layout_fold_and_material_preset_on_the_template() -> None:
    """beam_angles_deg alone: the layout's fold on those angles; material alone keeps
    the template (a FoldedBeamPlatform) with the preset material."""
    data = _data(PAPER)
    data.pop("reference")
    for k in ("youngs_modulus_Pa", "shear_modulus_Pa", "density_kg_m3"):
        data["platform"].pop(k)
    data["platform"]["material"] = "aluminium"
    design, _ = _design(copy.deepcopy(data))
    assert isinstance(design.platform.platform, FoldedBeamPlatform)
    assert design.platform.platform.material == MATERIALS["aluminium"]
    data["platform"]["beam_angles_deg"] = [0, 90, 180, 270]
    g = _design(data)[0].platform.platform
    assert isinstance(g, GeneralPlatform) and g.layout == "paper"
    # the even angles give the template's K_A (the same structure)
    template = FoldedBeamPlatform(material=MATERIALS["aluminium"])
    Kt, Kg = effective_stiffness(template).K_A, effective_stiffness(g).K_A
    assert np.max(np.abs(Kg - Kt)) < 1e-9 * np.max(np.abs(Kt))


def test_custom_material_table_with_poisson_ratio() -> None:
    """[platform.material] with nu: G = E / (2 (1 + nu))."""
    data = _data(THREE_FOLD)
    data["platform"]["material"] = {"name": "my alloy", "youngs_modulus_Pa": 100e9,
                                    "poisson_ratio": 0.25, "density_kg_m3": 5000.0}
    m = _design(data)[0].platform.platform.material
    assert (m.E, m.G, m.density, m.name) == (100e9, 40e9, 5000.0, "my alloy")


def _with(path: Path, edit) -> dict:
    data = _data(path)
    edit(data["platform"])
    return data


@pytest.mark.parametrize("edit, words", [
    (lambda p: p["fold"]["segment"][1].update(length_mm=-3.0),
     "platform.fold.segment[2].length_mm"),
    (lambda p: p["fold"]["segment"][1].update(direction="sideways"),
     "platform.fold.segment[2].direction must be one of out, in, up, down, tangential"),
    (lambda p: p["fold"]["segment"][0].update(colour="red"),
     "unknown key 'platform.fold.segment[1].colour'"),
    (lambda p: p.update(beam_angles_deg=[0.0, 120.0, 360.0]),
     "beam 2 (at 360 deg) and beam 0 (at 0 deg) are at the same angle"),
    (lambda p: p["fold"]["segment"][6].update(direction="in", length_mm=60.0),
     "the clamp of beam 0 (at 0 deg) is 15 mm from the axis, inside the hub (radius 30 mm)"),
    (lambda p: p.update(beam_angles_deg=[0.0, 10.0, 240.0]),
     "segment 1 of beam 0 (at 0 deg) and segment 1 of beam 1 (at 10 deg) come within"),
    (lambda p: p["fold"]["segment"][2].update(direction="in", length_mm=15.0),
     "segment 1 of beam 0 (at 0 deg) and segment 4 of beam 0 (at 0 deg) come within 0 mm"),
    (lambda p: p.update(material="unobtainium"),
     "platform.material = 'unobtainium' is not a material preset; allowed: steel, "
     "aluminium, titanium, beryllium_copper"),
    # a string of 4 kB (MAX_TOML_STRING) is quoted short, as every value (errors.quoted)
    (lambda p: p.update(material="x" * 4000),
     "platform.material = '" + "x" * 40 + "'... (4000 characters) is not a material preset"),
    (lambda p: p.update(beam_angles_deg="\x1b]0;x\x07"),  # escaped and quoted, not raw
     "angles in [-360, 360] deg, got '\\x1b]0;x\\x07'"),
    (lambda p: p.update(n_beams=4), "platform.n_beams = 4 but platform.beam_angles_deg lists 3"),
    (lambda p: p.update(beam=[{"index": 3}]), "platform.beam[1].index must be a beam index"),
    (lambda p: p.update(layout="paper"), "platform.layout and [platform.fold] both give"),
    (lambda p: p["fold"].update(segment=[{"direction": "out", "length_mm": 1.0}] * 21),
     "at most 20"),
    (lambda p: p.update(h_AO_m=0.03),
     "platform.h_AO_m = 0.03 m puts the mounting plane O above the lowest point of the folds"
     " (0.04 m below A"),
    (lambda p: p["fold"]["segment"][3].update(width_mm=8.0),
     "platform.fold.segment[4] needs both width_mm and thickness_mm"),
    (lambda p: p.update(beam=[{"index": 1, "fold": {"segment": [
        {"direction": "out", "length_mm": 10.0}, {"direction": "down", "length_mm": 0.0}]}}]),
     "platform.beam[index = 1].fold.segment[2].length_mm must be >= 0.001 mm"),
    (lambda p: p.update(fold={"segment": [{"direction": "out", "length_mm": 20.0}]}),
     "the mounting plane O cannot be found from the geometry; give platform.h_AO_m"),
])
def test_bad_general_keys_get_one_line_errors(edit, words) -> None:
    assert words in _error(_with(THREE_FOLD, edit))


def test_reference_needs_the_template() -> None:
    data = _data(PAPER)
    data["platform"]["beam_angles_deg"] = [0, 100, 200, 290]
    assert "reference (the paper's studies) needs the paper's template" in _error(data)


# ---------------------------------------------------------------- end to end
def _small(path: Path):
    data = _data(path)
    data["analysis"]["n_speeds"] = 101
    data["platform"]["elements_per_segment"] = 1
    return _design(data)


@pytest.mark.parametrize("path", [THREE_FOLD, UNEVEN], ids=["three_fold", "uneven"])
def test_examples_run_end_to_end(path: Path) -> None:
    """The whole analysis (shrunk: 1 element per segment, 101 speeds) on each example:
    the FE model, its equivalent support and the criteria; K_A is symmetric positive
    definite and the six platform modes lie well below the local ones."""
    design, settings = _small(path)
    analysis = analyze_design(design, settings)
    K = analysis.platform.effective.K_A
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * np.max(np.abs(K)))
    assert np.all(np.linalg.eigvalsh(K) > 0)
    f = analysis.at_rest.frequencies_hz
    assert 1.0 < f[0] and f[5] < 30.0 < 100.0 < f[6]
    assert len(analysis.criteria) == 4 and analysis.responses["static"].speeds.size >= 101
    summary = summary_dict(analysis)
    g = design.platform.platform
    angles = [round(math.degrees(a), 9) for a in g.beam_angles()]
    assert summary["platform"]["beam_angles_deg"] == angles
    assert summary["platform"]["segments_per_beam"] == list(g.segment_counts())
    text = summary_markdown(summary)
    assert f"beams at {', '.join(f'{a:g}' for a in angles)} deg" in text


@pytest.mark.parametrize("path", [THREE_FOLD, UNEVEN], ids=["three_fold", "uneven"])
def test_resolved_design_file_reads_back_to_an_equal_design(path: Path) -> None:
    design, settings = _design(_data(path))
    again, _ = parse_design(tomllib.loads(design_toml(design, settings)), folder=ROOT)
    assert again.platform == design.platform


def test_bdf_export_of_a_general_platform_round_trips(tmp_path: Path, wheel) -> None:
    """The three-fold example as a deck, read back by wheeliso's reader: K_A and the
    first 20 frequencies agree to 1e-9 (one material, so one MAT1)."""
    design, _ = _small(THREE_FOLD)
    deck = tmp_path / "p.bdf"
    deck.write_text(bdf_text(design, design_sha256="0" * 64, source="three_fold.toml"))
    mesh_platform, _ = read_platform(deck)
    g = design.platform.platform
    Kg, Km = effective_stiffness(g).K_A, effective_stiffness(mesh_platform).K_A
    assert np.max(np.abs(Km - Kg)) < 1e-9 * np.max(np.abs(Kg))
    from wheeliso.models.modal_basis import undamped_modes

    w_g = undamped_modes(wheel_on_platform(g, wheel), 20)[0]
    w_m = undamped_modes(wheel_on_platform(mesh_platform, wheel), 20)[0]
    np.testing.assert_allclose(w_m, w_g, rtol=1e-9)


def test_bdf_export_refuses_two_materials() -> None:
    design, _ = _small(UNEVEN)
    with pytest.raises(InputError, match="writes one MAT1, but the platform's segments use 2 "
                       "materials"):
        bdf_text(design, design_sha256="0" * 64, source="uneven.toml")


# ---------------------------------------------------------------- piezo layers
def test_piezo_layers_on_the_vertical_segments_of_a_general_fold(wheel) -> None:
    """[control] on the three-fold example: the default segments are the vertical ones
    (2, 4, 6), one loop per beam and segment; the layers stiffen the platform."""
    data = _data(THREE_FOLD)
    data["platform"]["elements_per_segment"] = 1
    data["control"] = {}
    design, _ = _design(data)
    assert design.control.segments == (2, 4, 6)
    full = wheel_on_platform(design.platform.platform, wheel)
    lam = piezo_platform(full, segments=design.control.segments)
    assert lam.loops.names == tuple(f"b{b}_s{s}" for b in range(3) for s in (2, 4, 6))
    assert lam.system.K.diagonal().sum() > full.K.diagonal().sum()


def test_piezo_errors_name_segment_and_beam(wheel) -> None:
    data = _data(THREE_FOLD)
    data["platform"]["fold"] = {"segment": [
        {"direction": "out", "length_mm": 20.0}, {"direction": [1.0, -0.5], "length_mm": 30.0}]}
    data["control"] = {}
    assert "the platform's folds have no vertical segment in common" in _error(data)
    design, _ = _small(THREE_FOLD)
    full = wheel_on_platform(design.platform.platform, wheel)
    with pytest.raises(InputError, match=r"segment 8 does not exist on beam 0 \(at 0 deg\): "
                       r"its fold has segments 1..7"):
        piezo_platform(full, segments=(8,))
    uneven = _small(UNEVEN)[0].platform.platform
    with pytest.raises(InputError, match=r"piezo layers on segment 3 of beam 3 \(at 290 deg\)"):
        piezo_platform(wheel_on_platform(uneven, wheel), segments=(3,))


def test_material_presets_hold_their_sources_numbers() -> None:
    """Sources (fe/material.py): 7075-T6 71.7/26.9 GPa, 2810 kg/m^3; Ti-6Al-4V 114/44 GPa,
    4430 kg/m^3; C17200 18.5 Msi = 127.6 GPa with nu = 0.30, 8360 kg/m^3; steel Table 1."""
    want = {"steel": (2.1e11, 8.0e10, 7850.0), "aluminium": (71.7e9, 26.9e9, 2810.0),
            "titanium": (114e9, 44e9, 4430.0),
            "beryllium_copper": (18.5e6 * 6894.757 / 1e9 * 1e9, None, 8360.0)}
    for name, (E, G, rho) in want.items():
        m = MATERIALS[name]
        assert m.E == pytest.approx(E, rel=1e-3) and m.density == rho
        if G is not None:
            assert m.G == G
    assert MATERIALS["beryllium_copper"].poisson == pytest.approx(0.30, rel=1e-12)
    assert math.isclose(MATERIALS["titanium"].poisson, 114 / 88 - 1)


def test_drawings_show_a_general_platform(wheel) -> None:
    """plot_platform and plot_mode_shapes draw the uneven example: every clamp (and the
    raised root of beam 3) inside the drawn box, in mm; a mode panel per mode."""
    from wheeliso.fe.modes import nodal_mode_shapes
    from wheeliso.plot.fe_drawings import plot_mode_shapes, plot_platform

    g = _small(UNEVEN)[0].platform.platform
    system = wheel_on_platform(g, wheel)
    ax = plot_platform(system)
    box = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    points = np.vstack([g.clamp_points(), g.beam_points(3)[:1]]) * 1e3
    assert np.all((box[:, 0] <= points) & (points <= box[:, 1]))
    fig = plot_mode_shapes(nodal_mode_shapes(system, n_modes=7))
    assert len([a for a in fig.axes if a.name == "3d"]) == 7


def test_template_with_a_material_preset_reads_back_equal() -> None:
    """material = "titanium" on the paper's template: the resolved file names the preset
    (not E, G, density under another name), so it reads back to an equal design."""
    data = _data(PAPER)
    for k in ("youngs_modulus_Pa", "shear_modulus_Pa", "density_kg_m3"):
        data["platform"].pop(k)
    data["platform"]["material"] = "titanium"
    design, settings = _design(data)
    text = design_toml(design, settings)
    assert 'material = "titanium"' in text and "youngs_modulus_Pa" not in text
    again, _ = parse_design(tomllib.loads(text), folder=ROOT)
    assert again.platform == design.platform
