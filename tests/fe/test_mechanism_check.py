"""The positive-definiteness check tells a mechanism from a fine but valid mesh (issue 28).

A mechanism has a motion of zero strain energy; a fine beam mesh only has small pivots
(its smallest genuine pivot falls as elements^-3) and a small smallest eigenvalue of the
Jacobi-scaled stiffness (as elements^-4). The check (``models.sparse_linalg``:
``factorize_spd``, ``softest_direction``) refuses a non-positive pivot, and a softest
direction whose energy, evaluated in the unfactored matrix, is within the products'
round-off of zero. Expected values: the mechanisms' motions by construction (a
platform without vertical support moves in z; an arm on a hinge free about z turns
about z), the smallest eigenvalue of a small case by a dense ``eigvalsh``.
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.errors import InputError
from wheeliso.fe.assembly import assemble, check_constrained, constrain
from wheeliso.fe.elements import Bushing
from wheeliso.fe.mesh import FrameMesh
from wheeliso.models.sparse_linalg import softest_direction
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform

PLATFORM = zhou_li_2012_platform().platform.platform  # type: ignore[union-attr]
ROUND_OFF = "singular to working precision"


def _mesh(eps: int) -> FrameMesh:
    return PLATFORM.with_elements_per_segment(eps).mesh(master_height=0.02)


def _no_vertical_support(mesh: FrameMesh) -> FrameMesh:
    """The clamps replaced by bushings to ground stiff in every direction but z: the whole
    platform translates in z (every dof keeps stiffness on its diagonal)."""
    base = list(mesh.clamped)
    ground = mesh.n_nodes
    out = replace(mesh, clamped=()).with_nodes(mesh.nodes[base], clamped=True)
    k = np.diag([1e8, 1e8, 0.0, 1e4, 1e4, 1e4])
    return out.with_elements(*[Bushing((b, ground + i), k) for i, b in enumerate(base)])


def _hinged_arm(mesh: FrameMesh, n: int) -> tuple[FrameMesh, int]:
    """A 20 mm vertical arm of ``n`` beam elements on a node of beam 0, joined by a bushing
    stiff in all but the rotation about z (a released dof): the arm turns about z freely.
    Returns the mesh and the label of the arm's first node."""
    hinge = int(mesh.elements[len(mesh.elements) // 8][0])
    first = mesh.n_nodes
    pts = mesh.nodes[hinge] + np.outer(np.linspace(0.0, 1.0, n + 1), [0.0, 0.0, 0.02])
    out = mesh.with_nodes(pts)
    arm = np.column_stack([first + np.arange(n), first + 1 + np.arange(n)])
    props = replace(mesh.props, **{
        f.name: np.r_[getattr(mesh.props, f.name), np.full(n, getattr(mesh.props, f.name)[0])]
        for f in fields(mesh.props) if isinstance(getattr(mesh.props, f.name), np.ndarray)})
    out = replace(out, elements=np.vstack([mesh.elements, arm]), props=props, tags={},
                  reference=np.vstack([mesh.reference, np.tile([1.0, 0.0, 0.0], (n, 1))]))
    k = np.diag([1e8, 1e8, 1e8, 1e4, 1e4, 0.0])
    return out.with_elements(Bushing((hinge, first), k)), out.node_ids[first]


def _constrained(mesh: FrameMesh) -> tuple[sp.csr_array, tuple[str, ...]]:
    K, _ = assemble(mesh)
    cf = constrain(mesh)
    T = sp.csr_array(cf.T)
    return sp.csr_array(T.T @ K @ T), cf.dofs


def _refused(mesh: FrameMesh) -> str:
    K, dofs = _constrained(mesh)
    with pytest.raises(InputError, match="not fully constrained") as exc:
        check_constrained(K, dofs)
    assert "\n" not in str(exc.value)
    return str(exc.value)


def _mechanisms_refused(eps: int) -> None:
    mesh = _mesh(eps)
    check_constrained(*_constrained(mesh))  # the clamped platform itself passes
    msg = _refused(_no_vertical_support(mesh))
    # the named dof moves in the mechanism: a vertical translation (the pivots of this
    # one are all positive at 4 and 256 elements per segment: only the energy tells)
    assert ROUND_OFF in msg or "singular or indefinite" in msg
    assert "_uz'" in msg
    arm, first = _hinged_arm(mesh, eps)
    msg = _refused(arm)
    label = int(msg.split("dof 'n")[1].split("_")[0])
    assert label >= first and msg.split("dof 'n")[1].split("'")[0].endswith("_rz")


def test_a_released_dof_and_a_missing_support_are_refused_on_a_coarse_mesh() -> None:
    _mechanisms_refused(4)


@pytest.mark.slow
def test_a_released_dof_and_a_missing_support_are_refused_on_a_fine_mesh() -> None:
    _mechanisms_refused(256)  # 30.7k dofs, beam elements 0.08-0.12 mm long


def test_without_clamps_the_platform_is_refused_at_every_mesh() -> None:
    for eps in (1, 4, 16):
        _refused(replace(_mesh(eps), clamped=()))


@pytest.mark.slow
def test_a_fine_valid_mesh_is_accepted_and_a_mesh_past_the_precision_is_refused() -> None:
    # 256 elements per segment: smallest pivot 3.2e-11, smallest eigenvalue of the scaled
    # stiffness 4.9e-14, 80 times its round-off: accepted
    check_constrained(*_constrained(_mesh(256)))
    # 834 (10^5 dofs, elements 0.024-0.036 mm on 1.5 mm strips): its smallest eigenvalue
    # 4.3e-16 is below its round-off (6.1e-16): singular to working precision, its K_A
    # 3 % and its frequencies 1 % off the converged ones (docs/fe.md, "Sparse path")
    assert ROUND_OFF in _refused(_mesh(834))


def test_the_softest_direction_is_the_smallest_eigenvalue() -> None:
    K, _ = _constrained(_mesh(4))
    d = 1.0 / np.sqrt(K.diagonal())
    H = sp.csc_array(sp.diags_array(d) @ K @ sp.diags_array(d))
    lu = spla.splu(H, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    lam, floor, _ = softest_direction(H, lu, np.asarray(lu.U.diagonal()))
    exact = np.linalg.eigvalsh(H.toarray())
    # a Ritz value is never below the smallest eigenvalue; one step of inverse iteration
    # from the six smallest pivots' dofs reaches it within 1 % here (exact[6] / exact[0] =
    # 7.6: the error falls as that ratio squared per step)
    assert exact[0] * (1 - 1e-9) <= lam <= exact[0] * 1.01
    # the floor: u sqrt(m) |x|^T |H| |x| with |x| = 1 and |H| of order 1 (Jacobi-scaled)
    assert 1e-16 < floor < 1e-14


def test_an_empty_stiffness_has_no_mechanism() -> None:
    # a massless condensation that keeps every dof factorises the empty block
    # (tests/unit/test_fe_moduli.py, the hexapod): nothing to move, nothing refused
    from wheeliso.models.sparse_linalg import factorize_spd

    assert factorize_spd(sp.csr_array((0, 0))).n == 0
