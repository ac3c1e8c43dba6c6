"""The planned products of fe/congruence.py: ``T^T A T`` symmetrised and the reactions
``-P A[rows] T`` from a kept map of ``A``'s entries equal scipy's own sparse products (the
expressions fe/model.py used before, an independent implementation: SciPy's
``csr_matmat``) to the last bit, on the paper's platform, on a mesh with struts and
bushings, and on a random symmetric matrix whose products cancel to exact zeros; a plan
is made once per pattern and transformation; matrices above the size limit take scipy's
products."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

import wheeliso.fe.congruence as congruence_module
from wheeliso.fe.assembly import assemble_parts, constrain
from wheeliso.fe.congruence import congruence, reactions
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.model import _base_resultant_map
from wheeliso.io.designfile.config import load_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _scipy_congruence(A: sp.csr_matrix, T: sp.csr_array) -> sp.csr_array:
    sym = 0.5 * ((R := T.T @ A @ T) + R.T)
    return sp.csr_array(sym)


def _same_bits(a: sp.csr_array, b: sp.csr_array) -> None:
    b = sp.csr_array(b)
    b.sort_indices()
    assert a.has_sorted_indices
    np.testing.assert_array_equal(a.indptr, b.indptr)
    np.testing.assert_array_equal(a.indices, b.indices)
    assert a.data.tobytes() == b.data.tobytes()  # the bits, signs of zeros too


def _check_mesh(mesh, h_AO: float = 0.055) -> None:
    parts = assemble_parts(mesh)
    cf = constrain(mesh)
    T = sp.csr_array(cf.T)
    P = sp.csr_array(_base_resultant_map(mesh.nodes, mesh.clamped, h_AO))
    for A in (parts.K, parts.M, *(() if parts.C is None else (parts.C,))):
        for _ in range(2):  # the plan made, then the plan kept
            _same_bits(congruence(A, T), _scipy_congruence(A, T))
            new = reactions(A, cf.clamped_dofs, T, P)
            old = -(P @ (A[cf.clamped_dofs, :] @ T)).toarray()
            assert new.tobytes() == old.tobytes()


def test_the_platforms_products_are_scipys_to_the_bit() -> None:
    for n in (1, 4):
        _check_mesh(FoldedBeamPlatform(elements_per_segment=n).mesh(master_height=0.02))
    thin = FoldedBeamPlatform().with_beam_thickness(1.1e-3)
    _check_mesh(thin.mesh(master_height=0.03), h_AO=0.07)


@pytest.mark.parametrize("example", ["zhou_li_2012_hexapod_rods.toml", "zhou_li_2012_mounts.toml",
                                     "three_fold_platform.toml"])
def test_struts_and_bushings_products_are_scipys_to_the_bit(example: str) -> None:
    design, _ = load_design(EXAMPLES / example)
    assert design.platform is not None
    _check_mesh(design.platform.platform.mesh(master_height=0.02))


def test_cancelling_products_drop_their_zeros_as_scipy_does() -> None:
    rng = np.random.default_rng(3)
    n, m = 30, 12
    A = sp.random(n, n, density=0.2, random_state=4, format="csr")
    A = sp.csr_matrix(A + A.T)
    A.data[:] = rng.choice([-1.0, 1.0, 0.5, 3.0], A.nnz)
    A = sp.csr_matrix((A + A.T) * 0.5)  # symmetric; small integers cancel exactly
    T = sp.random(n, m, density=0.15, random_state=5, format="csr")
    T.data[:] = rng.choice([-1.0, 1.0, 2.0], T.nnz)
    T = sp.csr_array(T)
    T.sort_indices()
    ref = _scipy_congruence(A, T)
    assert ref.nnz < (abs(T.T) @ abs(A) @ abs(T)).nnz  # exact zeros were dropped
    _same_bits(congruence(A, T), ref)


def test_a_plan_is_made_once_and_large_matrices_take_scipys_products(
        monkeypatch: pytest.MonkeyPatch) -> None:
    mesh = FoldedBeamPlatform(elements_per_segment=3).mesh(master_height=0.02)
    parts, T = assemble_parts(mesh), sp.csr_array(constrain(mesh).T)
    congruence_module._PLANS.clear()
    first = congruence(parts.K, T)
    assert len(congruence_module._PLANS) == 1
    congruence(parts.K, T)
    assert len(congruence_module._PLANS) == 1
    monkeypatch.setattr(congruence_module, "MAX_PLANNED_NNZ", 0)
    congruence_module._PLANS.clear()
    _same_bits(congruence(parts.K, T), first)
    assert not congruence_module._PLANS
