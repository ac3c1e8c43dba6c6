"""3-D drawings of the FE platform (wheeliso.plot.fe_drawings).

The references are the model's own data: node coordinates, connectivity, tags and
constraints of ``FoldedBeamPlatform.mesh`` and the modes of ``nodal_mode_shapes``; the
drawing must reproduce them exactly (to round-off) in mm.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from wheeliso.errors import InputError
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.modes import NodalModes, nodal_mode_shapes
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012 import zhou_li_2012
from wheeliso.plot.fe_drawings import MODE_SCALE_FRACTION, plot_mode_shapes, plot_platform
from wheeliso.plot.fe_frame import BEAM_STYLE, _frame_of

PLATFORM = FoldedBeamPlatform(elements_per_segment=2)  # paper layout, coarse for speed


@pytest.fixture(scope="module")
def system() -> SecondOrderSystem:
    return wheel_on_platform(PLATFORM, zhou_li_2012().wheel)


@pytest.fixture(scope="module")
def modes(system: SecondOrderSystem) -> NodalModes:
    return nodal_mode_shapes(system, n_modes=7)


def _lines(ax, gid: str) -> list:
    return [ln for ln in ax.get_lines() if ln.get_gid() == gid]


def _xyz(line) -> np.ndarray:
    return np.column_stack(line.get_data_3d())


def _collections(ax, gid: str) -> list:
    return [c for c in ax.collections if c.get_gid() == gid]


def _polylines(collection) -> list[np.ndarray]:
    """The (k, 3) polylines [mm] of a Line3DCollection as given to it (matplotlib keeps
    them in ``_segments3d``; ``get_segments`` holds the 2-D projection)."""
    return [np.asarray(p, dtype=float) for p in collection._segments3d]


def _segments(collection) -> np.ndarray:
    """(m, 2, 3) straight pieces [mm] of a collection's polylines, in drawing order."""
    return np.concatenate([np.stack([p[:-1], p[1:]], axis=1) for p in _polylines(collection)])


def _beam_segments(ax, gid: str = "beam") -> np.ndarray:
    """Every beam segment drawn, collection after collection."""
    return np.concatenate([_segments(c) for c in _collections(ax, gid)])


def test_one_segment_per_element_and_per_rigid_link(system: SecondOrderSystem) -> None:
    ax = plot_platform(system)
    mesh = PLATFORM.mesh(master_height=system.fe.h_AF)
    # one collection per beam colour (horizontal, vertical), one segment per element
    assert len(_collections(ax, "beam")) == 2
    assert len(_beam_segments(ax)) == mesh.n_elements == 40  # 4 beams x 5 segments x 2
    # each fold segment (a run of elements of one direction) is one polyline
    assert sum(len(_polylines(c)) for c in _collections(ax, "beam")) == 4 * 5
    (links,) = _collections(ax, "link")
    assert len(_segments(links)) == len(mesh.rigid[0]) == 4  # wheel CoM -> plate nodes
    assert len(_lines(ax, "wheel")) == 1
    assert not _lines(ax, "beam")  # no per-element lines (issue 10: 19000 at 64 elements)


def test_beam_segments_join_the_element_nodes_in_mm(system: SecondOrderSystem) -> None:
    ax = plot_platform(system)
    nodes, elements = system.fe.mesh.nodes, system.fe.mesh.elements
    vertical = np.isin(system.fe.mesh.element_tags["segment"], (2, 4))
    horizontal_col, vertical_col = _collections(ax, "beam")  # first element: horizontal
    np.testing.assert_allclose(_segments(horizontal_col), 1e3 * nodes[elements[~vertical]],
                               atol=1e-9)
    np.testing.assert_allclose(_segments(vertical_col), 1e3 * nodes[elements[vertical]],
                               atol=1e-9)


def test_vertical_colour_matches_segment_tags(system: SecondOrderSystem) -> None:
    # FoldedBeamPlatform.mesh docstring: segments 2 and 4 are the vertical ones
    ax = plot_platform(system)
    vertical_tag = np.isin(system.fe.mesh.element_tags["segment"], (2, 4))
    by_colour = {to_hex(c.get_color()[0]): c for c in _collections(ax, "beam")}
    for kind, count in (("vertical", vertical_tag.sum()), ("horizontal", (~vertical_tag).sum())):
        colour, label = BEAM_STYLE[kind]
        col = by_colour[to_hex(colour)]
        assert len(_segments(col)) == count and col.get_label() == label
    assert 0 < vertical_tag.sum() < vertical_tag.size


def test_links_go_from_the_wheel_com_to_the_plate_nodes(system: SecondOrderSystem) -> None:
    ax = plot_platform(system)
    nodes = system.fe.mesh.nodes
    plate = PLATFORM.mesh().rigid[0]
    (links,) = _collections(ax, "link")
    ends = sorted(tuple(np.round(seg[1], 9)) for seg in _segments(links))
    assert ends == sorted(tuple(np.round(1e3 * nodes[i], 9)) for i in plate)
    for seg in _segments(links):
        np.testing.assert_allclose(seg[0], [0.0, 0.0, 1e3 * system.fe.h_AF])
    ((_, dashes),) = links.get_linestyle()
    assert dashes is not None and len(dashes) == 2  # "--": one dash, one gap


@pytest.mark.parametrize("kind", ["full", "reduced", "modes"])
def test_drawn_node_sets_are_the_mesh_constraints(
    system: SecondOrderSystem, modes: NodalModes, kind: str
) -> None:
    obj = {"full": system, "reduced": modal_reduction(system, 8), "modes": modes}[kind]
    frame = _frame_of(obj, None)
    mesh = PLATFORM.mesh()
    assert frame.master == 0
    assert frame.slaves == mesh.rigid[0]
    assert frame.clamped == mesh.clamped


def test_limits_contain_every_node_and_o_with_equal_aspect(system: SecondOrderSystem) -> None:
    ax = plot_platform(system)
    pts = 1e3 * np.vstack([system.fe.mesh.nodes, [0.0, 0.0, -system.fe.h_AO]])
    limits = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    assert np.all(pts.min(axis=0) >= limits[:, 0])
    assert np.all(pts.max(axis=0) <= limits[:, 1])
    # equal aspect: the box sides are proportional to the data ranges
    box = np.asarray(ax.get_box_aspect())
    span = limits[:, 1] - limits[:, 0]
    np.testing.assert_allclose(box / box[0], span / span[0], rtol=1e-9)
    assert ax.get_zlabel() == "z [mm]"


def test_points_a_and_o_labelled(system: SecondOrderSystem, modes: NodalModes) -> None:
    labels = {t.get_text().strip() for t in plot_platform(system).texts}
    assert labels == {"A", "O"}
    # NodalModes do not carry h_AO: O only when given
    assert {t.get_text().strip() for t in plot_platform(modes).texts} == {"A"}
    ax = plot_platform(modes, h_AO=0.055)
    assert {t.get_text().strip() for t in ax.texts} == {"A", "O"}
    assert ax.get_zlim()[0] <= -55.0


def test_draws_on_a_given_3d_axes_and_saves(system: SecondOrderSystem, tmp_path: Path) -> None:
    fig = Figure()
    ax = fig.add_subplot(projection="3d")
    assert plot_platform(system, ax, title="paper platform") is ax
    assert ax.get_title() == "paper platform"
    fig.savefig(tmp_path / "platform.png")
    assert (tmp_path / "platform.png").stat().st_size > 0


def test_plot_platform_rejects_bad_input(system: SecondOrderSystem) -> None:
    with pytest.raises(TypeError):
        plot_platform(system, colour="red")  # type: ignore[call-arg]
    with pytest.raises(InputError, match="3-D axes"):
        plot_platform(system, Figure().add_subplot())
    with pytest.raises(InputError, match="finite element"):
        plot_platform(np.zeros((3, 3)))  # type: ignore[arg-type]
    with pytest.raises(InputError, match="h_AO"):
        plot_platform(system, h_AO=-1.0)


def test_one_axes_per_mode_titled_with_its_frequency(modes: NodalModes) -> None:
    types = ["radial", "radial", "axial_rotation", "axial_translation", "rocking", "rocking",
             "local"]
    # mode types are titled by their display names (the paper's words, section 3.3.2:
    # "axial rotation", "axial translation"); a label that is no mode type as given
    shown = ["radial", "radial", "axial rotation", "axial translation", "rocking", "rocking",
             "local"]
    fig = plot_mode_shapes(modes, types=types)
    assert len(fig.axes) == 7
    for i, ax in enumerate(fig.axes):
        title = ax.get_title()
        assert f"mode {i + 1}" in title
        assert f"{modes.frequencies_hz[i]:.2f} Hz" in title
        assert title.endswith("\n" + shown[i])
    assert len(plot_mode_shapes(modes, n_modes=3).axes) == 3


def test_deformed_nodes_are_nodes_plus_scale_times_shape(modes: NodalModes) -> None:
    scale = 0.004  # m per unit shape
    fig = plot_mode_shapes(modes, n_modes=4, scale=scale)
    i = 3  # axial mode: node 0 (wheel CoM) and the plate move
    ax = fig.axes[i]
    expected = 1e3 * (modes.nodes + scale * modes.shapes[i, :, :3].real)
    # one colour per configuration: one collection each, segments in element order
    (moved,) = _collections(ax, "beam")
    (rest,) = _collections(ax, "undeformed-beam")
    np.testing.assert_allclose(_segments(moved), expected[modes.elements], atol=1e-9)
    np.testing.assert_allclose(_segments(rest), 1e3 * modes.nodes[modes.elements], atol=1e-9)
    # the links start at the displaced wheel CoM
    (link,) = _collections(ax, "link")
    np.testing.assert_allclose(_segments(link)[:, 0], np.tile(expected[0], (4, 1)), atol=1e-9)


def test_default_scale_makes_the_peak_15_percent_of_the_platform(modes: NodalModes) -> None:
    fig = plot_mode_shapes(modes, n_modes=7)
    size = 1e3 * np.max(np.ptp(modes.nodes, axis=0))  # 190 mm: clamp to clamp
    assert size == pytest.approx(190.0)
    for i, ax in enumerate(fig.axes):
        # every node is an end of a beam or of a link (the wheel CoM is in no beam)
        moved = np.vstack([_segments(c).reshape(-1, 3) for g in ("beam", "link")
                           for c in _collections(ax, g)])
        rest = np.vstack([_segments(c).reshape(-1, 3) for g in ("beam", "link")
                          for c in _collections(ax, "undeformed-" + g)])
        peak = np.max(np.linalg.norm(moved - rest, axis=1))
        assert peak == pytest.approx(MODE_SCALE_FRACTION * size, rel=1e-9), i


def test_complex_modes_are_drawn_at_phase_zero(system: SecondOrderSystem, tmp_path: Path
                                               ) -> None:
    spinning = nodal_mode_shapes(modal_reduction(system, 10), n_modes=2, speed=300.0)
    assert np.iscomplexobj(spinning.shapes) and np.abs(spinning.shapes.imag).max() > 0
    fig = plot_mode_shapes(spinning, n_modes=2, scale=0.01)
    (a, b) = spinning.elements[5]
    expected = 1e3 * (spinning.nodes + 0.01 * spinning.shapes[1, :, :3].real)[[a, b]]
    (beams,) = _collections(fig.axes[1], "beam")
    np.testing.assert_allclose(_segments(beams)[5], expected, atol=1e-9)
    fig.savefig(tmp_path / "modes.png")
    assert (tmp_path / "modes.png").stat().st_size > 0


def test_plot_mode_shapes_rejects_bad_input(modes: NodalModes, system: SecondOrderSystem
                                            ) -> None:
    with pytest.raises(TypeError):
        plot_mode_shapes(modes, colour="red")  # type: ignore[call-arg]
    with pytest.raises(InputError, match="n_modes"):
        plot_mode_shapes(modes, n_modes=8)  # only 7 computed
    with pytest.raises(InputError, match="n_modes"):
        plot_mode_shapes(modes, n_modes=0)
    with pytest.raises(InputError, match="types"):
        plot_mode_shapes(modes, n_modes=2, types=["radial"])
    with pytest.raises(InputError, match="scale"):
        plot_mode_shapes(modes, scale=0.0)
    with pytest.raises(InputError, match="NodalModes"):
        plot_mode_shapes(system)  # type: ignore[arg-type]


def _three_legs() -> SecondOrderSystem:
    from wheeliso.fe.fold import Beam, Fold, GeneralPlatform, Segment

    leg = Fold((Segment("out", 0.02), Segment("down", 0.04)), "L-bracket")
    beams = tuple(Beam(np.radians(a), leg) for a in (0.0, 120.0, 240.0))
    return wheel_on_platform(GeneralPlatform(beams, 0.025, elements_per_segment=1),
                             zhou_li_2012().wheel)


def test_view_keeps_every_beam_off_the_line_of_sight(system: SecondOrderSystem) -> None:
    # matplotlib's default view (azimuth -60 deg) looks straight along a beam at 120 deg,
    # which then draws on top of itself: the view turns until every beam is at least
    # 20 deg off the line of sight. For 0/120/240 deg the best clearance within +-45 deg
    # of -60 is |sin 30 deg| = 0.5 (at -90 or -30); the paper's beams at 0/90/180/270 are
    # already 30 deg off at -60, which is kept.
    ax = plot_platform(_three_legs())
    angles = np.radians([0.0, 120.0, 240.0])
    clearance = np.min(np.abs(np.sin(np.radians(ax.azim) - angles)))
    assert clearance == pytest.approx(0.5, abs=1e-9)
    assert plot_platform(system).azim == -60.0
    turned = Figure().add_subplot(projection="3d")
    turned.view_init(elev=10.0, azim=15.0)  # a user's own view is left alone
    assert plot_platform(_three_legs(), turned).azim == 15.0


def test_mode_views_have_no_ticks_nor_grid(modes: NodalModes) -> None:
    fig = plot_mode_shapes(modes, n_modes=1)
    fig.draw_without_rendering()
    ax = fig.axes[0]
    for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y"), (ax.zaxis, "z")):
        assert len(axis.get_ticklocs()) == 0  # shapes, not coordinates: no tick, no grid
        assert axis.get_label_text() == name


def test_a_hexapods_struts_are_drawn_as_inclined_beams() -> None:
    """The cubic hexapod's struts rise at 35.3 deg (a cube edge against the body
    diagonal's normal plane: arcsin(1/sqrt(3))), neither horizontal nor vertical."""
    from wheeliso import zhou_li_2012
    from wheeliso.fe.hexapod import Hexapod
    from wheeliso.fe.model import wheel_on_platform
    from wheeliso.fe.strut_geometry import cubic

    iso = Hexapod(cubic(edge_m=0.12, strut_length_m=0.1, centre_m=(0.0, 0.0, -0.035)),
                  2e5, strut_mass_kg=0.005, struts="rods")
    system = wheel_on_platform(iso, zhou_li_2012().wheel, h_AO=0.07)
    ax = plot_platform(system)
    labels = {c.get_label() for c in _collections(ax, "beam")}
    assert labels == {BEAM_STYLE["inclined"][1]}
