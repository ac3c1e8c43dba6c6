"""The constraint transformations ``wheel_on_platform`` keeps by content (fe.model._FRAMES):
a mesh of the same nodes, links, clamps and labels reuses the frame, and a model built on
a kept frame equals one built on a fresh ``constrain`` to the last bit; a mesh whose nodes
differ (the wheel's CoM higher: the rigid links' lever arms) gets its own frame."""

from dataclasses import replace

import numpy as np

import wheeliso.fe.model as fe_model
from wheeliso.fe.assembly import constrain
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline import design_model
from wheeliso.spec import Design


def _platform_variant(thickness_factor: float) -> Design:
    d = zhou_li_2012_platform()
    pd = d.platform
    assert pd is not None
    p = replace(pd.platform, thickness=thickness_factor * pd.platform.thickness)
    return replace(d, platform=replace(pd, platform=p))


def test_a_kept_frame_gives_the_same_model_as_a_fresh_one() -> None:
    fe_model._FRAMES.clear()
    first = design_model(_platform_variant(1.0))  # fills the store
    assert len(fe_model._FRAMES) == 1
    variant = _platform_variant(1.03)  # other sections, the same nodes
    kept = design_model(variant)
    assert len(fe_model._FRAMES) == 1  # reused
    fe_model._FRAMES.clear()
    fresh = design_model(variant)
    for a, b in ((kept.K, fresh.K), (kept.M, fresh.M), (kept.C, fresh.C)):
        assert (a != b).nnz == 0
    np.testing.assert_array_equal(kept.Cd, fresh.Cd)
    assert not np.allclose(first.K.toarray(), kept.K.toarray())  # the variant differs


def test_other_nodes_get_their_own_frame() -> None:
    d = zhou_li_2012_platform()
    pd = d.platform
    assert pd is not None
    low, high = (pd.platform.mesh(master_height=h) for h in (0.02, 0.05))
    a, b = fe_model._constrained(low), fe_model._constrained(high)
    assert a is not b
    assert a is fe_model._constrained(low)
    for mesh, frame in ((low, a), (high, b)):
        ref = constrain(mesh)
        assert (frame.T != ref.T).nnz == 0
        assert frame.dofs == ref.dofs
    assert (a.T != b.T).nnz > 0
