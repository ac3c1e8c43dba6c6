"""The basis check's direct solves of the full model assemble ``Z`` from one common
pattern (models/pencil.py ``Pencil``, kept per pattern): the same numbers as
``dynamic_stiffness``'s sparse sums, entry for entry, elastic and viscoelastic."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.analysis.basis_check import FullSolves
from wheeliso.analysis.response_solve import dynamic_stiffness, modulus_ratios
from wheeliso.fe.viscoelastic import FractionalDerivative
from wheeliso.models.moduli import Modulus, ModulusTerm
from wheeliso.models.pencil import Pencil
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import design_model


def _viscoelastic(n: int = 30) -> SecondOrderSystem:
    rng = np.random.default_rng(4)
    k = rng.uniform(1e5, 1e6, n)
    K = sp.diags_array([np.r_[k[:-1] + k[1:], k[-1]], -k[1:], -k[1:]], offsets=[0, 1, -1])
    Kj = sp.csr_array(([2e5, -2e5, -2e5, 2e5], ([3, 3, 4, 4], [3, 4, 3, 4])), shape=(n, n))
    G = sp.csr_array(([0.5, -0.5], ([n - 2, n - 1], [n - 1, n - 2])), shape=(n, n))
    B = np.zeros((n, 1))
    B[-1, 0] = 1.0
    material = Modulus(FractionalDerivative(E_0=1e6, E_inf=1e7, tau=1e-3, alpha=0.5), 1e6)
    return SecondOrderSystem.build(
        M=sp.diags_array(rng.uniform(0.1, 0.2, n)).tocsr(), K=sp.csr_array(K),
        C=sp.csr_array(1e-4 * K), G1=G, dofs=[f"d{i}" for i in range(n)], B=B,
        inputs=["Fx"], moduli=[ModulusTerm(K=Kj, modulus=material)])


def test_the_pencil_is_dynamic_stiffness_entry_for_entry() -> None:
    for system in (design_model(zhou_li_2012_platform()), _viscoelastic()):
        pencil = Pencil.of(system)
        for speed, w in [(0.0, 50.0), (300.0, 600.0), (650.0, -650.0)]:
            want = sp.csr_array(dynamic_stiffness(system, speed, w))
            for Z in pencil.at(speed, w, modulus_ratios(system, [w])[:, 0]):
                diff = sp.csr_array(Z) - want
                assert diff.nnz == 0 or np.max(np.abs(diff.data)) == 0.0


def test_the_full_solves_are_the_direct_solves() -> None:
    import scipy.sparse.linalg as spla

    system = _viscoelastic()
    w = 2 * np.pi * 40.0
    got = FullSolves(system).outputs(1.0, w)
    Z = sp.csc_array(dynamic_stiffness(system, w, w), dtype=complex)
    X = spla.splu(Z).solve(np.asarray(system.B, dtype=complex))
    np.testing.assert_array_equal(got, np.asarray(system.Cd @ X))


def test_a_variant_of_the_same_mesh_reuses_the_pattern_with_its_own_numbers() -> None:
    from dataclasses import replace

    from wheeliso.models import pencil as pencil_module

    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    pf = pd.platform
    variant = replace(design, platform=replace(pd, platform=replace(
        pf, thickness=1.02 * pf.thickness, material=replace(pf.material,
                                                             E=1.05 * pf.material.E))))
    pencil_module._PATTERNS.clear()
    first = Pencil.of(design_model(design))
    system = design_model(variant)
    second = Pencil.of(system)
    assert len(pencil_module._PATTERNS) == 1 and second.rows is first.rows  # reused
    want = sp.csr_array(dynamic_stiffness(system, 300.0, 600.0))
    for Z in second.at(300.0, 600.0):
        diff = sp.csr_array(Z) - want
        assert diff.nnz == 0 or np.max(np.abs(diff.data)) == 0.0  # its own numbers
