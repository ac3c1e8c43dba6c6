"""Beams.matrices makes each distinct beam's matrices once (fe/elements.py): every beam's
stiffness and mass equal, to the bit, the element-by-element products of fe/beam.py
(``global_matrices(local_stiffness(props, L), R)`` over all beams, the formula the
method used before), on meshes whose segments repeat their beams, with shear deformation,
and on a mesh of nodes moved at random (no two beams alike)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheeliso.fe.beam import (
    distinct_rows,
    global_matrices,
    local_mass,
    local_stiffness,
    rotation_matrices,
)
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.mesh import FrameMesh


def _beam_by_beam(mesh: FrameMesh) -> tuple[np.ndarray, np.ndarray]:
    b = mesh.beams
    L, R = rotation_matrices(mesh.nodes[b.elements[:, 0]], mesh.nodes[b.elements[:, 1]],
                             b.reference)
    return (global_matrices(local_stiffness(b.props, L), R),
            global_matrices(local_mass(b.props, L), R))


@pytest.mark.parametrize("mesh", [
    FoldedBeamPlatform(elements_per_segment=4).mesh(master_height=0.02),
    FoldedBeamPlatform(elements_per_segment=32).mesh(master_height=0.02),
    FoldedBeamPlatform(elements_per_segment=3, shear_deformation=True).mesh(),
])
def test_each_beam_equals_its_own_products_to_the_bit(mesh: FrameMesh) -> None:
    mats = mesh.beams.matrices(mesh.nodes)
    K, M = _beam_by_beam(mesh)
    assert mats.K.tobytes() == K.tobytes() and mats.M.tobytes() == M.tobytes()


def test_moved_nodes_make_every_beam_distinct_and_equal_its_products() -> None:
    mesh = FoldedBeamPlatform(elements_per_segment=4).mesh(master_height=0.02)
    rng = np.random.default_rng(8)
    moved = replace(mesh, nodes=mesh.nodes + rng.normal(scale=1e-4, size=mesh.nodes.shape))
    b = moved.beams
    L, R = rotation_matrices(moved.nodes[b.elements[:, 0]], moved.nodes[b.elements[:, 1]],
                             b.reference)
    first, _ = distinct_rows(L, R.reshape(-1, 9))
    assert first.size == b.elements.shape[0]
    mats = b.matrices(moved.nodes)
    K, M = _beam_by_beam(moved)
    assert mats.K.tobytes() == K.tobytes() and mats.M.tobytes() == M.tobytes()


def test_distinct_rows_tell_signed_zeros_apart() -> None:
    first, inverse = distinct_rows(np.array([0.0, -0.0, 0.0, 1.0]))
    assert sorted(first.tolist()) == [0, 1, 3]  # -0.0 is not 0.0 to the bit
    assert inverse[0] == inverse[2] != inverse[1]


@pytest.mark.parametrize("field", ["EA", "EIy", "EIz", "GJ", "rhoA", "rhoIp", "GAy", "GAz"])
def test_beams_differing_in_one_property_alone_are_told_apart(field: str) -> None:
    # every other beam of the shear-deformable mesh gets 1.5 times one property (as a
    # segment of its own section would): geometry and rotation are the same, so only
    # that property's column can tell the beams apart
    mesh = FoldedBeamPlatform(elements_per_segment=3, shear_deformation=True).mesh()
    values = np.array(getattr(mesh.props, field), dtype=float)
    values[1::2] *= 1.5
    changed = replace(mesh, props=replace(mesh.props, **{field: values}))
    assert getattr(changed.beams.props, field).tobytes() == values.tobytes()
    mats = changed.beams.matrices(changed.nodes)
    K, M = _beam_by_beam(changed)
    assert mats.K.tobytes() == K.tobytes() and mats.M.tobytes() == M.tobytes()
