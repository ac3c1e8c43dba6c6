"""General platforms (issue 10, section 2): the template layouts as presets, physics of
any fold geometry (rotation invariance, closed-form straight legs, isotropy), and the
geometry errors."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from wheeliso.errors import InputError
from wheeliso.fe.fold import Beam, Fold, GeneralPlatform, Segment
from wheeliso.fe.fold_presets import general_from_template, template_fold
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.material import STEEL
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.section import RectangularSection
from wheeliso.fe.stiffness import effective_stiffness

GOLDEN = Path(__file__).with_name("data") / "layout_golden.json"
PAPER_LENGTHS = {"lh1": 0.020, "lv1": 0.050, "lh2": 0.030, "lv2": 0.050, "lh3": 0.020,
                 "lh4": 0.025}


def _frequencies(platform: object, wheel: object, n: int = 20) -> np.ndarray:
    """First ``n`` undamped frequencies [Hz] by a dense ``eigh`` of the assembled K, M."""
    sys = wheel_on_platform(platform, wheel, h_AF=0.02, h_AO=0.055)  # type: ignore[arg-type]
    w2 = sla.eigh(sys.K.toarray(), sys.M.toarray(), eigvals_only=True,
                  subset_by_index=(0, n - 1))
    return np.sqrt(w2) / (2 * np.pi)


def _low_frequencies(platform: object, wheel: object, n: int = 20) -> np.ndarray:
    """The same from ``M phi = mu K phi`` (largest mu = lowest omega^2 = 1/mu): full
    relative accuracy of the low modes, which ``K phi = omega^2 M phi`` loses to the
    element modes' round-off (about 5e-7 on this mesh)."""
    sys = wheel_on_platform(platform, wheel, h_AF=0.02, h_AO=0.055)  # type: ignore[arg-type]
    m = sys.n_dofs
    mu = sla.eigh(sys.M.toarray(), sys.K.toarray(), eigvals_only=True,
                  subset_by_index=(m - n, m - 1))
    return np.sort(np.sqrt(1.0 / mu) / (2 * np.pi))


def _even(fold: Fold, n: int, *, offset_deg: float = 0.0, hub: float = 0.025,
          **kw: object) -> GeneralPlatform:
    beams = tuple(Beam(math.radians(offset_deg + 360.0 * k / n), fold) for k in range(n))
    return GeneralPlatform(beams, hub, elements_per_segment=2, **kw)  # type: ignore[arg-type]


PAPER_FOLD = template_fold("paper", PAPER_LENGTHS)


# ---------------------------------------------------------------- old layouts = presets
def _template_mesh_before(p: FoldedBeamPlatform, master_height: float = 0.0):
    """The template's own mesh builder as it stood before the general geometry
    (``FoldedBeamPlatform.mesh`` and ``_segment_reference`` at commit 465ebe4), kept
    here as the oracle of "today's code path"."""
    from wheeliso.fe.beam import ElementProperties
    from wheeliso.fe.folded_beam import LAYOUTS
    from wheeliso.fe.mesh import FrameMesh

    ne, nb = p.elements_per_segment, p.n_beams
    n_st = 5 * ne + 1
    corners = p.corner_points()
    nodes = np.zeros((1 + n_st * nb, 3))
    nodes[0, 2] = float(master_height)
    elems, refs, beam_tag, seg_tag = [], [], [], []
    ez = np.array([0.0, 0.0, 1.0])
    assert len(LAYOUTS[p.layout].path) == 5
    for k, th in enumerate(p.beam_angles()):
        er = np.array([np.cos(th), np.sin(th), 0.0])
        et = np.array([-np.sin(th), np.cos(th), 0.0])
        for s in range(5):
            a, b = corners[k, s], corners[k, s + 1]
            axis = (b - a) / np.linalg.norm(b - a)
            vertical = abs(axis[2]) > 0.5
            if p.width_rule == "flat":
                ref = et if vertical else np.cross(ez, axis)
            else:
                ref = er if vertical else ez
            for j in range(ne):
                st = s * ne + j
                nodes[1 + st * nb + k] = a + (b - a) * j / ne
                elems.append((1 + st * nb + k, 1 + (st + 1) * nb + k))
                refs.append(ref)
                beam_tag.append(k)
                seg_tag.append(s + 1)
        nodes[1 + (n_st - 1) * nb + k] = corners[k, 5]
    props = ElementProperties.uniform(p.section, p.material, len(elems),
                                      shear_coefficient=5.0 / 6.0 if p.shear_deformation
                                      else None)
    return FrameMesh(nodes=nodes, elements=np.array(elems, dtype=np.int64),
                     reference=np.array(refs), props=props, rigid={0: tuple(range(1, nb + 1))},
                     clamped=tuple(1 + (n_st - 1) * nb + k for k in range(nb)),
                     tags={"beam": np.array(beam_tag), "segment": np.array(seg_tag)})


CASES = json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("name", list(CASES))
def test_template_layouts_mesh_exactly_as_before(name: str) -> None:
    """Today's code path: the template's mesh (now built through its general
    description) equals the old builder's node for node, bit for bit (nodes, connectivity,
    reference vectors, rigidities, constraints, tags), so every number equals exactly."""
    template = FoldedBeamPlatform(**CASES[name]["kwargs"])
    old, new = _template_mesh_before(template, 0.02), template.mesh(master_height=0.02)
    for a, b in ((old.nodes, new.nodes), (old.elements, new.elements),
                 (old.reference, new.reference), *((getattr(old.props, k), getattr(new.props, k))
                 for k in ("EA", "EIy", "EIz", "GJ", "rhoA", "rhoIp"))):
        assert np.array_equal(a, b)
    assert (old.rigid, old.clamped, old.node_ids) == (new.rigid, new.clamped, new.node_ids)
    for k in ("beam", "segment"):
        assert np.array_equal(old.tags[k], new.tags[k])
    K_old = effective_stiffness(_template_mesh_before(template)).K_A  # master at A
    assert np.array_equal(K_old, effective_stiffness(template).K_A)


EPS = float(np.finfo(float).eps)


def _round_off(platform: object, wheel: object, n: int = 20) -> tuple[np.ndarray, float]:
    """How far round-off alone may move the golden numbers: (per frequency, relative; for
    K_A, Ks and h_AS, relative to the largest entry).

    Frequencies: the first-order sensitivity of an eigenvalue of the symmetric-definite
    pencil (K, M) to perturbations of relative size eps in K and M: from the Rayleigh
    quotient omega^2 = phi'K phi / phi'M phi of a unit eigenvector phi,
    ``d(omega^2)/omega^2 <= eps (||K|| / phi'K phi + ||M|| / phi'M phi)`` (Golub and Van
    Loan, "Matrix Computations", 4th ed., section 8.7), and f ~ omega: half of it.
    Summing the same element entries in another order is such a perturbation, and so is
    LAPACK's backward error. Here 4e-10 to 9e-8 per mode; the differences seen are 1e-12
    to 1.2e-11 (3.3e-8 Hz at 2817 Hz when the import order of the modules changed).

    Stiffness: K_A, Ks and h_AS come from a static condensation, a solve with the
    platform's stiffness, whose relative round-off is bounded by eps times its condition
    number (3e8 to 9e8 here; seen: 7e-12)."""
    sys = wheel_on_platform(platform, wheel, h_AF=0.02, h_AO=0.055)  # type: ignore[arg-type]
    K, M = sys.K.toarray(), sys.M.toarray()
    m = sys.n_dofs
    _, phi = sla.eigh(M, K, subset_by_index=(m - n, m - 1))  # largest mu = lowest omega
    phi = phi[:, ::-1] / np.linalg.norm(phi[:, ::-1], axis=0)
    sensitivity = (np.linalg.norm(K, 2) / np.einsum("ij,ik,kj->j", phi, K, phi)
                   + np.linalg.norm(M, 2) / np.einsum("ij,ik,kj->j", phi, M, phi))
    return 0.5 * EPS * sensitivity, EPS * float(np.linalg.cond(K))


@pytest.mark.parametrize("name", list(CASES))
def test_template_layouts_give_the_golden_numbers(name: str, wheel) -> None:
    """Source: tests/fe/data/layout_golden.json, written by make_layout_golden.py at
    465ebe4 (main before the general geometry). Template and general description both
    reproduce frequencies, K_A, Ks and h_AS to the round-off the solvers allow
    (:func:`_round_off`), not to one machine's digits: main's assembly has since summed the
    element entries in another order (fe/assembly.py, the cached pattern), which alone
    moves K_A by up to 7e-12 and the frequencies by 3e-12 relative, and the import order
    of the modules moved a frequency by 1.2e-11; the mesh itself is unchanged (test above,
    bit for bit)."""
    case = CASES[name]
    template = FoldedBeamPlatform(**case["kwargs"])
    per_mode, stiffness = _round_off(template, wheel)
    for plat in (template, general_from_template(template)):
        f = _low_frequencies(plat, wheel)
        want = np.asarray(case["undamped_hz"])
        assert np.all(np.abs(f - want) <= per_mode * want), np.abs(f / want - 1) / per_mode
        eff = effective_stiffness(plat)
        for got, want in ((eff.K_A, case["K_A"]), (eff.Ks, case["Ks"]),
                          (eff.h_AS, case["h_AS"])):
            want = np.asarray(want)
            assert np.max(np.abs(got - want)) <= stiffness * np.max(np.abs(want))


def test_the_round_off_bound_is_far_below_a_modelling_change(wheel) -> None:
    """The bound is loose enough for round-off, tight enough to catch the model: E and G
    1e-6 higher scale K by 1 + 1e-6, so every frequency by sqrt(1 + 1e-6) = 1 + 5e-7
    (M unchanged), outside the bound of every mode."""
    template = FoldedBeamPlatform(**CASES["paper"]["kwargs"])
    per_mode, stiffness = _round_off(template, wheel)
    assert per_mode.max() < 1e-7 and stiffness < 1e-6
    m = template.material
    stiffer = dataclasses.replace(template, material=dataclasses.replace(
        m, E=m.E * (1 + 1e-6), G=m.G * (1 + 1e-6)))
    moved = np.abs(_low_frequencies(stiffer, wheel) / CASES["paper"]["undamped_hz"] - 1)
    np.testing.assert_allclose(moved, np.sqrt(1 + 1e-6) - 1, rtol=1e-3)
    assert np.all(moved > per_mode)


def test_preset_is_a_general_platform_with_the_paper_fold() -> None:
    """The template's description: beams every 90 deg, hub = lh4, the five segments."""
    g = FoldedBeamPlatform().general
    assert isinstance(g, GeneralPlatform) and g.hub_radius == 0.025
    np.testing.assert_allclose(g.beam_angles(), np.pi / 2 * np.arange(4), rtol=0, atol=0)
    assert [(s.direction, s.length) for s in g.beams[0].fold.segments] == [
        ("out", 0.020), ("down", 0.050), ("out", 0.030), ("up", 0.050), ("out", 0.020)]
    assert g.vertical_segments() == (2, 4)


# ---------------------------------------------------------------- physics
def _rotation6(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.kron(np.eye(2), R)


UNEVEN = (0.0, 100.0, 200.0, 290.0)


def _uneven(offset_deg: float = 0.0) -> GeneralPlatform:
    beams = tuple(Beam(math.radians(a + offset_deg), PAPER_FOLD) for a in UNEVEN)
    return GeneralPlatform(beams, 0.025, elements_per_segment=2)


def test_rotating_the_whole_geometry_rotates_K_A_and_keeps_the_frequencies(wheel) -> None:
    """Rotating every beam by theta about z is a rigid rotation of the structure: the
    frequencies are unchanged and K_A' = Q K_A Q^T, Q = diag(R_z, R_z) (translations and
    rotations are both vectors)."""
    theta = math.radians(37.0)
    a, b = _uneven(), _uneven(37.0)
    np.testing.assert_allclose(_low_frequencies(b, wheel), _low_frequencies(a, wheel),
                               rtol=1e-9)
    Q = _rotation6(theta)
    Ka, Kb = effective_stiffness(a).K_A, effective_stiffness(b).K_A
    scale = np.sqrt(np.outer(np.diag(Ka), np.diag(Ka)))
    assert np.max(np.abs(Kb - Q @ Ka @ Q.T) / scale) < 1e-9
    assert abs(Ka[0, 1]) > 1e-3 * Ka[0, 0]  # not trivially invariant: coupled


@pytest.mark.parametrize("n", [3, 5])
def test_evenly_spaced_beams_give_isotropic_lateral_stiffness(n: int) -> None:
    """n >= 3 beams every 360/n deg: sum cos^2 = sum sin^2 = n/2 and sum sin cos = 0, so
    any fold gives Kxx = Kyy and Kxy = 0 (also with an offset of the first beam)."""
    K = effective_stiffness(_even(PAPER_FOLD, n, offset_deg=11.0)).K_A
    assert abs(K[0, 0] - K[1, 1]) < 1e-10 * K[0, 0]
    assert abs(K[0, 1]) < 1e-10 * K[0, 0]
    assert abs(K[3, 4]) < 1e-10 * K[3, 3]


def test_uneven_layout_couples_x_and_y() -> None:
    """0, 100, 200, 290 deg: sum sin cos != 0, so K_A[x, y] != 0 and kx != ky."""
    K = effective_stiffness(_uneven()).K_A
    assert abs(K[0, 1]) > 5e-3 * K[0, 0]
    assert abs(K[0, 0] - K[1, 1]) > 2e-3 * K[0, 0]


LEG_L, HUB = 0.040, 0.030
SEC = RectangularSection(0.010, 0.0015)


def _legs(n: int) -> GeneralPlatform:
    return _even(Fold((Segment("down", LEG_L),), "leg"), n, hub=HUB)


def test_single_vertical_leg_is_a_cantilever() -> None:
    """One straight leg under the hub, clamped at its foot: a cantilever loaded at its
    tip through the rigid hub. Fx at A acts at the root (offset along x): compliance
    L^3/(3 E I_r), I_r = b t^3/12 (thickness radial). Fy at A adds the torque R Fy:
    L^3/(3 E I_t) + R^2 L/(G J), I_t = t b^3/12. Fz adds the moment R Fz about y, which
    tilts the root: L/(E A) + R^2 L/(E I_r). Euler-Bernoulli, Hermite elements are exact
    in statics."""
    B = np.linalg.inv(effective_stiffness(_legs(1)).K_A)
    E, G = STEEL.E, STEEL.G
    assert B[0, 0] == pytest.approx(LEG_L**3 / (3 * E * SEC.Iy), rel=1e-9)
    assert B[1, 1] == pytest.approx(
        LEG_L**3 / (3 * E * SEC.Iz) + HUB**2 * LEG_L / (G * SEC.J), rel=1e-9)
    assert B[2, 2] == pytest.approx(LEG_L / (E * SEC.area) + HUB**2 * LEG_L / (E * SEC.Iy),
                                    rel=1e-9)


def test_vertical_legs_under_a_hub_are_guided_beams() -> None:
    """K_A holds the hub's rotations at zero, so every leg is a guided beam:
    Kxx = Kyy = sum 12 E (I_r cos^2 + I_t sin^2) / L^3 = 6 n E (I_r + I_t) / L^3,
    Kzz = n E A / L, Kgg = n (12 E I_t R^2 / L^3 + G J / L)."""
    n = 3
    K = effective_stiffness(_legs(n)).K_A
    E, G = STEEL.E, STEEL.G
    kxx = 6 * n * E * (SEC.Iy + SEC.Iz) / LEG_L**3
    assert K[0, 0] == pytest.approx(kxx, rel=1e-9)
    assert K[1, 1] == pytest.approx(kxx, rel=1e-9)
    assert K[2, 2] == pytest.approx(n * E * SEC.area / LEG_L, rel=1e-9)
    assert K[5, 5] == pytest.approx(n * (12 * E * SEC.Iz * HUB**2 / LEG_L**3
                                         + G * SEC.J / LEG_L), rel=1e-9)


def test_root_height_and_segment_section_enter_the_mesh() -> None:
    """A raised root sits at its height; a segment's own section and material are its
    elements' rigidities (E A of that section), the others keep the platform's."""
    thin = RectangularSection(0.010, 0.001)
    fold = Fold((Segment("out", 0.02), Segment("down", 0.04, thin), Segment("out", 0.02)))
    beams = (Beam(0.0, PAPER_FOLD), Beam(2.1, fold, root_height=0.005), Beam(4.2, PAPER_FOLD))
    g = GeneralPlatform(beams, 0.025, elements_per_segment=2)
    mesh = g.mesh()
    assert mesh.nodes[mesh.rigid[0][1], 2] == 0.005
    sel = (mesh.tags["beam"] == 1) & (mesh.tags["segment"] == 2)
    np.testing.assert_allclose(mesh.props.EA[sel], STEEL.E * thin.area, rtol=1e-15)
    np.testing.assert_allclose(mesh.props.EA[~sel], STEEL.E * SEC.area, rtol=1e-15)
    assert g.segment_counts() == (5, 3, 5) and g.vertical_segments() == (2,)


def test_inclined_and_tangential_directions() -> None:
    """A (radial, vertical) vector is normalised in the fold plane; tangential is
    e_z x e_r (counter-clockwise)."""
    fold = Fold((Segment((1.0, -1.0), 0.02 * math.sqrt(2)), Segment("tangential", 0.01)))
    g = GeneralPlatform((Beam(math.pi / 2, fold), Beam(math.pi, fold), Beam(0.0, fold)),
                        0.025)
    np.testing.assert_allclose(g.beam_points(0), [[0, 0.025, 0], [0, 0.045, -0.02],
                                                  [-0.01, 0.045, -0.02]], atol=1e-15)


# ---------------------------------------------------------------- geometry errors
def _fold(*segs: tuple[object, float]) -> Fold:
    return Fold(tuple(Segment(d, L) for d, L in segs))  # type: ignore[arg-type]


@pytest.mark.parametrize("beams, hub, message", [
    ((Beam(0.0, _fold(("out", 0.02), ("down", 0.0))),), 0.02,
     r"segment 2 of beam 0 \(at 0 deg\) has length 0 m; every segment length must be > 0"),
    ((Beam(0.0, _fold(("out", -0.01))),), 0.02, r"segment 1 of beam 0 .* length -0.01 m"),
    ((Beam(0.0, PAPER_FOLD), Beam(2 * math.pi, PAPER_FOLD)), 0.025,
     r"beam 1 \(at 360 deg\) and beam 0 \(at 0 deg\) are at the same angle"),
    ((Beam(0.0, _fold(("out", 0.01), ("down", 0.02), ("in", 0.02))),), 0.025,
     r"the clamp of beam 0 \(at 0 deg\) is 15 mm from the axis, inside the hub"),
    ((Beam(0.0, _fold(("out", 0.03), ("in", 0.01))),), 0.025,
     r"segment 2 of beam 0 \(at 0 deg\) folds straight back onto segment 1"),
    ((Beam(0.0, PAPER_FOLD), Beam(math.radians(5.0), PAPER_FOLD)), 0.025,
     r"segment 1 of beam 0 \(at 0 deg\) and segment 1 of beam 1 \(at 5 deg\) come within"),
    ((Beam(0.0, _fold(("down", 0.02), ("out", 0.02), ("up", 0.02), ("in", 0.02),
                      ("down", 0.01))),), 0.025,
     r"segment 1 of beam 0 \(at 0 deg\) and segment 4 of beam 0 .* the strips intersect"),
])
def test_bad_geometry_names_beam_and_segment(beams, hub, message) -> None:
    with pytest.raises(InputError, match=message) as info:
        GeneralPlatform(beams, hub)
    assert "\n" not in str(info.value)
