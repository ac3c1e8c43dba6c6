"""The mesh geometries fe/fold_mesh.py keeps: platforms of the same beams, hub, width rule
and mesh density share one (a study's variants of sections and materials), read only; a
mesh on a kept geometry equals one made afresh to the bit, and other lengths or another
master height get their own."""

from __future__ import annotations

import numpy as np
import pytest

import wheeliso.fe.fold_mesh as fold_mesh
from wheeliso.fe.folded_beam import FoldedBeamPlatform


def _arrays(mesh) -> list[np.ndarray]:
    p = mesh.props
    return [mesh.nodes, mesh.elements, mesh.reference, p.EA, p.EIy, p.EIz, p.GJ, p.rhoA,
            p.rhoIp, *mesh.tags.values()]


def test_variants_of_the_section_share_the_geometry_and_equal_a_fresh_mesh() -> None:
    fold_mesh._GEOMETRIES.clear()
    base = FoldedBeamPlatform()
    first = base.mesh(master_height=0.02)
    thin = base.with_beam_thickness(1.2e-3)
    kept = thin.mesh(master_height=0.02)
    assert len(fold_mesh._GEOMETRIES) == 1 and kept.nodes is first.nodes
    assert not np.array_equal(kept.props.EIy, first.props.EIy)  # the section differs
    fold_mesh._GEOMETRIES.clear()
    fresh = FoldedBeamPlatform().with_beam_thickness(1.2e-3).mesh(master_height=0.02)
    assert kept.nodes is not fresh.nodes
    for a, b in zip(_arrays(kept), _arrays(fresh), strict=True):
        assert a.tobytes() == b.tobytes()
    assert (kept.rigid, kept.clamped, kept.node_ids) == (fresh.rigid, fresh.clamped,
                                                         fresh.node_ids)
    with pytest.raises(ValueError, match="read-only"):
        kept.nodes[0, 0] = 1.0


def test_other_lengths_or_heights_get_their_own_geometry() -> None:
    fold_mesh._GEOMETRIES.clear()
    base = FoldedBeamPlatform()
    a = base.mesh(master_height=0.02)
    b = base.mesh(master_height=0.05)
    c = base.with_lengths(lv1=0.04).mesh(master_height=0.02)
    assert len(fold_mesh._GEOMETRIES) == 3
    assert a.nodes[0, 2] == 0.02 and b.nodes[0, 2] == 0.05
    assert not np.array_equal(a.nodes, c.nodes)
