"""Modal reduction of a :class:`SecondOrderSystem` and the choice of its size.

The basis is the ``n_modes`` lowest undamped, non-rotating modes, mass-normalised
(``Phi^T M Phi = I``), augmented by default with the residual vectors of the loads
(modal truncation augmentation, docs/fe.md "Static correction"): the static response
``K^-1 F`` to the inputs and the gyroscopic forces and its first mass-weighted iterate
``K^-1 M K^-1 F``, M-orthogonalised against the modes and diagonalised within their span.
Every matrix and map is projected (``q = Phi eta``). The truncated modes' static
(residual-flexibility) contribution is then in the reduced model itself, so every
response computed on it (sweeps, harmonic tables, spectra, run-ups) carries the
correction. Gyroscopic coupling and damping are carried in the projected ``G1`` and
``C``, so the reduced model's complex (gyroscopic) eigenvalues converge to the full
model's as modes are added; use :func:`modal_convergence` / :func:`choose_n_modes` to pick
the size for a stated tolerance. A 1000-speed Campbell diagram of the FE platform runs on
such a basis in well under 1 s.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.models.sparse_linalg import (
    SPDFactor,
    factorize_spd,
    lowest_damped_eigenvalues,
    lowest_modes,
)
from wheeliso.models.system import ModalBasis, SecondOrderSystem

FloatArray = NDArray[np.float64]

log = logging.getLogger("wheeliso.models.modal_basis")

__all__ = [
    "RESIDUAL_BLOCKS",
    "Stiffness",
    "factorize_stiffness",
    "load_shapes",
    "residual_vectors",
    "undamped_modes",
    "modal_reduction",
    "project_onto_basis",
    "corrected_projection",
    "ModeSet",
    "mode_set",
    "oscillatory",
    "damped_frequencies",
    "ModalConvergence",
    "modal_convergence",
    "choose_n_modes",
]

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
    dampers act on)."""
    G = system.G1
    used = np.flatnonzero(np.asarray(abs(G).sum(axis=0)).reshape(-1) > 0)
    cols = G[:, used]
    Gc = cols.toarray() if hasattr(cols, "toarray") else np.asarray(cols)
    shapes = [np.asarray(system.B, dtype=float), np.asarray(Gc, dtype=float)]
    if system.wheel_map is not None:
        shapes.append(np.asarray(system.wheel_map, dtype=float).T)
    if system.fe is not None and system.fe.viscous_pattern is not None:
        shapes.append(np.asarray(system.fe.viscous_pattern, dtype=float))
    return np.hstack(shapes)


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
    blocks: int = RESIDUAL_BLOCKS,
) -> tuple[FloatArray, FloatArray]:
    """The residual vectors of the loads (:func:`load_shapes`) outside the modes ``phi``.

    Block 1 is ``K^-1 F`` with the modes projected out (M-orthogonally), block ``k + 1``
    is ``K^-1 M`` applied to block ``k``, projected likewise: the Krylov sequence of the
    residual flexibility ``R = K^-1 - Phi Lambda^-1 Phi^T``. The vectors are
    M-orthonormal, M- and K-orthogonal to ``phi`` and diagonalise ``K`` within their
    span; returns their Ritz ``omega^2`` (ascending) and the vectors (n, r).
    ``stiffness``: the factorisation the modes were solved with (reused, not repeated).
    """
    st = factorize_stiffness(system) if stiffness is None else stiffness
    against = [np.asarray(phi, dtype=float)]
    x = st.solve(load_shapes(system))
    for _ in range(blocks):
        v = _m_orthonormal(system, x, against)
        if v.shape[1] == 0:
            break
        against.append(v)
        x = st.solve(np.asarray(system.M @ v))
    V = np.hstack(against[1:]) if len(against) > 1 else np.zeros((system.n_dofs, 0))
    if V.shape[1] == 0:
        return np.zeros(0), V
    Kr = V.T @ np.asarray(system.K @ V)
    w2, Y = np.linalg.eigh(0.5 * (Kr + Kr.T))
    return np.asarray(w2), np.asarray(V @ Y)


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


def modal_reduction(system: SecondOrderSystem, n_modes: int, *,
                    static_correction: bool = True) -> SecondOrderSystem:
    """Project ``system`` onto its ``n_modes`` lowest undamped modes at rest and (with
    ``static_correction``, the default) the residual vectors of its loads
    (:func:`residual_vectors`: the static correction of the truncated modes).

    Parameters
    ----------
    system : SecondOrderSystem
        Full model; ``M`` positive definite.
    n_modes : int
        Number of retained modes, ``1 <= n_modes <= n_dofs``.

    Returns
    -------
    SecondOrderSystem
        dofs ``"q1" .. "qN"``; ``M = I``, ``K = diag(omega^2)``, ``C``, ``G1``, ``B``,
        ``Cd``, ``Cv``, ``Ca``, ``rotor_map`` and ``wheel_map`` projected. ``basis`` holds the
        mass-normalised ``Phi`` (n, N), the parent's dofs and the modal frequencies; a
        parent's ``fe`` data is carried with its expansion projected (``expansion @ Phi``:
        nodal displacements from modal coordinates). With the correction the residual
        vectors follow the modes (``basis.n_modes`` = ``n_modes``; analyses report the
        modes only, :func:`wheeliso.analysis.modal.modes_stack`). ``K`` is factorised once,
        for the modes and the residual vectors.
    """
    n = system.n_dofs
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or not (
        1 <= n_modes <= n
    ):
        raise InputError(f"n_modes must be an integer in [1, {n}], got {n_modes!r}")
    if not static_correction:
        w2, phi = undamped_modes(system, int(n_modes))
        return project_onto_basis(system, w2, phi)
    st = factorize_stiffness(system)
    w2, phi = undamped_modes(system, int(n_modes), stiffness=st)
    return corrected_projection(system, w2, phi, stiffness=st)


def corrected_projection(system: SecondOrderSystem, w2: FloatArray, phi: FloatArray, *,
                         stiffness: Stiffness | None = None) -> SecondOrderSystem:
    """:func:`project_onto_basis` on the modes ``phi`` (``omega^2`` ``w2``) followed by
    their :func:`residual_vectors` (``stiffness``: the factorisation to reuse)."""
    w2r, V = residual_vectors(system, phi, stiffness=stiffness)
    return project_onto_basis(system, np.concatenate([w2, w2r]), np.hstack([phi, V]),
                              n_modes=phi.shape[1] if V.shape[1] else None)


@dataclass(frozen=True, eq=False)
class ModeSet:
    """The lowest modes of ``system``, solved once, with the factorisation of ``K`` they
    were solved with: every candidate basis of a check is cut from it."""

    system: SecondOrderSystem
    w2: FloatArray
    phi: FloatArray
    stiffness: Stiffness

    def reduction(self, n_modes: int, *, static_correction: bool = True) -> SecondOrderSystem:
        """:func:`modal_reduction` on the ``n_modes`` lowest of these modes."""
        if not 1 <= n_modes <= self.phi.shape[1]:
            raise InputError(f"n_modes must be in [1, {self.phi.shape[1]}], got {n_modes!r}")
        w2, phi = self.w2[:n_modes], self.phi[:, :n_modes]
        if not static_correction:
            return project_onto_basis(self.system, w2, phi)
        return corrected_projection(self.system, w2, phi, stiffness=self.stiffness)


def mode_set(system: SecondOrderSystem, n_modes: int) -> ModeSet:
    """The ``n_modes`` lowest modes of ``system`` and its factorisation (:class:`ModeSet`)."""
    st = factorize_stiffness(system)
    w2, phi = undamped_modes(system, n_modes, stiffness=st)
    return ModeSet(system, w2, phi, st)


def project_onto_basis(
    system: SecondOrderSystem, w2: FloatArray, phi: FloatArray, *,
    n_modes: int | None = None,
) -> SecondOrderSystem:
    """The system in the coordinates of the basis ``phi``: ``q = phi p``.

    ``w2`` are the basis vectors' ``omega^2`` (kept in ``basis.frequencies_hz``);
    ``phi`` need not hold modes only (:func:`wheeliso.control.study.run.control_basis` adds
    static shapes). ``n_modes``: how many leading vectors are modes, the rest residual
    vectors (:attr:`~wheeliso.models.system.ModalBasis.n_modes`).
    """
    size = phi.shape[1]
    K = _project(system.K, phi)
    G1 = _project(system.G1, phi)
    rmap = None if system.rotor_map is None else system.rotor_map @ phi
    basis = ModalBasis(vectors=phi, parent_dofs=system.dofs,
                       frequencies_hz=np.sqrt(w2) / (2 * np.pi), n_modes=n_modes)
    fe = None if system.fe is None else system.fe.projected(phi)
    label = f"{size} modes" if n_modes is None else (
        f"{n_modes} modes + {size - n_modes} residual vectors")
    return SecondOrderSystem.build(
        M=np.eye(size),
        K=0.5 * (K + K.T),
        C=_project(system.C, phi),
        G1=0.5 * (G1 - G1.T),
        dofs=[f"q{i + 1}" for i in range(size)],
        B=phi.T @ system.B,
        inputs=system.inputs,
        Cd=system.Cd @ phi,
        Cv=system.Cv @ phi,
        Ca=system.Ca @ phi,
        outputs=system.outputs,
        rotor_map=rmap,
        wheel_map=None if system.wheel_map is None else system.wheel_map @ phi,
        wheel_stiffness=system.wheel_stiffness,
        name=f"{system.name} [{label}]",
        fe=fe,
        basis=basis,
    )


def _project(A: object, phi: FloatArray) -> FloatArray:
    """``phi^T A phi`` for a dense or sparse ``A`` (never forms a dense ``A``)."""
    return np.asarray(phi.T @ np.asarray(A @ phi))  # type: ignore[operator]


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
    # modal coordinates (M = I, K diagonal) keep the dense first-order form well scaled
    red = modal_reduction(system, size, static_correction=False)
    return np.asarray(np.linalg.eigvals(red.state_matrices(speed)[0]), dtype=complex)


def _dense_damped(system: SecondOrderSystem, speed: float, n: int) -> NDArray[np.complex128]:
    k = system.n_dofs
    A = system.state_matrices(speed)[0]
    lam = None
    if k > 60:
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
    """

    n_modes: tuple[int, ...]
    speeds: FloatArray
    reference_hz: FloatArray
    errors: FloatArray

    def max_error(self) -> FloatArray:
        """Worst relative error over the speeds, one per basis size."""
        return np.asarray(self.errors.max(axis=1))


def modal_convergence(
    system: SecondOrderSystem,
    n_modes: Sequence[int],
    speeds: ArrayLike,
    *,
    n_compare: int = 6,
    static_correction: bool = True,
    modes: ModeSet | None = None,
) -> ModalConvergence:
    """Errors of :func:`modal_reduction` frequencies vs the full gyroscopic solution
    (one factorisation of ``K`` for the reference, the modes and the residual vectors;
    ``modes``: the modes already solved, at least ``max(n_modes)`` of them)."""
    sp = np.atleast_1d(np.asarray(speeds, dtype=float))
    sizes = [int(m) for m in n_modes]
    if not sizes or min(sizes) < 1 or max(sizes) > system.n_dofs:
        raise InputError(f"n_modes must be sizes in [1, {system.n_dofs}], got {list(n_modes)}")
    if modes is None or modes.phi.shape[1] < max(sizes) or modes.system is not system:
        modes = mode_set(system, max(sizes))  # one eigen-solution for every size
    ref = np.array([damped_frequencies(system, s, n_compare, stiffness=modes.stiffness)
                    for s in sp])
    err = np.empty((len(sizes), sp.size))
    for i, nm in enumerate(sizes):
        red = modes.reduction(nm, static_correction=static_correction)
        for j, s in enumerate(sp):
            f = damped_frequencies(red, s, n_compare)
            err[i, j] = np.max(np.abs(f - ref[j]) / ref[j])
    return ModalConvergence(tuple(int(m) for m in n_modes), sp, ref, err)


def choose_n_modes(
    system: SecondOrderSystem,
    *,
    tol: float,
    speeds: ArrayLike,
    n_compare: int = 6,
    candidates: Sequence[int] = (6, 8, 10, 12, 16, 20, 30, 40),
) -> int:
    """Smallest basis size in ``candidates`` whose frequency error is ``<= tol`` at all
    ``speeds`` (relative, over the ``n_compare`` lowest damped frequencies)."""
    return select_basis(system, tol=tol, speeds=speeds, n_compare=n_compare,
                        candidates=candidates)[0]


def select_basis(
    system: SecondOrderSystem,
    *,
    tol: float,
    speeds: ArrayLike,
    n_compare: int = 6,
    candidates: Sequence[int] = (6, 8, 10, 12, 16, 20, 30, 40),
    modes: ModeSet | None = None,
    static_correction: bool = True,
) -> tuple[int, ModalConvergence]:
    """:func:`choose_n_modes` and the convergence check it was chosen by (``modes``: the
    modes already solved, see :func:`modal_convergence`)."""
    if not tol > 0:
        raise InputError(f"tol must be > 0, got {tol!r}")
    usable = [c for c in candidates if n_compare <= c <= system.n_dofs]
    if not usable:
        raise InputError(f"no candidate size in {list(candidates)} fits {system.n_dofs} dofs")
    conv = modal_convergence(system, usable, speeds, n_compare=n_compare, modes=modes,
                             static_correction=static_correction)
    ok = np.flatnonzero(conv.max_error() <= tol)
    if ok.size == 0:
        raise InputError(
            f"tol = {tol:g} not reached with up to {usable[-1]} modes "
            f"(error {conv.max_error()[-1]:.3g}); allow more candidates"
        )
    return usable[int(ok[0])], conv
