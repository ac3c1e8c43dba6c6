"""Electrode terms kept across laminations (control/piezo/layers._TERMS) for electrodes
that share their first elements: half a segment, the whole segment and its other half
are three electrodes, each served its own terms (the lamination built with nothing kept
is the reference: ``electrode_terms`` of that electrode alone)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.control.piezo import layers
from wheeliso.control.piezo.patches import Patch


def _same(a, b):
    for x, y in ((a.system.K, b.system.K), (a.system.M, b.system.M)):
        assert (sp.csr_array(x) != sp.csr_array(y)).nnz == 0
    assert np.array_equal(a.loops.S_v, b.loops.S_v)
    assert np.array_equal(a.loops.B_a, b.loops.B_a)


def test_electrodes_with_a_common_start_are_not_confused(paper_control_fe):
    fe = paper_control_fe
    runs = [dict(patches=[Patch(0, 2, 0.0, 0.5)]), dict(pairs=[(0, 2)]),
            dict(patches=[Patch(0, 2, 0.5, 1.0)]), dict(patches=[Patch(0, 2, 0.0, 0.5)])]
    want = []
    for kw in runs:
        layers._TERMS.clear()
        want.append(layers.piezo_platform(fe, **kw))
    layers._TERMS.clear()
    got = [layers.piezo_platform(fe, **kw) for kw in runs]
    assert len(layers._TERMS[fe.fe]) == 3
    for a, b in zip(got, want, strict=True):
        _same(a, b)
    # the half and the whole segment are different laminations
    assert (sp.csr_array(want[0].system.K) != sp.csr_array(want[1].system.K)).nnz > 0


def test_the_kept_terms_are_bounded(paper_control_fe, monkeypatch):
    # past KEEP_TERMS electrodes of one FE data the store starts again from empty, and a
    # lamination after that is still the one built with nothing kept
    fe = paper_control_fe
    monkeypatch.setattr(layers, "KEEP_TERMS", 2)
    layers._TERMS.clear()
    want = layers.piezo_platform(fe, patches=[Patch(0, 2, 0.5, 1.0)])
    layers._TERMS.clear()
    for kw in (dict(patches=[Patch(0, 2, 0.0, 0.5)]), dict(pairs=[(0, 2)]),
               dict(patches=[Patch(0, 2, 0.5, 1.0)])):
        got = layers.piezo_platform(fe, **kw)
        assert len(layers._TERMS[fe.fe]) <= 2
    _same(got, want)
