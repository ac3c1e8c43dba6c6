"""Piezo patches: layers on part of a segment (issue 13, section 3).

Sources: (a), (b) the whole-segment layers of ``piezo_platform(pairs=)`` (tested against
Zhou & Li 2012 in tests/control/test_platform.py): a patch is the same layers on fewer
elements, so a whole-segment patch and two halves wired together must give the same
matrices (to round-off). (c) Crawley & de Luis, AIAA J. 25(10) 1987, and Preumont,
"Vibration Control of Active Structures" (3rd ed., 2011) ch. 4: a uniform piezo patch
with voltage V loads the beam with equal and opposite moments M = e31 b z_a V at its ends
(e31 = d31 cp, z_a the actuator's mid-plane arm from the neutral axis; wheeliso's element
carries this bending part, not the axial force). On a cantilever (clamp at x = 0, length
L) the bending moment is then -M on the patch [a, b] and zero elsewhere (the pair is self
equilibrated: no reaction at the clamp), so the curvature is -M / EI on [a, b] and zero
outside, the slope is 0 before a, grows linearly over the patch and is -M (b - a) / EI
after it, and the tip deflection is
    w(L) = int_0^L w''(x) (L - x) dx = -(M / EI) (b - a) (L - (a + b) / 2).
(For a = 0 at the clamp and b = L this is the familiar -M L^2 / (2 EI).) EI is the
laminate's, E_h b t^3 / 12 + 2 c_p b ((t/2 + t_p)^3 - (t/2)^3) / 3 for the symmetric
section. Hermite beam elements with nodal loads are exact at the nodes.
(d) The modal strain energy in a patch's elements, from the bare platform's FE mode
shapes (fe.modes, fe.assembly element matrices, no piezo code).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from wheeliso import zhou_li_2012
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.limits.candidates import (
    default_placements,
    patch_placements,
    placement_candidates,
)
from wheeliso.control.limits.placement import rank_placements
from wheeliso.control.piezo.layers import _layer_increments, piezo_platform
from wheeliso.control.piezo.materials import ZHOU_LI_2012
from wheeliso.control.piezo.patches import Patch, electrode_terms, patch_elements, split_segment
from wheeliso.control.piezo.section import intelligent_section
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.disturbance import Imbalance
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.assembly import assemble, constrain, element_matrices
from wheeliso.fe.beam import ElementProperties, rotation_matrices
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.modes import nodal_mode_shapes
from wheeliso.units import rpm

TB, W, E_STEEL, TP = 0.0015, 0.010, 2.1e11, 0.00025  # Zhou & Li 2012 Table 1


@pytest.fixture(scope="module")
def fe4():
    return wheel_on_platform(FoldedBeamPlatform(elements_per_segment=4), zhou_li_2012().wheel)


def _dense(a):
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def test_a_whole_segment_patch_equals_the_whole_segment_layer(fe4):
    ref = piezo_platform(fe4, pairs=[(0, 2), (1, 4)])
    got = piezo_platform(fe4, patches=[Patch(0, 2, 0.0, 1.0), Patch(1, 4)])
    for x, y in ((got.system.K, ref.system.K), (got.system.M, ref.system.M)):
        np.testing.assert_array_equal(_dense(x), _dense(y))
    np.testing.assert_array_equal(got.loops.B_a, ref.loops.B_a)
    np.testing.assert_array_equal(got.loops.S_v, ref.loops.S_v)
    assert got.loops.names == ref.loops.names == ("b0_s2", "b1_s4")


def test_two_halves_give_the_whole_segment_and_the_sum_of_their_columns(fe4):
    whole = piezo_platform(fe4, pairs=[(0, 2)], electrodes="short")
    halves = split_segment(0, 2, 2)
    one = piezo_platform(fe4, patches=[halves], electrodes="short")  # wired together
    two = piezo_platform(fe4, patches=list(halves), electrodes="short")  # two electrodes
    scale = abs(_dense(whole.system.K)).max()
    for pp in (one, two):
        np.testing.assert_allclose(_dense(pp.system.K), _dense(whole.system.K),
                                   atol=1e-13 * scale)
        np.testing.assert_allclose(_dense(pp.system.M), _dense(whole.system.M),
                                   atol=1e-13 * abs(_dense(whole.system.M)).max())
    b = abs(whole.loops.B_a).max()
    np.testing.assert_allclose(one.loops.B_a, whole.loops.B_a, atol=1e-13 * b)
    np.testing.assert_allclose(two.loops.B_a.sum(axis=1), whole.loops.B_a[:, 0], atol=1e-13 * b)
    # each half alone is a real part of it: neither column is zero, they differ
    assert np.linalg.norm(two.loops.B_a[:, 0]) > 0.1 * np.linalg.norm(two.loops.B_a[:, 1])
    assert not np.allclose(two.loops.B_a[:, 0], two.loops.B_a[:, 1])
    assert two.loops.names == ("b0_s2[0-0.5]", "b0_s2[0.5-1]")
    # open electrodes: wired together is the whole segment again; two electrodes are
    # condensed separately (k1 k1^T/kff1 + k2 k2^T/kff2 differs from the whole's term)
    wo = piezo_platform(fe4, pairs=[(0, 2)])
    oo = piezo_platform(fe4, patches=[halves])
    np.testing.assert_allclose(_dense(oo.system.K), _dense(wo.system.K), atol=1e-13 * scale)


def _cantilever(n: int, L: float):
    x = np.linspace(0.0, L, n + 1)
    nodes = np.column_stack([x, 0 * x, 0 * x])
    one = np.ones(n)
    A, Iy, J = W * TB, W * TB**3 / 12, W * TB**3 / 3
    props = ElementProperties(EA=E_STEEL * A * one, EIy=E_STEEL * Iy * one,
                              EIz=E_STEEL * TB * W**3 / 12 * one, GJ=8e10 * J * one,
                              rhoA=7850 * A * one, rhoIp=7850 * (Iy + TB * W**3 / 12) * one)
    return FrameMesh(nodes=nodes, elements=np.column_stack([np.arange(n), np.arange(1, n + 1)]),
                     reference=np.tile([0.0, 1.0, 0.0], (n, 1)), props=props, clamped=(0,),
                     tags={"beam": np.zeros(n, dtype=np.int64),
                           "segment": np.ones(n, dtype=np.int64)})


def _cantilever_section():
    """The paper's intelligent section (steel strip, a piezo layer on each face) of the
    cantilever, as the closed form's ``M`` and ``EI`` below assume."""
    return intelligent_section(width=W, host_thickness=TB, host_modulus=E_STEEL,
                               host_density=7850.0, host_shear_modulus=8e10,
                               sensor_thickness=TP,
                               actuator_thickness=TP, material=ZHOU_LI_2012)


@pytest.mark.parametrize(("a", "b"), [(0.0, 0.25), (0.75, 1.0), (0.375, 0.625)])
def test_a_patch_on_a_cantilever_bends_it_as_a_pair_of_end_moments(a, b):
    n, L = 8, 0.05
    mesh = _cantilever(n, L)
    sec = _cantilever_section()
    c = constrain(mesh)
    elems = patch_elements(mesh, Patch(0, 1, a, b))
    assert elems.tolist() == list(range(round(a * n), round(b * n)))
    t = electrode_terms(mesh, sp.csr_array(c.T), elems, sec, _layer_increments(sec))
    K, _ = assemble(mesh)
    dK = np.zeros_like(K.toarray())
    for rows, k in zip(t.rows, t.dk, strict=True):
        dK[np.ix_(rows, rows)] += k
    Kq = c.T.T @ (K.toarray() + dK) @ c.T
    u = (c.T @ np.linalg.solve(Kq, t.k_a)).reshape(n + 1, 6)  # response to 1 V
    # closed forms (module docstring)
    M = ZHOU_LI_2012.d31 * ZHOU_LI_2012.cp * W * (TB + TP) / 2
    EI = E_STEEL * W * TB**3 / 12 + 2 * ZHOU_LI_2012.cp * W * ((TB / 2 + TP) ** 3
                                                              - (TB / 2) ** 3) / 3
    w_tip = (M / EI) * (b - a) * L * (L - (a + b) * L / 2)
    assert abs(u[-1, 2]) == pytest.approx(abs(w_tip), rel=1e-9)
    slope = -u[:, 4]  # dw/dx = -ry for w = uz along +x
    kappa = np.sign(u[-1, 2]) * abs(M) / EI  # its sign follows the poling convention
    x = np.linspace(0.0, L, n + 1)
    want = kappa * np.clip(x - a * L, 0.0, (b - a) * L)  # linear on the patch only
    np.testing.assert_allclose(slope, want, atol=1e-9 * abs(kappa) * L)
    # only the bending moments: no axial or other deflection
    assert np.abs(u[:, [0, 1, 3, 5]]).max() <= 1e-9 * abs(u[-1, 2])


def test_a_patch_near_the_clamp_bends_the_tip_more():
    # same length, lever arms L - L/8 vs L - 7L/8: a ratio of 7 (closed form above)
    n, L = 8, 0.05
    mesh = _cantilever(n, L)
    sec = _cantilever_section()
    c = constrain(mesh)
    K = c.T.T @ assemble(mesh)[0].toarray() @ c.T
    tips = []
    for a, b in ((0.0, 0.25), (0.75, 1.0)):
        t = electrode_terms(mesh, sp.csr_array(c.T), patch_elements(mesh, Patch(0, 1, a, b)),
                            sec, {k: 0.0 for k in _layer_increments(sec)})  # no layer stiffness
        tips.append(abs((c.T @ np.linalg.solve(K, t.k_a))[6 * n + 2]))
    assert tips[0] / tips[1] == pytest.approx(7.0, rel=1e-9)


def test_patch_ends_must_fall_on_nodes(fe4):
    with pytest.raises(InputError, match=r"patch end 0\.3 .*nearest allowed ends 0\.25 and 0\.5"):
        piezo_platform(fe4, patches=[Patch(0, 2, 0.3, 1.0)])
    with pytest.raises(InputError, match="0 <= start < end <= 1"):
        Patch(0, 2, 0.5, 0.5)
    with pytest.raises(InputError, match="overlaps"):
        piezo_platform(fe4, patches=[Patch(0, 2, 0.0, 0.5), Patch(0, 2, 0.25, 0.75)])
    with pytest.raises(InputError, match="touches the clamped base"):
        piezo_platform(fe4, patches=[Patch(0, 5, 0.5, 1.0)])
    piezo_platform(fe4, patches=[Patch(0, 5, 0.0, 0.5)])  # clear of the clamp: fine


def test_candidates_without_patches_are_the_defaults_and_patch_counts_are_checked():
    assert placement_candidates(4, 4, ActiveControlSettings()) == default_placements(4)
    two = placement_candidates(4, 4, ActiveControlSettings(placement_patches=2))
    assert len(two) == 9 + 2 * 3 and two[:9] == default_placements(4)
    assert two[9].name == "segments 2+4 [0-0.5], all beams" and len(two[9].patches) == 8
    with pytest.raises(InputError, match=r"placement_patches_per_segment = 3.*"
                                         r"elements_per_segment = 4; allowed: 1, 2, 4"):
        placement_candidates(4, 4, ActiveControlSettings(placement_patches=3))
    with pytest.raises(InputError, match="placement_patches"):
        ActiveControlSettings(placement_patches=17)


def _strain_share(fe, plat, segs, half):
    """Share of each of the first six modes' strain energy in the plate-side (0) or far
    (1) half of segments ``segs`` of every beam: 1/2 u_e^T k_e u_e summed over elements."""
    modes = nodal_mode_shapes(fe, n_modes=6)
    mesh = plat.mesh(master_height=fe.fe.h_AF)
    ke, _ = element_matrices(mesh)
    u = modes.shapes.real[:, mesh.elements].reshape(6, mesh.n_elements, 12)
    e = 0.5 * np.einsum("mei,eij,mej->me", u, ke, u)
    n = plat.elements_per_segment
    pos = np.arange(mesh.n_elements) % n  # element index within its segment
    sel = np.isin(np.asarray(mesh.tags["segment"]), segs) & ((pos >= n // 2) == bool(half))
    return e[:, sel].sum(axis=1) / e.sum(axis=1)


def _net_rotation(fe, plat, mode, segment):
    """Bending rotation (about the local y axis) across each element of ``segment`` of
    beam 0 in ``mode``: the actuation of a patch is its sum (the moment pair)."""
    modes = nodal_mode_shapes(fe, n_modes=6)
    mesh = plat.mesh(master_height=fe.fe.h_AF)
    el = np.flatnonzero((np.asarray(mesh.tags["beam"]) == 0)
                        & (np.asarray(mesh.tags["segment"]) == segment))
    n1, n2 = mesh.elements[el, 0], mesh.elements[el, 1]
    _, R = rotation_matrices(mesh.nodes[n1], mesh.nodes[n2], mesh.reference[el])
    th = modes.shapes.real[mode, :, 3:]
    return np.einsum("ej,ej->e", R[:, 1, :], th[n2] - th[n1])


def test_the_ranking_of_half_patches_follows_the_modal_strain_energy():
    wheel = zhou_li_2012().wheel
    plat = FoldedBeamPlatform(elements_per_segment=2)
    fe = wheel_on_platform(plat, wheel)
    cands = patch_placements(4, (2, 4), None, 2)[:2]  # segments 2+4, plate-side / far half
    r = rank_placements(fe, wheel, ActiveControlSettings(n_modes=12), VelocityFeedback(200.0),
                        [Imbalance("combined")], rpm(681.0), candidates=cands, top=0)
    near, far = r.row(cands[0].name), r.row(cands[1].name)
    s_near, s_far = (_strain_share(fe, plat, (2, 4), h) for h in (0, 1))
    matter = [0, 1, 4, 5]  # the rocking and lateral pairs (the imbalance loads them)
    assert all("rz" not in m and "uz" not in m for m in near.modes + far.modes)
    # mode by mode the half holding more strain energy has the larger Hankel value:
    # the rocking pair strains the far halves, the lateral pair the plate-side halves
    for k, m in enumerate(matter):
        assert (near.hankel[k] > far.hankel[k]) == (s_near[m] > s_far[m]), m
    assert s_far[0] > s_near[0] and s_near[4] > s_far[4]
    # the score is the weakest mode: the far halves' weakest (lateral) mode holds the
    # least strain energy of the four, so the plate-side halves rank first
    assert min(s_near[matter]) > min(s_far[matter])
    assert r.rank(cands[0].name) == 1 and near.score > 5 * far.score
    # why the far halves are so weak on the lateral pair: its curvature changes sign
    # there, so the net rotation (the patch's actuation) nearly cancels
    d = _net_rotation(fe, plat, 4, 2)  # the lateral mode, segment 2, halves = elements
    assert abs(d[1]) < 0.3 * abs(d[0])
