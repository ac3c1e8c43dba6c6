"""The open electrode's stiffness terms kept with its electrode terms (control/piezo/layers
._terms): laminations that alternate open and short electrodes on one FE platform, over
shared electrodes, each equal the one built with nothing kept (short after open gets no
open term, open after short gets them)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.control.piezo import layers


def _matrices(p):  # noqa: ANN001, ANN202
    return [sp.csr_array(x) for x in (p.system.K, p.system.M, p.system.C)]


def test_open_and_short_in_turn_give_the_fresh_laminations(paper_control_fe) -> None:  # noqa: ANN001
    fe = paper_control_fe
    runs = [dict(pairs=[(0, 2)], electrodes="short"), dict(pairs=[(0, 2)], electrodes="open"),
            dict(pairs=[(0, 2), (1, 4)], electrodes="short"),
            dict(pairs=[(1, 4), (0, 2)], electrodes="open"),
            dict(pairs=[(0, 2)], electrodes="short")]
    want = []
    for kw in runs:
        layers._TERMS.clear()
        want.append(layers.piezo_platform(fe, **kw))
    layers._TERMS.clear()
    got = [layers.piezo_platform(fe, **kw) for kw in runs]  # in turn: terms reused
    assert len(layers._TERMS[fe.fe]) == 2
    for a, b in zip(got, want, strict=True):
        for x, y in zip(_matrices(a), _matrices(b), strict=True):
            assert (x != y).nnz == 0
        assert np.array_equal(a.loops.S_v, b.loops.S_v)
    # not vacuous: the open electrodes stiffen the platform
    assert (_matrices(want[0])[0] != _matrices(want[1])[0]).nnz > 0
