"""Typed FE data on the FE system (``system.fe``): mesh, node sets, expansion.

Sources: Zhou & Li (2012) Fig. 3 and Table 1 (one element per segment: node 1 the wheel
CoM ``h_AF = 0.02`` m above A, plate nodes 2-5 at the plate radius ``lh4 = 0.025`` m in
the plane of A, base nodes 22-25 clamped); the constraint transformation ``u = T q`` of
``wheeliso.fe.assembly`` (a clamped node has no coordinate: its six rows of ``T`` are
zero; a plate node follows the master rigidly, ``u_s = u_m + theta_m x r``); the modal
projection ``q = Phi p`` (so ``u = T Phi p``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wheeliso.control.laws.closed_loop import closed_loop
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.modes import nodal_mode_shapes
from wheeliso.models.fe_data import FEData, MeshData
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.models.outputs import OUTPUT_NAMES
from wheeliso.models.system import SecondOrderSystem

PAPER_MESH = FoldedBeamPlatform(elements_per_segment=1)  # Fig. 3 numbering: 25 nodes
H_AF, H_AO = 0.02, 0.055  # Table 1


@pytest.fixture
def fe_sys(wheel):  # type: ignore[no-untyped-def]
    return wheel_on_platform(PAPER_MESH, wheel, h_AF=H_AF, h_AO=H_AO)


def test_node_sets_are_the_papers_numbering(fe_sys) -> None:  # type: ignore[no-untyped-def]
    m = fe_sys.fe.mesh
    assert m.n_nodes == 25 and m.elements.shape == (20, 2)
    assert m.node_ids[m.wheel_node] == 1
    assert [m.node_ids[i] for i in m.plate_nodes] == [2, 3, 4, 5]
    assert [m.node_ids[i] for i in m.clamp_nodes] == [22, 23, 24, 25]
    assert fe_sys.fe.h_AF == H_AF and fe_sys.fe.h_AO == H_AO
    assert fe_sys.fe.platform is PAPER_MESH and fe_sys.fe.include_beam_mass


def test_clamp_nodes_are_exactly_the_nodes_without_dofs(fe_sys) -> None:  # type: ignore[no-untyped-def]
    rows = np.abs(fe_sys.fe.expansion.toarray()).reshape(fe_sys.fe.mesh.n_nodes, 6, -1)
    removed = tuple(int(i) for i in np.flatnonzero(np.all(rows == 0.0, axis=(1, 2))))
    assert removed == fe_sys.fe.mesh.clamp_nodes


def test_plate_nodes_at_plate_radius_and_rigid_with_the_wheel(fe_sys) -> None:  # type: ignore[no-untyped-def]
    m = fe_sys.fe.mesh
    plate = m.nodes[list(m.plate_nodes)]
    np.testing.assert_allclose(np.hypot(plate[:, 0], plate[:, 1]), 0.025, rtol=1e-12)
    np.testing.assert_allclose(plate[:, 2], 0.0, atol=1e-15)  # the plane of A
    np.testing.assert_allclose(m.nodes[m.wheel_node], [0.0, 0.0, H_AF], atol=1e-15)
    assert m.wheel_node not in m.elements  # the master is in no beam element
    U = fe_sys.fe.nodal_basis()  # (n, nn, 6)
    um, tm = U[:, m.wheel_node, :3], U[:, m.wheel_node, 3:]
    for s in m.plate_nodes:
        r = m.nodes[s] - m.nodes[m.wheel_node]
        np.testing.assert_allclose(U[:, s, :3], um + np.cross(tm, r), atol=1e-15)
        np.testing.assert_allclose(U[:, s, 3:], tm, atol=1e-15)


def test_derived_systems_carry_the_data(fe_sys) -> None:  # type: ignore[no-untyped-def]
    red = modal_reduction(fe_sys, 8)
    assert red.fe is not None and red.basis is not None
    assert red.fe.mesh is fe_sys.fe.mesh
    np.testing.assert_allclose(red.fe.expansion, fe_sys.fe.expansion @ red.basis.vectors,
                               rtol=1e-13, atol=1e-16)
    assert red.basis.parent_dofs == fe_sys.dofs
    # the basis frequencies are those of the projected K = diag(omega^2), M = I
    np.testing.assert_allclose(red.basis.frequencies_hz,
                               np.sqrt(np.diag(red.K)) / (2 * np.pi), rtol=1e-10)
    assert fe_sys.basis is None
    # the outputs at O stay the table's, in order, through every derived model
    pp = piezo_platform(wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2),
                                          _StandIn()))
    loop = closed_loop(pp.system, pp.loops, 10.0)
    for s in (fe_sys, red, pp.system, loop):
        assert s.outputs[:6] == OUTPUT_NAMES
    assert loop.fe is pp.system.fe


class _StandIn:
    # Zhou & Li (2012) Table 1 wheel (see tests/fe/conftest.py)
    mass = 6.0
    inertia = (0.035, 0.035, 0.060)
    spin_inertia = 0.040


def test_massless_beams_condense_the_expansion(wheel) -> None:  # type: ignore[no-untyped-def]
    sys_ = wheel_on_platform(PAPER_MESH, wheel, include_beam_mass=False)
    assert not sys_.fe.include_beam_mass and sys_.fe.expansion.shape == (6 * 25, 6)
    # the wheel node's own dofs are the six coordinates (identity rows)
    w = sys_.fe.mesh.wheel_node
    np.testing.assert_allclose(sys_.fe.expansion[6 * w:6 * w + 6], np.eye(6), atol=1e-15)


def test_frozen_and_replace_keeps_the_data(fe_sys) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(dataclasses.FrozenInstanceError):
        fe_sys.fe = None
    damped = fe_sys.with_damping(fe_sys.C * 0.0)
    assert damped.fe is fe_sys.fe
    with pytest.raises(InputError, match="fe.expansion acts on"):
        dataclasses.replace(fe_sys, fe=fe_sys.fe.projected(np.eye(fe_sys.n_dofs)[:, :3]))


def test_bad_fe_data_is_refused(fe_sys) -> None:  # type: ignore[no-untyped-def]
    m = fe_sys.fe.mesh
    with pytest.raises(InputError, match="expansion must have shape"):
        FEData(mesh=m, expansion=np.zeros((7, 3)), h_AF=0.02, h_AO=0.055,
               platform=PAPER_MESH)
    with pytest.raises(InputError, match="must not overlap"):
        MeshData(nodes=m.nodes, elements=m.elements, node_ids=m.node_ids, wheel_node=0,
                 plate_nodes=(1, 2), clamp_nodes=(2, 3))
    with pytest.raises(InputError, match=r"clamp_nodes must be distinct node indices"):
        MeshData(nodes=m.nodes, elements=m.elements, node_ids=m.node_ids, wheel_node=0,
                 plate_nodes=(1,), clamp_nodes=(99,))
    with pytest.raises(InputError, match="has no fe data"):
        nodal_mode_shapes(SecondOrderSystem.build(M=np.eye(2), K=np.eye(2), dofs=["a", "b"]))
