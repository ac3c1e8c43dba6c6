"""Sparse linear algebra of full FE systems: one factorisation, shift-invert eigen-solves.

A full FE :class:`~wheeliso.models.system.SecondOrderSystem` carries ``scipy.sparse``
``M``, ``C``, ``K`` and ``G1`` (docs/fe.md, "Sparse path"); reduced systems are dense. Every
solve with a full stiffness goes through :func:`factorize_spd`: one sparse LU of the
Jacobi-scaled ``K`` with symmetric (fill-reducing) ordering and diagonal pivots, i.e. an
``L D L^T`` factorisation. It doubles as the positive-definiteness test (Sylvester: a
symmetric matrix is positive definite iff every pivot of such a factorisation is
positive), and the same factor gives the softest direction of the scaled ``K`` in one
block solve (:func:`softest_direction`), which tells a mechanism (zero energy) from a
fine but valid mesh (small pivots, positive energy). The lowest modes come from
ARPACK in shift-invert mode about 0 on QDLDL's factor of the same scaled matrix, whose
solves are 4-8x faster on beam meshes (:func:`lowest_modes`), and the
lowest damped eigenvalues from ARPACK on the inverse of the first-order form, applied with
SuperLU's factor (:func:`lowest_damped_eigenvalues`), so nothing of size ``n x n`` or
``2n x 2n`` is ever dense.

The factorisation is scipy's SuperLU, and QDLDL's for the modes' solves. A CHOLMOD or
PARDISO backend was considered and measured (docs/fe.md): neither installs cleanly.
"""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass
from typing import Any, TypeAlias

import numpy as np
import qdldl
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError

FloatArray = NDArray[np.float64]
#: A system matrix: dense, or ``scipy.sparse`` on a full FE system.
Matrix: TypeAlias = Any

__all__ = [
    "SOFTEST_STARTS",
    "MAX_DENSE_DOFS",
    "Matrix",
    "SPDFactor",
    "is_sparse",
    "as_sparse",
    "to_dense",
    "factorize_spd",
    "lowest_modes",
    "lowest_damped_eigenvalues",
    "rayleigh_functional",
    "softest_direction",
]

#: Start vectors of the softest-direction test of :func:`factorize_spd`: the dofs of this
#: many smallest pivots (a free part has up to six rigid-body motions; a mechanism's zero
#: appears as a pivot at round-off level on a dof of its motion).
SOFTEST_STARTS = 6
#: Unit round-off of IEEE double precision (half the machine epsilon).
UNIT_ROUNDOFF = float(np.finfo(float).eps) / 2
#: Most ARPACK restarts of the damped solve: it bounds the time when clusters of
#: overdamped eigenvalues (strong damping) keep ARPACK from converging at tol 0; the
#: caller then falls back to a reduced basis.
MAX_ARPACK_RESTARTS = 100
#: Krylov vectors beyond the ``k`` wanted of the damped solve (ARPACK's ``ncv = k + this``):
#: for the paper's platform's 22 eigenvalues at 3 check speeds, 0.35 s at 7662 dofs with
#: 32 (0.84 s with 64, 4.4 s with 16), the frequencies within 1e-9 of those with 64.
DAMPED_NCV_EXTRA = 32
#: Most dofs of a sparse (full FE) system turned dense, for the analyses that need its
#: dense first-order form (``state_matrices``, 2n x 2n: the full-model modes and closed
#: loop of the active-control study). The reach of the former dense path: 1902 dofs (16
#: elements per segment) took about a minute, cost ~ dofs^3. Reduce the system first
#: (``modal_reduction``) to go beyond.
MAX_DENSE_DOFS = 2000


def is_sparse(a: object) -> bool:
    """Whether ``a`` is a ``scipy.sparse`` matrix or array."""
    return bool(sp.issparse(a))


def as_sparse(a: ArrayLike | Any) -> Any:
    """``a`` as a CSR sparse array of floats (a copy only if needed)."""
    return sp.csr_array(a, dtype=float)


def to_dense(a: Matrix, *, name: str = "system") -> FloatArray:
    """``a`` as a dense array; a sparse one of more than :data:`MAX_DENSE_DOFS` rows is
    refused with an error naming the bound."""
    if not sp.issparse(a):
        return np.asarray(a, dtype=float)
    if a.shape[0] > MAX_DENSE_DOFS:
        raise InputError(
            f"{name}: {a.shape[0]} dofs is more than MAX_DENSE_DOFS = {MAX_DENSE_DOFS} for a "
            "dense analysis of the full FE model; use its modal reduction "
            "(wheeliso.modal_reduction) or fewer elements per segment"
        )
    return np.asarray(a.toarray(), dtype=float)


@dataclass(frozen=True, eq=False)
class SPDFactor:
    """A sparse ``L D L^T`` factorisation of a symmetric positive definite matrix.

    Attributes
    ----------
    n : int
        Order of the matrix.
    scale : ndarray, shape (n,)
        Jacobi scaling ``s = diag(K)^-1/2``: the factor is of ``S K S``.
    lu : scipy.sparse.linalg.SuperLU
        The factor (symmetric ordering, diagonal pivots).
    """

    n: int
    scale: FloatArray
    lu: Any

    def solve(self, b: ArrayLike) -> NDArray[Any]:
        """``K^-1 b`` for a vector or a block of right-hand sides (real or complex)."""
        rhs = np.asarray(b)
        s = self.scale if rhs.ndim == 1 else self.scale[:, None]
        x = np.ascontiguousarray(s * rhs)
        if np.iscomplexobj(x):  # the factor is real: solve the two parts
            return np.asarray(s * (self.lu.solve(np.ascontiguousarray(x.real))
                                   + 1j * self.lu.solve(np.ascontiguousarray(x.imag))))
        return np.asarray(s * self.lu.solve(x))

    def operator(self) -> spla.LinearOperator:
        """``K^-1`` as a linear operator (the ``OPinv`` of a shift-invert about 0)."""
        return spla.LinearOperator((self.n, self.n), matvec=self.solve, dtype=float)


def _diagonal(K: Any, dofs: tuple[str, ...] | None, what: str) -> FloatArray:
    d = np.asarray(K.diagonal(), dtype=float)
    if d.size and np.any(d <= 0.0):
        worst = _name(dofs, int(np.argmin(d)))
        raise InputError(
            f"{what} is not fully constrained: dof {worst!r} has no stiffness; clamp the "
            "base nodes and link every free part"
        )
    return d


def _name(dofs: tuple[str, ...] | None, i: int) -> str:
    return dofs[i] if dofs is not None and 0 <= i < len(dofs) else f"#{i}"


def factorize_spd(
    K: ArrayLike | Any, dofs: tuple[str, ...] | None = None, *, what: str = "structure"
) -> SPDFactor:
    """Factorise a symmetric stiffness and check that it is positive definite.

    Raises
    ------
    InputError
        One line naming the cause: a dof without stiffness, or a mechanism (a pivot of
        the scaled matrix at or below 0, or one needing a row exchange, or a softest
        direction whose energy is zero to working precision, :func:`softest_direction`:
        rigid-body motion, an unclamped or unlinked part) and the dof it involves.
    """
    Ks = sp.csc_array(K, dtype=float)
    key = _fingerprint(Ks)
    with _LOCK:
        known = _FACTORED.get(key)
    if known is not None:
        return known
    factor = _factorize(Ks, dofs, what)
    with _LOCK:  # threads of one process (a threaded executor) share the store
        while len(_FACTORED) >= KEEP_FACTORS:
            del _FACTORED[next(iter(_FACTORED))]  # the oldest
        _FACTORED[key] = factor
    return factor


#: Factorisations :func:`factorize_spd` keeps, by the content of the matrix: a model's
#: build checks its ``K`` and the modes and solves of the same ``K`` then reuse that
#: factor (one factorisation per design of a study, not two). The most recent only, so
#: at most this many factors stay in memory beyond their use.
KEEP_FACTORS = 2
_FACTORED: dict[bytes, SPDFactor] = {}
_LOCK = threading.Lock()


def _fingerprint(Ks: Any) -> bytes:
    """A digest of a CSC matrix's shape, pattern and values (equal iff the same matrix,
    to the digest's 2^-128)."""
    Ks.sort_indices()
    h = hashlib.blake2b(digest_size=16)
    h.update(np.asarray(Ks.shape, dtype=np.int64).tobytes())
    for a in (Ks.indptr, Ks.indices, Ks.data):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


def _factorize(Ks: Any, dofs: tuple[str, ...] | None, what: str) -> SPDFactor:
    n = int(Ks.shape[0])
    d = _diagonal(Ks, dofs, what)
    s = 1.0 / np.sqrt(d)
    scaled = Ks.copy()  # S K S, S = diag(s), each entry rounded as (s_i K_ij) s_j
    cols = np.repeat(np.arange(n), np.diff(Ks.indptr))
    scaled.data = (s[Ks.indices] * Ks.data) * s[cols]
    try:
        lu = spla.splu(scaled, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError:  # SuperLU: "Factor is exactly singular"
        lu = None
    piv = None if lu is None else np.asarray(lu.U.diagonal())
    if lu is None or piv is None or not np.array_equal(lu.perm_r, lu.perm_c) or not np.all(
            piv > 0.0):
        worst = "?" if piv is None else _name(dofs, _pivot_dof(lu, int(np.argmin(piv))))
        smallest = float("nan") if piv is None else float(piv.min())
        raise InputError(
            f"{what} is not fully constrained (stiffness singular or indefinite: smallest "
            f"scaled pivot {smallest:.3g}); a mechanism involves dof {worst!r}; clamp the "
            "base nodes and link every free part"
        )
    lam, floor, at = softest_direction(scaled, lu, piv)
    if lam <= floor:
        raise InputError(
            f"{what} is not fully constrained (stiffness singular to working precision: "
            f"smallest eigenvalue of the scaled stiffness {lam:.3g} <= its round-off "
            f"{floor:.3g}); a mechanism involves dof {_name(dofs, at)!r}, or the elements are "
            "too short for double precision; clamp the base nodes and link every free part, "
            "or mesh coarser"
        )
    return SPDFactor(n=n, scale=s, lu=lu)


def _pivot_dof(lu: Any, j: int) -> int:
    """The dof (row of the unpermuted matrix) of the factor's ``j``-th pivot
    (``Pr A Pc = L U``: column ``j`` of ``A Pc`` is column ``i`` of ``A`` with
    ``perm_c[i] = j``)."""
    return int(np.flatnonzero(lu.perm_c == j)[0])


def softest_direction(H: Any, lu: Any, piv: FloatArray) -> tuple[float, float, int]:
    """The smallest eigenvalue of a Jacobi-scaled stiffness ``H`` as one step of block
    inverse iteration sees it, the round-off of that value, and the dof moving most.

    The pivots alone cannot tell a mechanism from a fine mesh: a beam mesh's smallest
    genuine pivot falls as elements^-3, while a mechanism's zero pivot comes out at
    round-off that the elimination amplifies (up to 3e-13 on the paper's platform,
    docs/fe.md "Sparse path"). Here ``X = H^-1 E`` (``E``: the unit vectors on the dofs of
    the :data:`SOFTEST_STARTS` smallest pivots, where a mechanism's zero appears), then
    Rayleigh-Ritz of the *unfactored* ``H`` on ``span(X)``: for a mechanism ``X`` is its
    motion to the factor's accuracy ``delta``, and its energy ``x^T H x`` vanishes to
    ``O(delta^2)`` (the first-order error of the factor cancels), leaving the products'
    own round-off. Returns ``(lam, floor, dof)``: the smallest Ritz value of the unit
    vector ``x``, ``floor = u sqrt(m) |x|^T |H| |x|`` (``u`` the unit round-off, ``m`` the
    mean entries per row: the probabilistic error bound of the products, Higham & Mary
    2019) and the dof of ``x``'s largest entry. ``lam <= floor``: ``H`` is singular to
    working precision (a mechanism, or a mesh whose condition number reaches ~1/u).
    ``H``: CSC, ``lu`` its factor, ``piv`` the factor's pivots (``diag U``).
    """
    n = int(H.shape[0])
    if n == 0:  # nothing to move (a condensation that keeps every dof)
        return float("inf"), 0.0, 0
    k = min(SOFTEST_STARTS, n)
    starts = np.argpartition(piv, k - 1)[:k] if k < n else np.arange(n)
    inv = np.argsort(lu.perm_c)  # pivot position -> dof
    E = np.zeros((n, k))
    E[inv[starts], np.arange(k)] = 1.0
    Q, _ = np.linalg.qr(lu.solve(E))
    HQ = H @ Q
    w, V = np.linalg.eigh(0.5 * (Q.T @ HQ + HQ.T @ Q))
    x = Q @ V[:, 0]
    m = H.nnz / max(n, 1)
    ax = np.abs(x)
    absH = sp.csc_array((np.abs(H.data), H.indices, H.indptr), shape=H.shape)
    floor = UNIT_ROUNDOFF * np.sqrt(m) * float(ax @ (absH @ ax))
    return float(w[0]), floor, int(np.argmax(np.abs(x)))


def _start_vector(n: int) -> FloatArray:
    # a fixed start keeps ARPACK's results reproducible to the last digit
    return np.random.default_rng(20121).standard_normal(n)


def lowest_modes(
    K: Any, M: Any, n_modes: int, factor: SPDFactor
) -> tuple[FloatArray, FloatArray]:
    """The ``n_modes`` lowest ``omega^2`` of ``K phi = omega^2 M phi`` and their ``phi``.

    ARPACK shift-invert about 0 (``mu = 1 / omega^2`` of ``K^-1 M``, largest first), so the
    lowest frequencies keep full relative accuracy on meshes whose highest element
    frequencies are many orders above them. ``phi`` is not yet mass-normalised.

    The solves: QDLDL's ``L D L^T`` of the same Jacobi-scaled ``K`` as ``factor`` (whose
    SuperLU factor proved it positive definite), with AMD ordering: one solve 2.1 ms at
    92k dofs against SuperLU's 8-18 ms for the same fill (SuperLU's per-supernode work
    dominates on beam meshes, whose supernodes are one node's 6 dofs), for 124-145 solves.
    ARPACK's own orthogonalisation of 81 Lanczos vectors is the rest; it converges in under
    two Lanczos lengths at ``tol = 0``, even where 12 equal beams put the 40th mode in a
    cluster of 12 spread 1e-6 (``benchmarks/bench_modes.py``). Measured and slower or no
    faster: ``ncv`` 60 or 100, ``tol`` 1e-13 to 1e-8 (the same count of solves within 15
    %), a start in the range of ``K^-1 M``, two runs of 20 modes (each 1.5-1.9 s of the 3-4
    s), a shift at a quarter or half of the 40th ``omega^2`` (124 solves, a second
    factorisation, and an inertia count to prove none is missed), LOBPCG with the factor as
    preconditioner and a block of 52 (21 s at 46k dofs, unconverged). PRIMME 3.2.3: pip
    finds no wheel for Python 3.11 on Linux, only its C sources (over 5 min to build).
    """
    Ms = sp.csr_array(M)
    op = _ldl_operator(K, factor)
    ncv = min(factor.n, max(2 * n_modes + 1, n_modes + 20))
    w2, phi = spla.eigsh(sp.csr_array(K), k=n_modes, M=Ms, sigma=0.0, which="LM",
                         OPinv=op, v0=_start_vector(factor.n), ncv=ncv, tol=0.0)
    order = np.argsort(w2)
    return np.asarray(w2[order]), np.asarray(phi[:, order])


def _ldl_operator(K: Any, factor: SPDFactor) -> spla.LinearOperator:
    """``K^-1`` as a linear operator from QDLDL's factor of ``S K S`` (``S`` the scaling of
    ``factor``, each entry rounded as in :func:`factorize_spd`); ``factor``'s own solves
    where QDLDL meets a zero pivot (its ordering's round-off on a matrix SuperLU found
    positive definite at the edge of working precision)."""
    Kc = sp.csc_array(K, dtype=float)
    s = factor.scale
    cols = np.repeat(np.arange(factor.n), np.diff(Kc.indptr))
    scaled = sp.csc_matrix(((s[Kc.indices] * Kc.data) * s[cols], Kc.indices, Kc.indptr),
                           shape=Kc.shape)
    scaled.sort_indices()
    try:
        ldl = qdldl.Solver(scaled)
    except ValueError:  # QDLDL: "Error in computing numerical factorization"
        return factor.operator()

    def solve(b: NDArray[Any]) -> NDArray[Any]:
        return np.asarray(s * ldl.solve(s * np.ravel(b)))

    return spla.LinearOperator((factor.n, factor.n), matvec=solve, dtype=float)


def lowest_damped_eigenvalues(
    M: Any, D: Any, factor: SPDFactor, k: int, *, vectors: bool = False
) -> Any:
    """The ``k`` eigenvalues of ``M q'' + D q' + K q = 0`` nearest 0 (``K`` in ``factor``).

    ARPACK on the inverse of the first-order form ``X' = A X``, ``X = [q, q']``:
    ``A^-1 [y1, y2] = [-K^-1 (D y1 + M y2), y1]``, one sparse solve per product and no
    ``2n x 2n`` matrix. Raises :class:`scipy.sparse.linalg.ArpackNoConvergence`. With
    ``vectors``: the eigenvalues and their ``q`` parts (n, k).
    """
    n = factor.n
    Mc, Dc = sp.csr_array(M), sp.csr_array(D)

    def inv_a(y: NDArray[Any]) -> NDArray[Any]:
        y = np.asarray(y).reshape(-1)
        y1, y2 = y[:n], y[n:]
        return np.concatenate([-factor.solve(Dc @ y1 + Mc @ y2), y1])

    op = spla.LinearOperator((2 * n, 2 * n), matvec=inv_a, dtype=float)
    # a wide Krylov space: with ARPACK's default (2k + 1) the clustered local modes of fine
    # meshes take up to 40 s to converge at tol 0, with k + 64 about 1 s, k + 32 0.4 s
    ncv = min(2 * n - 1, max(2 * k + 1, k + DAMPED_NCV_EXTRA))
    out = spla.eigs(op, k=k, which="LM", v0=_start_vector(2 * n), tol=0.0, ncv=ncv,
                    maxiter=MAX_ARPACK_RESTARTS, return_eigenvectors=vectors)
    if not vectors:
        return np.asarray(1.0 / out, dtype=complex)
    mu, Z = out
    return np.asarray(1.0 / mu, dtype=complex), np.asarray(Z[:n])


def rayleigh_functional(M: Any, D: Any, K: Any, lam: ArrayLike, X: ArrayLike
                        ) -> NDArray[np.complex128]:
    """Each eigenvalue ``lam[j]`` of ``lam^2 M + lam D + K`` re-evaluated from its vector
    ``X[:, j]`` in the unfactored matrices: the root nearest ``lam[j]`` of
    ``p^2 x^H M x + p x^H D x + x^H K x = 0`` (the quadratic problem's Rayleigh
    functional; products only, no solve).

    An eigenvalue solved through ``K^-1`` carries the solve's error, which grows with the
    condition of ``K`` on fine meshes; the functional of its vector is stationary at an
    eigenvector of a Hermitian problem (undamped, gyroscopic: ``D`` = ``Omega G1``), so
    its error is of second order in the vector's, plus a first-order term scaled by the
    damping. Their difference measures the first one's error (the basis check's floor,
    :func:`wheeliso.models.modal_basis.modal_convergence`).
    """
    x = np.asarray(X, dtype=complex)
    lam = np.asarray(lam, dtype=complex)
    a = np.sum(x.conj() * (M @ x), axis=0)
    b = np.sum(x.conj() * (D @ x), axis=0)
    c = np.sum(x.conj() * (K @ x), axis=0)
    disc = np.sqrt(b * b - 4 * a * c)
    r1, r2 = (-b + disc) / (2 * a), (-b - disc) / (2 * a)
    return np.asarray(np.where(np.abs(r1 - lam) <= np.abs(r2 - lam), r1, r2))
