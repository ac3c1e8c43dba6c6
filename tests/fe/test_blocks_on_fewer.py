"""``ModeSet.blocks_on`` (models/modal_basis.py): the residual blocks against the
``n_modes`` lowest of a mode set, not all of them. Checked by what the first block is
for: with the ``n_modes`` lowest modes it spans ``K^-1 B`` (the static shapes, solved
here by scipy's ``spsolve``, independent of the set's factorisation), which all the set's
modes and a first block made against all of them would not with the lowest alone."""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline.stages import design_model


def test_the_first_block_on_the_lowest_modes_spans_the_static_shapes() -> None:
    system = design_model(zhou_li_2012_platform())
    modes = mode_set(system, 16)
    static = spla.spsolve(system.K.tocsc(), np.asarray(system.B))
    static = static.reshape(system.n_dofs, -1)
    for k in (6, 16):
        basis = np.hstack([modes.phi[:, :k], modes.blocks_on(k, 1)[0]])
        coef, *_ = np.linalg.lstsq(basis, static, rcond=None)
        # the span holds them to round-off of the solves (1e-8 of their size, with room)
        assert np.linalg.norm(basis @ coef - static) <= 1e-8 * np.linalg.norm(static)
