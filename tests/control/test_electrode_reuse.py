"""Electrode terms reused across laminations of one FE platform (control/piezo/layers
._TERMS: the placement ranking laminates many candidates that share electrodes): each
lamination equals the one built with nothing kept, for overlapping electrode sets and for
two laminates (the key holds the section: a thicker layer is not served the thinner's)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.control.piezo import layers


def _fresh(system, **kw):
    layers._TERMS.clear()
    return layers.piezo_platform(system, **kw)


def _same(a, b):
    for x, y in ((a.system.K, b.system.K), (a.system.M, b.system.M),
                 (a.system.C, b.system.C)):
        assert (sp.csr_array(x) != sp.csr_array(y)).nnz == 0
    assert np.array_equal(a.loops.S_v, b.loops.S_v)
    assert np.array_equal(a.loops.B_a, b.loops.B_a)


def test_reused_terms_give_the_fresh_lamination(paper_control_fe):
    fe = paper_control_fe
    runs = [dict(pairs=[(0, 2), (1, 4)]), dict(pairs=[(1, 4), (2, 2), (0, 2)]),
            dict(pairs=[(0, 2)], actuator_thickness=0.0005), dict(pairs=[(0, 2)])]
    want = [_fresh(fe, **kw) for kw in runs]
    layers._TERMS.clear()
    got = [layers.piezo_platform(fe, **kw) for kw in runs]  # in turn: terms reused
    assert len(layers._TERMS[fe.fe]) == 4  # (0, 2) and (1, 4), (2, 2), thick (0, 2)
    for a, b in zip(got, want, strict=True):
        _same(a, b)
