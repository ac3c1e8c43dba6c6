"""Whole-platform checks: rigid-body modes, mass, symmetry, invariance, geometry errors."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from wheeliso.errors import InputError
from wheeliso.fe import LAYOUTS, FoldedBeamPlatform
from wheeliso.fe.assembly import assemble, constrain
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.stiffness import effective_stiffness

COARSE = FoldedBeamPlatform(elements_per_segment=2)


def constrained_matrices(mesh: FrameMesh) -> tuple[np.ndarray, np.ndarray]:
    K, M = assemble(mesh)
    T = constrain(mesh).T
    return (T.T @ K @ T).toarray(), (T.T @ M @ T).toarray()


def test_paper_node_numbering() -> None:
    # Zhou & Li (2012) Fig. 3: 25 nodes, node 1 the master, plate nodes 2-5, base 22-25
    m = FoldedBeamPlatform(elements_per_segment=1).mesh()
    assert m.n_nodes == 25 and m.n_elements == 20  # + 4 rigid links A-D = 24 elements
    assert m.rigid == {0: (1, 2, 3, 4)}
    assert [m.node_ids[i] for i in m.clamped] == [22, 23, 24, 25]
    # Eq. (8) read as r x F: node 22 on +x, 23 on +y, 24 on -x, 25 on -y
    base = m.nodes[list(m.clamped)]
    assert np.allclose(base[:, :2] / 0.095, [[1, 0], [0, 1], [-1, 0], [0, -1]], atol=1e-12)
    # Default layout: clamps at radius lh4 + lh1 + lh2 + lh3 = 0.095 m, level of A
    assert np.allclose(base[:, 2], 0.0)


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_free_platform_has_six_rigid_body_modes(layout: str) -> None:
    mesh = COARSE.with_layout(layout).mesh().with_constraints(clamped=())
    K, M = constrained_matrices(mesh)
    assert np.abs(K - K.T).max() <= 1e-12 * np.abs(K).max()
    assert np.abs(M - M.T).max() <= 1e-12 * np.abs(M).max()
    w2 = sla.eigh(K, M, eigvals_only=True, subset_by_index=(0, 6))
    # six zero eigenvalues, the seventh elastic. Round-off of the eigenvalues is about
    # eps * max(eig(M^-1 K)) ~ 1e-16 * 1e14 (axial modes of 8 mm elements) = 1e-2 rad^2/s^2
    w_max = sla.eigh(K, M, eigvals_only=True, subset_by_index=(K.shape[0] - 1,) * 2)[0]
    assert np.all(np.abs(w2[:6]) < 1e-14 * w_max)
    assert w2[6] > 1e3


def test_total_beam_mass() -> None:
    mesh = COARSE.mesh()
    _, M = assemble(mesh)
    M = M.toarray()
    # rigid translation along x of every node: u^T M u = total mass
    u = np.zeros(M.shape[0])
    u[0::6] = 1.0
    # 4 strips x rho b t (lh1 + lv1 + lh2 + lv2 + lh3) = 4 x 7850 x 0.01 x 0.0015 x 0.17
    expected = 4 * 7850 * 0.010 * 0.0015 * 0.170
    assert u @ M @ u == pytest.approx(expected, rel=1e-12)
    assert mesh.total_beam_mass() == pytest.approx(expected, rel=1e-12)


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * Kx + (1 - np.cos(angle)) * Kx @ Kx  # Rodrigues


@pytest.mark.parametrize(
    ("axis", "angle"), [((0.0, 0.0, 1.0), 0.3717), ((0.3, -0.5, 0.8), 1.234)]
)
def test_frequencies_invariant_under_rigid_rotation(axis: tuple[float, ...], angle: float) -> None:
    mesh = COARSE.mesh()
    w_ref = sla.eigh(*constrained_matrices(mesh), eigvals_only=True, subset_by_index=(0, 9))
    rot = mesh.rotated(_rotation(np.array(axis), angle))
    w_rot = sla.eigh(*constrained_matrices(rot), eigvals_only=True, subset_by_index=(0, 9))
    # round-off: eps * cond(K) relative on the lowest eigenvalues ~ 1e-9
    assert w_rot == pytest.approx(w_ref, rel=1e-7)


@pytest.mark.parametrize(
    ("change", "word"),
    [
        ({"lh2": 0.0}, "lh2"),
        ({"lv1": -0.01}, "lv1"),
        ({"thickness": 0.02}, "thickness"),
        ({"layout": "zigzag"}, "layout"),
        ({"n_beams": 0}, "n_beams"),
        ({"elements_per_segment": 1.5}, "elements_per_segment"),
        ({"n_beams": 24}, "intersect"),  # strips 10 mm wide, 6.5 mm apart at the plate
    ],
)
def test_geometry_errors_name_the_parameter(change: dict[str, object], word: str) -> None:
    with pytest.raises(InputError, match=word):
        FoldedBeamPlatform(**change)  # type: ignore[arg-type]


def test_unconstrained_structure_is_an_input_error() -> None:
    mesh = COARSE.mesh().with_constraints(clamped=())
    with pytest.raises(InputError, match="not fully constrained"):
        effective_stiffness(mesh)


def test_builders_return_new_objects() -> None:
    p = FoldedBeamPlatform()
    q = p.with_beam_thickness(2e-3).with_lengths(lh2=0.025).with_layout("strip_turned")
    assert (p.thickness, p.lh2, p.layout) == (0.0015, 0.030, "paper")
    assert (q.thickness, q.lh2, q.layout) == (0.002, 0.025, "strip_turned")
    with pytest.raises(InputError, match="unknown length"):
        p.with_lengths(lh9=0.1)
