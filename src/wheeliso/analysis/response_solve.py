"""The arithmetic under the forced responses: the harmonic solve of a second-order
system, the forcing of a group of harmonics, rotating components, and the names and
phases of the response columns (:mod:`wheeliso.analysis.response` re-exports the
public ones)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from wheeliso.disturbance import Harmonic
from wheeliso.errors import InputError
from wheeliso.models.modal_block import ModalBlock
from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.models.sparse_linalg import Matrix, is_sparse
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Speeds per batched dense solve, at least (bounds memory, drives progress); a small
#: system takes up to :data:`CHUNK_ENTRIES` entries of ``Z`` per batch (2000 speeds of a
#: 6-dof model).
CHUNK = 500
CHUNK_ENTRIES = 72_000

#: An entry of a modal block's diagonal dynamic stiffness at most this fraction of its
#: terms' size sends its frequency to the dense solve: dividing by it would lose
#: ``-log10(BLOCK_RTOL)`` digits (:func:`_block_solve`).
BLOCK_RTOL = 1e-6

#: Most entries of one batch of ``Q^T D^-1`` in :func:`_block_solve` (64 MB complex), and
#: of the outer products of ``Q``'s rows it uses where they fit (32 MB).
BLOCK_ELEMENTS = 4_000_000


def rotating_components(
    cx: ArrayLike, cy: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Forward and backward rotating amplitudes of a planar harmonic vector.

    For ``vx = Re(cx e^{i w t})``, ``vy = Re(cy e^{i w t})``, the vector
    ``vx + i vy = a+ e^{i w t} + a- e^{-i w t}`` with ``|a+| = |cx + i cy| / 2`` and
    ``|a-| = |cx - i cy| / 2`` (for ``w > 0``; a+ turns counter-clockwise about +z).
    Its magnitude oscillates between ``| |a+| - |a-| |`` and ``|a+| + |a-|``.
    """
    x = np.asarray(cx, dtype=complex)
    y = np.asarray(cy, dtype=complex)
    return np.abs(x + 1j * y) / 2, np.abs(x - 1j * y) / 2


def _index(name: str, names: tuple[str, ...], kind: str) -> int:
    if name not in names:
        raise InputError(f"unknown {kind} {name!r}; available: {', '.join(names)}")
    return names.index(name)


def column_name(name: str, *, is_input: bool) -> str:
    """The table column of an input or output, its unit in the name: ``Fx_in_N``,
    ``Tz_in_N_m``, ``Fx_out_N``, ``My_out_N_m`` (an output not at O keeps its name)."""
    if is_input:
        return f"{name}_in_{'N' if name.startswith('F') else 'N_m'}"
    if name in OUTPUT_NAMES:
        return output_channel(name).key
    return name


def phase_deg(phasors: ArrayLike) -> FloatArray:
    """Phase of ``y(t) = Re(Y e^{i w t})`` in degrees, ``(-180, 180]`` (0 where ``Y = 0``):
    ``y(t) = |Y| cos(w t + phase)``, with ``t = 0`` the wheel's reference angle."""
    return np.asarray(np.degrees(np.angle(np.asarray(phasors, dtype=complex))), dtype=float)


def _forcing(system: SecondOrderSystem, group: list[Harmonic], n: int) -> ComplexArray:
    """Input matrix (N, m) of harmonics sharing one frequency, written at ``+|h| W``."""
    F = np.zeros((n, system.n_inputs), dtype=complex)
    for h in group:
        for name, v in h.phasors.items():
            if v.shape != (n,):
                raise InputError(f"harmonic {h.order:g}: phasors of {name!r} have shape "
                                 f"{v.shape}, expected ({n},) for {n} speeds")
            # Re(F e^{-i w t}) = Re(conj(F) e^{i w t})
            F[:, system.input_index(name)] += v if h.order > 0 else np.conj(v)
    return F


def modulus_ratios(system: SecondOrderSystem, om: ArrayLike) -> ComplexArray:
    """``r_j = E_j*(f) / E_ref_j`` of each of ``system.moduli`` at the excitation
    frequencies ``om`` [rad/s], shape (J, N): the material at ``f = |om| / 2 pi`` [Hz],
    conjugated where ``om < 0`` (a real system's response at ``-w`` is the conjugate of
    its response at ``+w``, so ``K(-f) = conj K(f)``)."""
    o = np.atleast_1d(np.asarray(om, dtype=float))
    out = np.empty((len(system.moduli), o.size), dtype=complex)
    for j, t in enumerate(system.moduli):  # one vectorised call per material
        r = t.modulus.ratio(np.abs(o) / (2 * np.pi))
        out[j] = np.where(o < 0, np.conj(r), r)
    return out


def dynamic_stiffness(system: SecondOrderSystem, speed: float, om: float) -> Matrix:
    """``K(f) + i w (C + W G1) - w^2 M`` at spin ``speed`` and excitation ``om`` [rad/s]
    (``K(f)`` of :attr:`~wheeliso.models.system.SecondOrderSystem.moduli`, ``f = w / 2 pi``);
    sparse on a sparse system."""
    w = float(om)
    Z = system.K + 1j * w * (system.C + float(speed) * system.G1) - w**2 * system.M
    for t, r in zip(system.moduli, modulus_ratios(system, [w])[:, 0], strict=True):
        Z = Z + (r - 1.0) * t.K
    return Z


def output_map(system: SecondOrderSystem, om: float) -> ComplexArray:
    """``Cd(f) + i w Cv - w^2 Ca`` (p, n) at ``om`` [rad/s], with the moduli's output terms."""
    w = float(om)
    Y = np.asarray(system.Cd + 1j * w * system.Cv - w**2 * system.Ca, dtype=complex)
    for t, r in zip(system.moduli, modulus_ratios(system, [w])[:, 0], strict=True):
        if t.Cd is not None:
            Y = Y + (r - 1.0) * t.Cd
    return Y


def harmonic_solve(system: SecondOrderSystem, w: FloatArray, om: FloatArray, F: ComplexArray,
                   progress: Callable[[int], None] | None) -> tuple[ComplexArray, ComplexArray]:
    """The dof and output phasors ``(X, Y)`` of ``system`` under input phasors ``F`` at
    spin speeds ``w`` and excitation frequencies ``om`` [rad/s] (checked already):
    ``(K(f) + i om (C + w G1) - om^2 M) X = B F``, ``Y = (Cd(f) + i om Cv - om^2 Ca) X``,
    ``f = om / 2 pi``; a sparse system one complex solve per speed, a dense one in batches
    of :data:`CHUNK`, one with a
    :attr:`~wheeliso.models.system.SecondOrderSystem.modal_block` through its modes'
    diagonal (:func:`_block_solve`, exact). ``K(f) = K``, ``Cd(f) = Cd`` for an elastic
    system; with :attr:`~wheeliso.models.system.SecondOrderSystem.moduli`, each term adds
    ``(r_j(f) - 1) K_j`` (and ``(r_j - 1) Cd_j``) at every frequency exactly
    (:func:`modulus_ratios`, evaluated once per material over all frequencies)."""
    R = modulus_ratios(system, om) - 1.0  # (J, N), empty for an elastic system
    X = np.empty((w.size, system.n_dofs), dtype=complex)
    if system.is_sparse:  # a full FE system: one sparse complex solve per speed
        for i in range(w.size):
            Zi = (system.K + 1j * om[i] * (system.C + w[i] * system.G1)
                  - om[i] ** 2 * system.M)
            for t, r in zip(system.moduli, R[:, i], strict=True):
                Zi = Zi + r * t.K
            X[i] = spla.spsolve(sp.csc_array(Zi, dtype=complex), system.B @ F[i])
        if progress is not None:
            progress(w.size)
    elif system.modal_block is not None:
        _block_solve(system, system.modal_block, (w, om, F, R), X, progress)
    else:
        _dense_solve(system, (w, om, F, R), X, np.arange(w.size), progress)
    return X, _outputs_with_moduli(system, om, X, R)


def dense_outputs(system: SecondOrderSystem, w: FloatArray, om: FloatArray,
                  forcings: list[ComplexArray]) -> list[ComplexArray]:
    """The output phasors ``Y`` of the dense ``system`` under each of ``forcings`` (input
    phasors, (N, m) each) at spin speeds ``w`` and excitation frequencies ``om`` [rad/s]:
    :func:`harmonic_solve`'s equations and operations, one batched LU per frequency for
    every forcing at once (the loads as the columns of one right-hand side)."""
    return [Y for _, Y in dense_solves(system, w, om, forcings)]


def dense_solves(system: SecondOrderSystem, w: FloatArray, om: FloatArray,
                 forcings: list[ComplexArray]) -> list[tuple[ComplexArray, ComplexArray]]:
    """:func:`dense_outputs` with the dof phasors: ``(X, Y)`` of each of ``forcings``, as
    :func:`harmonic_solve` gives them."""
    R = modulus_ratios(system, om) - 1.0
    rhs = np.stack([_mapped(system, F) for F in forcings], axis=-1)  # (N, n, k)
    X = np.empty((w.size, system.n_dofs, len(forcings)), dtype=complex)
    _dense_columns(system, (w, om, R), rhs, X, np.arange(w.size), None)
    out = []
    for j in range(len(forcings)):
        Xj = np.ascontiguousarray(X[:, :, j])
        out.append((Xj, _outputs_with_moduli(system, om, Xj, R)))
    return out


def _outputs_with_moduli(system: SecondOrderSystem, om: FloatArray, X: ComplexArray,
                         R: ComplexArray) -> ComplexArray:
    """:func:`_outputs` plus each material's output term ``(r_j(f) - 1) X Cd_j^T``
    (``R``: :func:`modulus_ratios` less 1)."""
    Y = _outputs(system, om, X)
    for t, r in zip(system.moduli, R, strict=True):
        if t.Cd is not None:
            Y = Y + r[:, None] * (X @ np.asarray(t.Cd).T)
    return Y


_Load = tuple[FloatArray, FloatArray, ComplexArray, ComplexArray]  # w, om, F, R


def _any(a: Matrix) -> bool:
    """Whether ``a`` (dense or sparse) has a non-zero entry."""
    return bool(a.any() if isinstance(a, np.ndarray) else a.count_nonzero())


def _outputs(system: SecondOrderSystem, om: FloatArray, X: ComplexArray) -> ComplexArray:
    """``Y = X Cd^T + i om X Cv^T - om^2 X Ca^T`` (N, p), the terms of an all-zero map
    left out (they add exact zeros)."""
    Y = np.asarray(X @ system.Cd.T, dtype=complex)
    if _any(system.Cv):
        V = np.asarray(X @ system.Cv.T, dtype=complex)
        V *= (1j * om)[:, None]
        Y += V
    if _any(system.Ca):
        A = np.asarray(X @ system.Ca.T, dtype=complex)
        A *= (om * om)[:, None]
        Y -= A
    return Y


def _stiffness_basis(system: SecondOrderSystem) -> FloatArray:
    """The rows ``K, C, G1, M`` of a dense system, each flattened into the real (``K``,
    ``M``) or imaginary (``C``, ``G1``) slots of a complex ``n x n`` matrix: the
    ``(4, 2 n^2)`` right factor of :func:`_stiffness_stack`."""
    n = system.n_dofs
    basis = np.zeros((4, n * n, 2))
    basis[0, :, 0], basis[3, :, 0] = np.ravel(system.K), np.ravel(system.M)
    basis[1, :, 1], basis[2, :, 1] = np.ravel(system.C), np.ravel(system.G1)
    return basis.reshape(4, -1)


def _stiffness_stack(basis: FloatArray, n: int, w: FloatArray, om: FloatArray
                     ) -> ComplexArray:
    """``K + i om (C + w G1) - om^2 M`` (N, n, n) at spin speeds ``w`` and excitation
    frequencies ``om``: one real product of the coefficients ``(1, om, om w, -om^2)``
    with :func:`_stiffness_basis`, written straight into the real and imaginary parts of
    the result (no temporaries of its size)."""
    coef = np.empty((w.size, 4))
    coef[:, 0], coef[:, 1] = 1.0, om
    np.multiply(om, w, out=coef[:, 2])
    np.multiply(om, om, out=coef[:, 3])
    np.negative(coef[:, 3], out=coef[:, 3])
    Z = np.empty((w.size, n, n), dtype=complex)
    np.matmul(coef, basis, out=Z.reshape(w.size, -1).view(np.float64))
    return Z


def _dense_solve(system: SecondOrderSystem, load: _Load, X: ComplexArray,
                 rows: NDArray[np.int64], progress: Callable[[int], None] | None) -> None:
    """``X[rows]`` of a dense system, one batched LU of the ``n x n`` dynamic stiffness per
    frequency, :data:`CHUNK` frequencies or more at a time (``rows`` increasing)."""
    w, om, F, R = load
    loads = F if rows.size == w.size else F[rows]
    _dense_columns(system, (w, om, R), _mapped(system, loads)[:, :, None], X[:, :, None],
                   rows, progress)


def _mapped(system: SecondOrderSystem, F: ComplexArray) -> ComplexArray:
    """The loads ``B F`` (N, n) of input phasors ``F`` (N, m); ``F`` itself where ``B`` is
    the identity (the reduced model), exactly."""
    B = system.B
    identity = (isinstance(B, np.ndarray) and B.shape[0] == B.shape[1]
                and np.array_equal(B, np.eye(B.shape[0])))
    return F if identity else F @ B.T


def _dense_columns(system: SecondOrderSystem, load: tuple[FloatArray, FloatArray, ComplexArray],
                   rhs: ComplexArray, X: ComplexArray, rows: NDArray[np.int64],
                   progress: Callable[[int], None] | None) -> None:
    """``X[rows]`` (rows, n, k) of a dense system under the right-hand sides ``rhs``
    (``rows.size``, n, k), one batched LU per frequency for the ``k`` columns;
    ``load``: spin speeds, excitation frequencies and :func:`modulus_ratios` less 1."""
    w, om, R = load
    terms = [np.asarray(t.K.toarray() if is_sparse(t.K) else t.K, dtype=float)[None]
             for t in system.moduli]
    basis = _stiffness_basis(system)
    every = rows.size == w.size  # all rows: slices, no gathers
    chunk = max(CHUNK, CHUNK_ENTRIES // system.n_dofs**2)
    for start in range(0, rows.size, chunk):
        part = slice(start, min(start + chunk, rows.size))
        sl = part if every else rows[part]
        Z = _stiffness_stack(basis, system.n_dofs, w[sl], om[sl])
        for Kj, r in zip(terms, R[:, sl], strict=True):  # per material, batched
            Z += r[:, None, None] * Kj
        X[sl] = np.linalg.solve(Z, rhs[part])
        if progress is not None:
            progress(part.stop - part.start)


def _block_solve(system: SecondOrderSystem, block: ModalBlock, load: _Load, X: ComplexArray,
                 progress: Callable[[int], None] | None) -> None:
    """``X`` of a system with a modal block (:mod:`wheeliso.models.modal_block`), exact:
    with ``Z = L^T Z_c L + blockdiag(0, D)``, ``Z_c = [[A, B], [C, S]]`` (the core's
    dynamic stiffness, split at ``start``), ``D`` the block's diagonal and ``y = Q^T
    x_2``, ``x_2 = D^-1 (b_2 - Q (C x_1 + S y))``, so that ``[[A, B], [H C, I + H S]]
    [x_1; y] = [b_1; Q^T D^-1 b_2]`` with ``H = Q^T D^-1 Q``: a solve of ``start + r``
    per frequency and O(N r^2) for ``H``. A frequency where an entry of ``D`` nearly
    vanishes (a mode of the block without damping hit within :data:`BLOCK_RTOL`, or a
    rigid mode at 0 Hz) takes the dense path instead."""
    w, om, F, R = load
    d = block.diagonal(om)  # (F, N)
    scale = (np.abs(block.stiffness)[None] + np.abs(om)[:, None] * np.abs(block.damping)[None]
             + om[:, None] ** 2 * np.abs(block.mass)[None])
    near = np.any(np.abs(d) <= BLOCK_RTOL * scale, axis=1)
    if np.any(near):
        _dense_solve(system, load, X, np.flatnonzero(near), progress)
    k, Q = block.start, block.interface
    rows = np.flatnonzero(~near)
    step = max(1, min(CHUNK, BLOCK_ELEMENTS // max(1, Q.size)))
    N, nr = Q.shape  # Q^T D^-1 Q as one product with the outer products q_j q_j^T, if small
    P = None if N * nr**2 > BLOCK_ELEMENTS else (Q[:, :, None] * Q[:, None, :]).reshape(N, -1)
    for start in range(0, rows.size, step):
        sl = rows[start:start + step]
        o = om[sl][:, None, None]
        Z = (block.K[None] + 1j * o * (block.C[None] + w[sl][:, None, None] * block.G1[None])
             - o**2 * block.M[None])
        for Kj, r in zip(block.moduli, R[:, sl], strict=True):
            Z = Z + r[:, None, None] * Kj[None]
        b = F[sl] @ system.B.T  # (f, n)
        Dinv = 1.0 / d[sl]
        H = ((Q.T[None] * Dinv[:, None, :]) @ Q if P is None  # Q^T D^-1 Q, (f, r, r)
             else (Dinv.real @ P + 1j * (Dinv.imag @ P)).reshape(-1, nr, nr))
        A = Z.copy()
        A[:, k:, :] = H @ Z[:, k:, :]
        A[:, k:, k:] += np.eye(nr)
        rhs = np.concatenate([b[:, :k], (b[:, k:] * Dinv) @ Q], axis=1)
        xy = np.linalg.solve(A, rhs[..., None])[..., 0]
        X[sl, :k] = xy[:, :k]
        X[sl, k:] = Dinv * (b[:, k:] - np.einsum("frc,fc->fr", Z[:, k:, :], xy) @ Q.T)
        if progress is not None:
            progress(sl.size)
