"""The vectors a modal basis is built from: the undamped modes (sparse or dense), the static
load shapes and the residual vectors of the truncated modes, M-orthonormalised
(:mod:`wheeliso.models.modal_basis` builds the basis and re-exports these)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from wheeliso.errors import InputError
from wheeliso.models.sparse_linalg import (
    SPDFactor,
    factorize_spd,
    lowest_modes,
)
from wheeliso.models.system import SecondOrderSystem

__all__ = ["RESIDUAL_BLOCKS", "Stiffness", "diagonalised", "factorize_stiffness",
           "load_shapes", "residual_blocks", "residual_vectors", "static_shapes",
           "undamped_modes"]


FloatArray = NDArray[np.float64]


#: Blocks of residual vectors a corrected basis adds: ``K^-1 F`` and ``K^-1 M K^-1 F``
#: (the first two terms of the truncated modes' flexibility in ``(omega / omega_j)^2``,
#: docs/fe.md "Static correction").
RESIDUAL_BLOCKS = 2


#: A residual vector keeping less than this fraction of its M-norm once the modes (and
#: the vectors before it) are projected out lies in their span and is dropped (round-off
#: leaves ~1e-15; a genuine residual of the paper's platform keeps 1e-10 with 40 modes).
RESIDUAL_RTOL = 1e-12


#: Unit residuals whose Gram matrix has an eigenvalue below this fraction of its largest
#: are dependent: the combination is dropped.
DEPENDENT_RTOL = 1e-10


@dataclass(frozen=True, eq=False)
class Stiffness:
    """One factorisation of a system's ``K``, shared by its modes and its residual vectors.

    ``factor`` is the sparse ``L D L^T`` of a full FE system (ARPACK's shift-invert
    operator and the positive-definiteness check), ``None`` for a dense system, whose
    ``K`` is Cholesky-factorised.
    """

    solve: Callable[[Any], NDArray[Any]]
    factor: SPDFactor | None


def factorize_stiffness(system: SecondOrderSystem) -> Stiffness:
    """The one factorisation of ``system.K`` a reduction uses (one-line error if ``K`` is
    not positive definite)."""
    if system.is_sparse:
        factor = _positive_definite(system)
        return Stiffness(solve=factor.solve, factor=factor)
    try:
        cho = sla.cho_factor(np.asarray(system.K, dtype=float))
    except np.linalg.LinAlgError:
        raise InputError(
            f"{system.name}: K must be positive definite for a modal basis (unconstrained?)"
        ) from None
    return Stiffness(solve=lambda b: np.asarray(sla.cho_solve(cho, b)), factor=None)


def load_shapes(system: SecondOrderSystem) -> FloatArray:
    """The force patterns a corrected basis must carry statically: the input map ``B``,
    the columns of ``G1`` that are not zero (the gyroscopic forces ``Omega G1 q'`` act on
    those dofs only: the rotor's tilts) and, for a two-body wheel, the bearing's force
    pattern ``wheel_map^T`` (its damping is not proportional to ``M`` and ``K``: it couples
    the truncated modes through the base's dofs, which no input loads) and, for an FE
    model with elements of their own viscous damping (bushings, struts), those elements'
    force patterns (``fe.viscous_pattern``: the same coupling, through the dofs the
    dampers act on).

    A viscoelastic system adds the force patterns of its
    :attr:`~wheeliso.models.system.SecondOrderSystem.moduli` (the non-zero columns of each
    ``K_j``, :data:`MAX_MODULUS_PATTERN` at most). The basis stays the undamped modes of
    the reference ``K`` and these residual vectors are ``K``'s: at a frequency ``f`` the
    exact response solves ``Z0(f) X = B F - sum_j (r_j(f) - 1) K_j X`` (``Z0`` of the
    reference ``K``), so the complex stiffness acts on the reference structure as a
    force of the pattern of ``K_j``, the way a non-proportional damper's force
    ``C X`` does. Real (``Re r_j != 1``, the storage modulus moving) or imaginary (the
    loss), that force's static response ``K^-1 K_j`` is what the truncated modes miss;
    with it in the basis the reduced response converges on the complex case as modes are
    added (tests/unit/test_moduli_frequency.py: the force on the base of a chain whose
    storage modulus rises tenfold over the sweep, to 2e-9 with 16 modes; without the
    patterns, no convergence)."""
    shapes = [np.asarray(system.B, dtype=float), _used_columns(system.G1)]
    if system.wheel_map is not None:
        shapes.append(np.asarray(system.wheel_map, dtype=float).T)
    if system.fe is not None and system.fe.viscous_pattern is not None:
        shapes.append(np.asarray(system.fe.viscous_pattern, dtype=float))
    patterns = [_used_columns(t.K) for t in system.moduli]
    if patterns and sum(p.shape[1] for p in patterns) <= MAX_MODULUS_PATTERN:
        shapes.extend(patterns)
    return np.hstack(shapes)


#: Most columns of the moduli's force patterns a corrected basis carries (a hexapod's six
#: struts touch 36 free dofs at most); a material spread over more dofs (a meshed solid) is
#: left to the modes, and the basis check on the responses at O says how many it needs.
MAX_MODULUS_PATTERN = 240


def _used_columns(A: Any) -> FloatArray:
    """The non-zero columns of ``A`` (dense or sparse), dense."""
    used = np.flatnonzero(np.asarray(abs(A).sum(axis=0)).reshape(-1) > 0)
    cols = A[:, used]
    return np.asarray(cols.toarray() if hasattr(cols, "toarray") else cols, dtype=float)


def _m_orthonormal(system: SecondOrderSystem, X: FloatArray, against: list[FloatArray]
                   ) -> FloatArray:
    """The part of ``X``'s columns M-orthogonal to the (M-orthonormal) blocks ``against``,
    M-orthonormalised. A column left with less than :data:`RESIDUAL_RTOL` of its M-norm
    lies in their span and is dropped; so is a combination of the (unit) remainders whose
    Gram eigenvalue is below :data:`DEPENDENT_RTOL` (a shape repeated, e.g. the
    gyroscopic forces on dofs the inputs load already)."""
    M = system.M

    def norms(x: FloatArray) -> FloatArray:
        return np.sqrt(np.maximum(np.sum(x * np.asarray(M @ x), axis=0), 0.0))

    def project(x: FloatArray) -> FloatArray:
        for _ in range(2):  # twice: the second pass removes what round-off left
            for A in against:
                x = x - A @ (A.T @ np.asarray(M @ x))
        return x

    x = np.asarray(X, dtype=float)
    before = norms(x)
    x = project(x)
    after = norms(x)
    keep = after > RESIDUAL_RTOL * before
    x = x[:, keep] / after[keep]  # the residual's scale is not its importance: the
    # outputs at O are reactions, weighted by the stiffness of the high modes
    for _ in range(2):  # Cholesky-QR twice through the Gram matrix, with the rank drop
        if x.shape[1] == 0:
            break
        gram = x.T @ np.asarray(M @ x)
        lam, U = np.linalg.eigh(0.5 * (gram + gram.T))
        ok = lam > DEPENDENT_RTOL * lam.max()
        x = project((x @ U[:, ok]) / np.sqrt(lam[ok]))
    return np.asarray(x)


def residual_vectors(
    system: SecondOrderSystem, phi: FloatArray, *, stiffness: Stiffness | None = None,
    blocks: int = RESIDUAL_BLOCKS, static: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """The residual vectors of the loads (:func:`load_shapes`) outside the modes ``phi``.

    Block 1 is ``K^-1 F`` with the modes projected out (M-orthogonally), block ``k + 1``
    is ``K^-1 M`` applied to block ``k``, projected likewise: the Krylov sequence of the
    residual flexibility ``R = K^-1 - Phi Lambda^-1 Phi^T``. The vectors are
    M-orthonormal, M- and K-orthogonal to ``phi`` and diagonalise ``K`` within their
    span; returns their Ritz ``omega^2`` (ascending) and the vectors (n, r).
    ``stiffness``: the factorisation the modes were solved with (reused, not repeated);
    ``static``: ``K^-1`` of the :func:`load_shapes` already solved (:func:`static_shapes`:
    it does not depend on ``phi``, so the candidate bases of one check share it).
    """
    st = factorize_stiffness(system) if stiffness is None else stiffness
    x = static_shapes(system, st) if static is None else static
    return diagonalised(system, residual_blocks(system, phi, st, x, blocks))


def residual_blocks(system: SecondOrderSystem, phi: FloatArray, stiffness: Stiffness,
                    static: FloatArray, blocks: int, made: Sequence[FloatArray] = ()
                    ) -> list[FloatArray]:
    """The blocks of :func:`residual_vectors` before they are diagonalised: block 1 the
    M-orthonormal part of ``static`` (``K^-1`` of the load shapes) outside ``phi``, block
    ``k + 1`` that of ``K^-1 M`` times block ``k`` outside ``phi`` and the blocks before;
    ``blocks`` of them, fewer where one is empty (``made``: the first ones, made already).
    ``K^-1 M`` is applied to a block only where a block follows it (one solve per block
    after the first, none after the last)."""
    against = [np.asarray(phi, dtype=float), *made]
    for i in range(len(made), blocks):
        x = static if i == 0 else stiffness.solve(np.asarray(system.M @ against[-1]))
        v = _m_orthonormal(system, x, against)
        if v.shape[1] == 0:
            break
        against.append(v)
    return against[1:]


def diagonalised(system: SecondOrderSystem, blocks: Sequence[FloatArray]
                 ) -> tuple[FloatArray, FloatArray]:
    """The residual vectors of ``blocks`` diagonalising ``K`` within their span, and their
    Ritz ``omega^2`` (ascending)."""
    V = np.hstack(list(blocks)) if blocks else np.zeros((system.n_dofs, 0))
    if V.shape[1] == 0:
        return np.zeros(0), V
    Kr = V.T @ np.asarray(system.K @ V)
    w2, Y = np.linalg.eigh(0.5 * (Kr + Kr.T))
    return np.asarray(w2), np.asarray(V @ Y)


def static_shapes(system: SecondOrderSystem, stiffness: Stiffness) -> FloatArray:
    """``K^-1`` of the :func:`load_shapes`: the first block of the residual vectors before
    the modes are projected out."""
    return np.asarray(stiffness.solve(load_shapes(system)))


def undamped_modes(system: SecondOrderSystem, n_modes: int, *,
                   stiffness: Stiffness | None = None) -> tuple[FloatArray, FloatArray]:
    """The ``n_modes`` lowest undamped modes at rest: ``omega^2`` and mass-normalised ``Phi``.

    Solved as ``M phi = mu K phi`` with ``mu = 1 / omega^2`` (largest ``mu`` first): the
    lowest frequencies then keep full relative accuracy even when fine meshes put the
    highest element frequencies 10 orders of magnitude above them (a direct
    ``K phi = omega^2 M phi`` loses them to round-off). A sparse (full FE) system is
    solved by ARPACK in shift-invert mode about 0 on one sparse factorisation of ``K``
    (:func:`~wheeliso.models.sparse_linalg.lowest_modes`), a dense one by LAPACK.
    ``stiffness``: a factorisation of ``K`` already made (:func:`factorize_stiffness`).
    """
    n = system.n_dofs
    if system.is_sparse and n_modes < n - 1:
        factor = stiffness.factor if stiffness is not None else None
        w2, phi = lowest_modes(system.K, system.M, n_modes,
                               factor if factor is not None else _positive_definite(system))
    else:
        w2, phi = _dense_modes(system.dense(), n_modes)
    mass = np.sum(phi * (system.M @ phi), axis=0)
    if np.any(~np.isfinite(w2)) or np.any(w2 <= 0) or np.any(mass <= 0):
        raise InputError(
            f"{system.name}: fewer than {n_modes} modes carry mass (massless dofs? condense "
            "them first)"
        )
    return w2, phi / np.sqrt(mass)


def _positive_definite(system: SecondOrderSystem) -> SPDFactor:
    try:
        return factorize_spd(system.K, system.dofs, what=system.name)
    except InputError as exc:
        raise InputError(f"K must be positive definite for a modal basis: {exc}") from None


def _dense_modes(system: SecondOrderSystem, n_modes: int) -> tuple[FloatArray, FloatArray]:
    n = system.n_dofs
    try:
        mu, phi = sla.eigh(system.M, system.K, subset_by_index=(n - n_modes, n - 1))
    except np.linalg.LinAlgError:
        raise InputError(
            f"{system.name}: K must be positive definite for a modal basis (unconstrained?)"
        ) from None
    mu, phi = mu[::-1], phi[:, ::-1]
    with np.errstate(divide="ignore"):
        w2 = np.where(mu > 0, 1.0 / np.where(mu > 0, mu, 1.0), -1.0)
    return w2, phi
