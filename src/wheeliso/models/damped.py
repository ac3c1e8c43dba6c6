"""Damped natural frequencies of a :class:`SecondOrderSystem` at a spin speed: the
reference of the modal basis check (:mod:`wheeliso.models.modal_basis` re-exports
:func:`oscillatory` and :func:`damped_frequencies`), with the estimate of its own error
on a full FE system (:func:`reference_frequencies`, docs/fe.md "The floor of the basis
check"), and the check's result (:class:`ModalConvergence`)."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.models.basis_vectors import FloatArray, Stiffness, _positive_definite
from wheeliso.models.sparse_linalg import lowest_damped_eigenvalues, rayleigh_functional
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:
    from wheeliso.models.modal_basis import ModeSet

log = logging.getLogger("wheeliso.models.modal_basis")

__all__ = ["FLOOR_FACTOR", "REFERENCE_BASIS_MODES", "REFERENCE_BLOCKS", "REFERENCE_MODES",
           "REFERENCE_RTOL", "ModalConvergence", "damped_frequencies", "frequencies_at",
           "mode_set_reference", "modes_of_the_lowest", "oscillatory", "projected_reference",
           "reference_frequencies"]


def oscillatory(lam: ArrayLike, *, max_damping_ratio: float = 0.999) -> NDArray[np.bool_]:
    """Mask of the eigenvalues that are oscillatory modes: ``Im > 0`` and damping ratio
    ``-Re / |lambda| < max_damping_ratio`` (Zhou & Li 2012 Eq. 29).

    Rayleigh damping makes the high modes overdamped (``omega > 2 / bb``); the gyroscopic
    coupling then gives them tiny imaginary parts, which must not count as frequencies.
    """
    z = np.asarray(lam, dtype=complex)
    mag = np.abs(z)
    return np.asarray((z.imag > 0) & (-z.real < max_damping_ratio * mag))


def damped_frequencies(system: SecondOrderSystem, speed: float, n: int, *,
                       stiffness: Stiffness | None = None) -> FloatArray:
    """The ``n`` lowest damped natural frequencies ``Im(lambda) / 2 pi`` [Hz] at ``speed``.

    Complex eigenvalues of ``M q'' + (C + Omega G1) q' + K q = 0`` (first-order form);
    only oscillatory ones count (see :func:`oscillatory`). A sparse (full FE) system is
    solved by ARPACK on the inverse of its first-order form, applied with one sparse
    factorisation of ``K`` (no ``2n x 2n`` matrix); where strong damping hides the
    oscillatory ones behind overdamped ones (too few among ARPACK's ``2 n + 8``, or no
    convergence), its :data:`REFERENCE_BASIS_MODES`-mode reduction is solved instead
    (the basis check then compares against a large reduced basis). A dense one uses
    shift-invert about 0 (ARPACK) when large, else (or if ARPACK fails) LAPACK.
    ``stiffness``: a factorisation of the sparse system's ``K`` to reuse.
    """
    lam = _sparse_damped(system, speed, n, stiffness) if system.is_sparse else _dense_damped(
        system, speed, n)
    f = np.sort(lam.imag[oscillatory(lam)]) / (2 * np.pi)
    if f.size < n:
        raise InputError(f"{system.name}: only {f.size} oscillatory modes, {n} requested")
    return np.asarray(f[:n])


#: Modes of the large reduced basis that stands in for a sparse system when strong
#: damping hides its ``n`` lowest oscillatory modes behind overdamped ones (ARPACK's
#: ``2 n + 8`` eigenvalues nearest 0 then hold too few of them, or do not converge); its
#: 2 x 200 states are solved densely.
REFERENCE_BASIS_MODES = 200


def _sparse_damped(system: SecondOrderSystem, speed: float, n: int,
                   stiffness: Stiffness | None = None) -> NDArray[np.complex128]:
    k = 2 * n + 8
    if k >= 2 * system.n_dofs - 1:  # a sparse system too small for ARPACK
        return _dense_damped(system.dense(), speed, n)
    factor = stiffness.factor if stiffness is not None else None
    if factor is None:
        factor = _positive_definite(system)
    try:
        lam = lowest_damped_eigenvalues(system.M, system.C + speed * system.G1, factor, k)
    except spla.ArpackNoConvergence:
        lam = np.zeros(0, dtype=complex)
    if np.count_nonzero(oscillatory(lam)) >= n:
        return lam
    size = min(REFERENCE_BASIS_MODES, system.n_dofs - 2)
    log.info("%s: strong damping hides the oscillatory modes; damped frequencies from its "
             "%d-mode reduction", system.name, size)
    from wheeliso.models.modal_basis import modal_reduction  # it imports this module

    # modal coordinates (M = I, K diagonal) keep the dense first-order form well scaled
    red = modal_reduction(system, size, static_correction=False)
    return np.asarray(np.linalg.eigvals(red.state_matrices(speed)[0]), dtype=complex)


def modes_of_the_lowest(system: SecondOrderSystem, w2: FloatArray, phi: FloatArray, n: int
                        ) -> int:
    """How many of the lowest modes (``w2``, mass-normalised ``phi``) the ``n`` lowest
    damped frequencies at rest come from (0 with fewer oscillatory ones): each mode's
    roots of ``lambda^2 + d lambda + omega^2 = 0``, ``d = phi^T C phi`` (exact for
    proportional damping). Near ``2 / bb`` a stiffness-proportional damping brings a high
    mode's damped frequency down among the lowest (docs/fe.md, "Nearly overdamped modes
    among the lowest")."""
    w = np.sqrt(w2)
    zeta = np.sum(phi * np.asarray(system.C @ phi), axis=0) / (2 * w)
    # the upper root: complex below critical damping, real (not oscillatory) above it
    lam = -zeta * w + w * np.sqrt((zeta**2 - 1).astype(complex))
    fd = np.where(oscillatory(lam), lam.imag, np.inf)
    keep = np.argsort(fd, kind="stable")[:n]
    return 0 if keep.size < n or not np.all(np.isfinite(fd[keep])) else int(keep.max()) + 1


#: Above this many dofs a dense system's damped frequencies are found by ARPACK
#: (shift-invert about 0) rather than by LAPACK on its whole first-order form.
DENSE_ARPACK_DOFS = 60


def _dense_damped(system: SecondOrderSystem, speed: float, n: int) -> NDArray[np.complex128]:
    k = system.n_dofs
    A = system.state_matrices(speed)[0]
    lam = None
    if k > DENSE_ARPACK_DOFS:
        n_ev = min(2 * k - 2, 2 * n + 8)
        try:
            lam = spla.eigs(A, k=n_ev, sigma=0.0, which="LM", return_eigenvectors=False)
        except spla.ArpackNoConvergence:
            lam = None
        if lam is not None and np.count_nonzero(oscillatory(lam)) < n:
            lam = None
    if lam is None:
        lam = np.linalg.eigvals(A)
    return np.asarray(lam, dtype=complex)


def frequencies_at(red: SecondOrderSystem, speeds: FloatArray, n: int) -> FloatArray:
    """:func:`damped_frequencies` of a candidate's frequency model (``M = I``) at every one
    of ``speeds`` (len(speeds), n): LAPACK on its first-order forms at once (the same
    matrices :meth:`SecondOrderSystem.state_matrices` makes, ``M^-1 = I`` exactly), at
    any size: ARPACK's eigenvalues nearest 0 (:func:`damped_frequencies` above
    :data:`DENSE_ARPACK_DOFS`) miss a nearly overdamped mode whose damped frequency is
    among the lowest (docs/fe.md, "Nearly overdamped modes among the lowest"); else one
    call per speed."""
    m = red.n_dofs
    if not np.array_equal(red.M, np.eye(m)):
        return np.array([damped_frequencies(red, s, n) for s in speeds])
    A = np.zeros((speeds.size, 2 * m, 2 * m))
    A[:, :m, m:] = np.eye(m)
    A[:, m:, :m] = -red.K
    A[:, m:, m:] = -(red.C[None] + speeds[:, None, None] * red.G1[None])
    out = np.empty((speeds.size, n))
    for j, lam in enumerate(np.linalg.eigvals(A)):
        f = np.sort(lam.imag[oscillatory(lam)]) / (2 * np.pi)
        if f.size < n:
            raise InputError(f"{red.name}: only {f.size} oscillatory modes, {n} requested")
        out[j] = f[:n]
    return out


def reference_frequencies(system: SecondOrderSystem, speed: float, n: int, *,
                          stiffness: Stiffness | None = None
                          ) -> tuple[FloatArray, FloatArray | None]:
    """:func:`damped_frequencies` of ``system`` at ``speed`` and, for a sparse (full FE)
    system solved by ARPACK, the same frequencies refined: each eigenvalue re-evaluated
    from its eigenvector in the unfactored matrices
    (:func:`~wheeliso.models.sparse_linalg.rayleigh_functional`); ``None`` where
    :func:`damped_frequencies` does not use ARPACK (a dense or small system, or strong
    damping). ARPACK's eigenvalues are the same with or without its eigenvectors (to
    2e-16 on the paper's platform)."""
    if not system.is_sparse or 2 * n + 8 >= 2 * system.n_dofs - 1:
        return damped_frequencies(system, speed, n, stiffness=stiffness), None
    factor = stiffness.factor if stiffness is not None else None
    factor = _positive_definite(system) if factor is None else factor
    D = system.C + speed * system.G1
    try:
        lam, X = lowest_damped_eigenvalues(system.M, D, factor, 2 * n + 8, vectors=True)
    except spla.ArpackNoConvergence:
        lam, X = np.zeros(0, dtype=complex), None
    except spla.ArpackError:  # its eigenvector step (dneupd: a Schur form not reordered)
        return damped_frequencies(system, speed, n, stiffness=stiffness), None
    keep = np.flatnonzero(oscillatory(lam))
    if keep.size < n or X is None:  # strong damping: the reduced stand-in
        return damped_frequencies(system, speed, n, stiffness=stiffness), None
    keep = keep[np.argsort(lam.imag[keep], kind="stable")][:n]
    p = rayleigh_functional(system.M, D, system.K, lam[keep], X[:, keep])
    return np.asarray(lam.imag[keep] / (2 * np.pi)), np.asarray(p.imag / (2 * np.pi))


#: Blocks of residual vectors in the space the projected reference is solved on: its
#: frequencies with this many blocks and with one fewer (the largest candidate's space,
#: which carries 2) give its own error; where that exceeds :data:`REFERENCE_RTOL` (the
#: largest candidate then off by as much), ARPACK's reference is taken.
REFERENCE_BLOCKS = 3

#: Modes of the projected reference's space (at least ``2 n + 2`` for ``n`` frequencies
#: compared): on the paper's platform 12 to 40 modes give the same frequencies to 2e-11
#: (the truncated ones are in the blocks' series); where that space does not converge,
#: all the mode set's modes are taken.
REFERENCE_MODES = 16

#: The projected reference stands where its frequencies' change with its last block, and
#: each eigenpair's backward error in the full matrices unless that is round-off
#: (:data:`ROUNDING_FACTOR`), are at most this, relative; elsewhere ARPACK's reference
#: does (:func:`reference_frequencies`).
REFERENCE_RTOL = 1e-7

#: Most vectors of the projected reference's space (its dense first-order form is twice
#: as large); a model with more load patterns gets ARPACK's reference.
REFERENCE_MAX_VECTORS = 240


def projected_reference(system: SecondOrderSystem, phi: FloatArray,
                        blocks: Sequence[FloatArray], speeds: FloatArray, n: int
                        ) -> tuple[FloatArray, FloatArray] | None:
    """The ``n`` lowest damped frequencies [Hz] of the full (sparse) ``system`` at each of
    ``speeds`` and their own relative error (len(speeds), n), by Rayleigh-Ritz on the
    modes ``phi`` and the ``blocks`` of residual vectors of the loads against them
    (:func:`~wheeliso.models.basis_vectors.residual_blocks`, :data:`REFERENCE_BLOCKS`
    of them); ``None`` where that space does not hold the eigenvectors to
    :data:`REFERENCE_RTOL`.

    Why it holds them: an eigenvector ``x`` of ``lambda^2 M + lambda D + K`` with
    ``D = C0 + P`` (``C0`` diagonal in the modes, Rayleigh damping; ``P`` the
    gyroscopic and non-proportional damping terms, whose columns are load patterns)
    solves ``(lambda^2 M + lambda C0 + K) x = -lambda P x``: it is the response of the
    proportionally damped structure to forces of the load patterns, the modes' part plus
    the truncated modes' series in ``K^-1 M``, which the blocks are, converging by
    ``(omega / omega_{N+1})^2`` per block. The Ritz values use the matrices unfactored
    (products only): no solve's round-off enters them, unlike ARPACK's through ``K^-1``
    (docs/fe.md "The floor of the basis check"). The own error is the frequencies'
    change with the last block: the round-off of the products is shared with the
    candidates, which are Ritz values on the same modes. ``None`` (ARPACK's reference
    instead) where that change exceeds :data:`REFERENCE_RTOL`, or where a Ritz pair's
    backward error ``|Q(theta) x| / (|theta|^2 |M x| + |theta| |D x| + |K x|)`` in the
    full matrices, at the largest of ``speeds`` (the gyroscopic term largest), exceeds
    both it and :data:`ROUNDING_FACTOR` times the round-off of its products (a damping
    outside the load patterns leaves the blocks converged but the pairs' residuals far
    above round-off), or the space exceeds :data:`REFERENCE_MAX_VECTORS`."""
    ends = list(np.cumsum([phi.shape[1]] + [b.shape[1] for b in blocks]))
    if len(ends) < 3 or ends[-1] > REFERENCE_MAX_VECTORS:
        return None
    against = [np.asarray(phi, dtype=float), *blocks]
    E = np.hstack(against)
    mats = (system.M, system.K, system.C, system.G1)
    P = [E.T @ np.asarray(A @ E) for A in mats]
    absolute = tuple(abs(A) for A in mats)
    ref, own = np.empty((len(speeds), n)), np.empty((len(speeds), n))
    speeds = np.asarray(speeds, dtype=float)
    top = int(np.argmax(np.abs(speeds))) if speeds.size else -1
    for i, w in enumerate(speeds):
        coarse = _ritz(P, ends[-2], w, n, vectors=False)
        fine = _ritz(P, ends[-1], w, n, vectors=i == top)
        if coarse is None or fine is None:
            return None
        lam, y = fine
        if y is not None:  # the pairs' residuals where the gyroscopic term is largest
            res, rounding = _backward_error(absolute, mats, E, w, lam, y)
            if np.any(res > np.maximum(REFERENCE_RTOL, ROUNDING_FACTOR * rounding)):
                log.info("%s: the projected reference's eigenpairs are off by up to %.2g "
                         "(backward error); not taken", system.name, float(res.max()))
                return None
        ref[i] = lam.imag / (2 * np.pi)
        own[i] = np.abs(lam.imag - coarse[0].imag) / lam.imag
        if np.any(own[i] > REFERENCE_RTOL):
            log.info("%s: the projected reference on %d vectors moved by %.2g with its "
                     "last block; not taken", system.name, ends[-1], float(own[i].max()))
            return None
    return ref, own


#: A Ritz pair whose backward error is within this factor of the round-off of the
#: products that compute it (``eps |A| |x|``) is as exact as the matrices can tell: on the
#: paper's platform up to 340 at 30,702 dofs; a damping outside the load patterns
#: (a random diagonal one) gives 4e6.
ROUNDING_FACTOR = 1e4


def _backward_error(absolute: tuple[Any, ...], mats: tuple[Any, ...], E: FloatArray,
                    speed: float, lam: NDArray[np.complex128], y: NDArray[np.complex128]
                    ) -> tuple[FloatArray, FloatArray]:
    """Each Ritz pair's (``lam``, ``E y``) backward error in the full matrices ``mats``
    ``(M, K, C, G1)`` (``absolute``: their entries' moduli) and the round-off level of that
    error, relative as it is."""
    x = _times(E, y)
    MX, KX, CX, GX = (np.asarray(A @ x) for A in mats)
    DX = CX + speed * GX
    a = np.abs(lam)
    nrm = np.linalg.norm
    scale = a**2 * nrm(MX, axis=0) + a * nrm(DX, axis=0) + nrm(KX, axis=0)
    res = nrm(lam**2 * MX + lam * DX + KX, axis=0) / scale
    ax = np.abs(x)
    M, K, C, G = absolute
    bound = (a**2 * nrm(M @ ax, axis=0) + a * nrm(C @ ax + abs(speed) * (G @ ax), axis=0)
             + nrm(K @ ax, axis=0))
    return np.asarray(res), np.asarray(np.finfo(float).eps * bound / scale)


def _times(A: FloatArray, y: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``A @ y`` for a real ``A`` (tall) and a complex ``y``, without a complex copy of ``A``."""
    return np.asarray(A @ y.real + 1j * (A @ y.imag))


def _ritz(P: list[FloatArray], m: int, speed: float, n: int, *, vectors: bool = True
          ) -> tuple[NDArray[np.complex128], NDArray[np.complex128] | None] | None:
    """The ``n`` lowest oscillatory Ritz values on the first ``m`` vectors of the
    projected ``P = (M, K, C, G1)`` at ``speed`` and (``vectors``) their coefficient
    vectors (m, n); None with fewer oscillatory ones."""
    Mr, Kr, Cr, Gr = (A[:m, :m] for A in P)
    Minv = np.linalg.inv(0.5 * (Mr + Mr.T))
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-Minv @ (0.5 * (Kr + Kr.T)), -Minv @ (Cr + speed * 0.5 * (Gr - Gr.T))]])
    lam, Z = np.linalg.eig(A) if vectors else (np.linalg.eigvals(A), None)
    keep = np.flatnonzero(oscillatory(lam))
    if keep.size < n:
        return None
    keep = keep[np.argsort(lam.imag[keep], kind="stable")][:n]
    return np.asarray(lam[keep]), None if Z is None else np.asarray(Z[:m, keep])


def mode_set_reference(modes: ModeSet, speeds: FloatArray, n: int
                       ) -> tuple[FloatArray, FloatArray | None]:
    """The reference of :func:`~wheeliso.models.modal_basis.modal_convergence`: the full
    model's ``n`` lowest damped frequencies at ``speeds`` and their own error (None where
    not estimated), a sparse system's projected on its lowest :data:`REFERENCE_MODES`
    modes (at least ``2 n + 2``, and every one up to a nearly overdamped mode among the
    ``n`` lowest) and their residual vectors (:func:`projected_reference`), failing that
    on all the mode set's, else :func:`reference_frequencies` (ARPACK, refined)."""
    system, m = modes.system, modes.phi.shape[1]
    need = modes_of_the_lowest(system, modes.w2, modes.phi, n)  # a high mode among them
    for k in dict.fromkeys((min(max(REFERENCE_MODES, 2 * n + 2, need), m), m)):
        if not system.is_sparse or k + REFERENCE_BLOCKS * modes.static().shape[1] > (
                REFERENCE_MAX_VECTORS):
            break
        blocks = modes.blocks(REFERENCE_BLOCKS) if k == m else modes.blocks_on(
            k, REFERENCE_BLOCKS)
        got = projected_reference(system, modes.phi[:, :k], blocks, speeds, n)
        if got is not None:
            return got
    solved = [reference_frequencies(system, s, n, stiffness=modes.stiffness) for s in speeds]
    ref = np.array([f for f, _ in solved])
    if any(r is None for _, r in solved):
        return ref, None
    return ref, np.abs(ref - np.array([r for _, r in solved])) / ref


@dataclass(frozen=True, eq=False)
class ModalConvergence:
    """Relative error of reduced-model frequencies against the full model.

    Attributes
    ----------
    n_modes : tuple of int
        Basis sizes tried.
    speeds : ndarray
        Spin speeds [rad/s].
    reference_hz : ndarray, shape (len(speeds), n_compare)
        Full-model damped frequencies [Hz].
    errors : ndarray, shape (len(n_modes), len(speeds))
        Largest relative error over the ``n_compare`` lowest frequencies.
    floor : ndarray, shape (len(speeds), n_compare), or None
        The reference's own relative error, estimated for a sparse (full FE) system:
        that of the projected reference (:func:`projected_reference`) or, for ARPACK's,
        ``|f_ref - f_refined| / f_ref``, ``f_refined`` the frequencies of the full
        model's eigenvectors re-evaluated in its unfactored matrices
        (:func:`reference_frequencies`; docs/fe.md "The floor of the basis check").
    beyond_floor : ndarray, shape (len(n_modes), len(speeds)), or None
        With ``floor``: the largest of each size's errors less :data:`FLOOR_FACTOR`
        times the floor of its frequency (what is left once the reference's own error
        is allowed for).
    """

    n_modes: tuple[int, ...]
    speeds: FloatArray
    reference_hz: FloatArray
    errors: FloatArray
    floor: FloatArray | None = None
    beyond_floor: FloatArray | None = None

    def max_error(self) -> FloatArray:
        """Worst relative error over the speeds, one per basis size."""
        return np.asarray(self.errors.max(axis=1))

    def at_floor(self, tol: float) -> NDArray[np.bool_]:
        """Per size: above ``tol`` against the reference, within it once the reference's
        own error is allowed for: converged to the solver's accuracy (False without a
        floor)."""
        if self.beyond_floor is None:
            return np.zeros(len(self.n_modes), dtype=bool)
        return np.asarray((self.max_error() > tol) & (self.beyond_floor.max(axis=1) <= tol))


#: The reference's own error is allowed for as this many times its estimate, the floor
#: (``|f_ref - f_refined|``): a reduced model within ``tol`` of the exact frequency is
#: within ``tol + |f_ref - f_exact|`` of the reference, and the estimate may be off by
#: its own size (the refined frequency's error, of second order where the modes are
#: apart, up to the spread of a cluster where they are not).
FLOOR_FACTOR = 2.0
