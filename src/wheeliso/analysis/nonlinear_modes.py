"""The physical modes of a realisation, from its physical coordinates alone.

A realisation of a viscoelastic system (:func:`wheeliso.models.realisation.realise`) has
internal coordinates ``z`` whose blocks of ``M``, ``C`` and ``K`` are diagonal and that
couple to the physical coordinates ``q`` through the stiffness only (``M``, ``C`` and
``G1`` have no coupling block). Eliminating ``z`` from ``(s^2 M + s (C + W G1) + K) v = 0``
leaves the physical coordinates' nonlinear eigenproblem::

    T(s) q = 0,  T(s) = s^2 M_pp + s (C_pp + W G1_pp) + K_pp - sum_i K_pi,i K_ip,i / d_i(s)

with ``d_i(s) = m_i s^2 + c_i s + k_i`` (one minioscillator's coordinate). Its roots are
exactly the realised state-space eigenvalues, so a physical mode of the realisation is
found without its internal modes: each is followed from rest over the speeds
(continuation) and converged at each speed by nonlinear inverse iteration (Newton's
method on ``T(s) x = 0, v^H x = 1``; Ruhe, SIAM J. Numer. Anal. 10 (1973) 674-689),
quadratic for a simple eigenvalue. At rest, and wherever two modes fall onto one (a
degenerate pair that the spin splits), the starts are the eigenpairs of the physical
problem linearised at the cluster's eigenvalue (``K_pp - sum ... / d_i(sigma)`` frozen),
one to a mode. Without gyroscopic coupling ``T`` does not depend on the speed.
Internal coordinates of the same dynamics (the minioscillators of one frequency) share
``d_i`` up to a factor, so ``T`` costs one dense ``n x n`` sum per minioscillator
frequency and mode, whatever the number of internal coordinates.

The shapes are the physical rows, normalised as the full eigenvector would be (unit
kinetic energy with the internal coordinates' ``z = -K_ip q / d(s)``). Modes are tracked
up to :data:`EXTRA_MODES` beyond the ones the mode lists keep.
"""

from __future__ import annotations

import bisect
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.models.modal_basis import oscillatory
from wheeliso.models.system import ModalBasis, SecondOrderSystem

__all__ = ["EXTRA_MODES", "Pencil", "PhysicalRows", "follow", "pencil",
           "physical_modes_stack", "physical_rows", "physical_view"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Modes tracked beyond the ones kept (a mode may come down past another as it stiffens).
EXTRA_MODES = 4
#: Relative step of the eigenvalue at which the iteration stops.
TOL = 1e-13
#: Most iterations per speed.
MAX_ITER = 40
#: Modes whose eigenvalues lie within this relative distance start from a linearisation.
CLUSTER = 1e-3
#: At rest, modes whose undamped frequencies lie within this relative distance share one
#: linearisation (and so get distinct starts).
REST_CLUSTER = 0.1
#: Continuation steps from rest to the largest speed, at least.
MIN_STEPS = 64


@dataclass(frozen=True)
class Pencil:
    """The physical problem of a realisation: ``T(s)`` with grouped internal terms."""

    phys: NDArray[np.intp]
    M: FloatArray
    C: FloatArray
    G: FloatArray
    K: FloatArray
    mu: FloatArray      # (g,) m_i / k_i of each group
    gamma: FloatArray   # (g,) c_i / k_i
    P: FloatArray       # (g, n, n) sum of K_pi K_ip / k_i of the group
    Kip: FloatArray     # (N_int, n)
    m: FloatArray       # (N_int,) internal masses
    k: FloatArray       # (N_int,) internal stiffnesses
    group: NDArray[np.intp]  # (N_int,) group of each internal coordinate

    def T_dT(self, s: ComplexArray, speed: float) -> tuple[ComplexArray, ComplexArray]:
        """``T(s)`` and ``dT/ds`` for each of ``s`` (k,), each (k, n, n)."""
        q = self.mu * s[:, None] ** 2 + self.gamma * s[:, None] + 1.0
        a, b = 1.0 / q, (2.0 * self.mu * s[:, None] + self.gamma) / q ** 2
        g, n = self.P.shape[0], self.M.shape[0]
        P = self.P.reshape(g, n * n)
        # real products: a complex weight times the real P, without casting P
        sa = (a.real @ P + 1j * (a.imag @ P)).reshape(-1, n, n)
        sb = (b.real @ P + 1j * (b.imag @ P)).reshape(-1, n, n)
        D = self.C + speed * self.G
        ss = s[:, None, None]
        return ss * ss * self.M + ss * D + self.K - sa, 2.0 * ss * self.M + D + sb

    def kinetic(self, s: ComplexArray, x: ComplexArray) -> FloatArray:
        """Kinetic-energy norm squared of the full vectors of ``x`` (n, k) at ``s`` (k,)."""
        q = self.mu[self.group][:, None] * s ** 2 + self.gamma[self.group][:, None] * s + 1.0
        z = -(self.Kip @ x) / (self.k[:, None] * q)
        return np.asarray(np.sum(x.conj() * (self.M @ x), axis=0).real
                          + np.sum(self.m[:, None] * np.abs(z) ** 2, axis=0))


def _diagonal(a: FloatArray) -> bool:
    return bool(np.array_equal(a, np.diag(np.diag(a))))


def pencil(system: SecondOrderSystem) -> Pencil | None:
    """The physical problem of ``system``, or ``None`` when it has no internal
    coordinates of the realisation's form (diagonal internal blocks, coupled by ``K``
    only, positive internal stiffnesses)."""
    if not system.internal_dofs:
        return None
    s = system.dense()
    idx = np.asarray(sorted(s.internal_dofs), dtype=np.intp)
    phys = np.setdiff1d(np.arange(s.n_dofs), idx)
    M, C, K, G = (np.asarray(a, dtype=float) for a in (s.M, s.C, s.K, s.G1))
    ii, pi = np.ix_(idx, idx), np.ix_(phys, idx)
    if not (all(_diagonal(a[ii]) for a in (M, C, K)) and not np.any(M[pi])
            and not np.any(C[pi]) and not np.any(G[pi]) and not np.any(G[ii])
            and not np.any(M[np.ix_(idx, phys)]) and not np.any(C[np.ix_(idx, phys)])
            and not np.any(G[np.ix_(idx, phys)])):
        return None
    m, c, k = np.diag(M[ii]), np.diag(C[ii]), np.diag(K[ii])
    if np.any(k <= 0.0) or np.any(m < 0.0) or np.any(c < 0.0):
        return None
    Kip = K[np.ix_(idx, phys)]
    keys = np.round(np.log(np.stack([np.maximum(m / k, 1e-300),
                                     np.maximum(c / k, 1e-300)], axis=1)) * 1e11)
    _, first, group = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    group = np.asarray(group, dtype=np.intp).reshape(-1)
    n = phys.size
    P = np.zeros((first.size, n, n))
    np.add.at(P, group, Kip[:, :, None] * Kip[:, None, :] / k[:, None, None])
    pp = np.ix_(phys, phys)
    return Pencil(phys=phys, M=M[pp], C=C[pp], G=G[pp], K=K[pp], mu=(m / k)[first],
                  gamma=(c / k)[first], P=P, Kip=Kip, m=m, k=k, group=group)


def physical_view(system: SecondOrderSystem) -> SecondOrderSystem:
    """``system`` on its physical coordinates only (for the energies and the types of
    the modes :func:`physical_modes_stack` finds): the internal rows and columns gone."""
    s = system.dense()
    phys = np.setdiff1d(np.arange(s.n_dofs), np.asarray(s.internal_dofs, dtype=np.intp))
    pp = np.ix_(phys, phys)

    def cols(a: FloatArray) -> FloatArray:
        return np.asarray(a)[:, phys]

    def cols_or_none(a: FloatArray | None) -> FloatArray | None:
        return None if a is None else cols(a)

    basis = s.basis
    if basis is not None:
        basis = ModalBasis(vectors=basis.vectors[:, phys], parent_dofs=basis.parent_dofs,
                           frequencies_hz=basis.frequencies_hz[phys], n_modes=basis.n_modes)
    return replace(s, M=np.asarray(s.M)[pp], C=np.asarray(s.C)[pp], K=np.asarray(s.K)[pp],
                   G1=np.asarray(s.G1)[pp], dofs=tuple(s.dofs[i] for i in phys),
                   B=np.asarray(s.B)[phys], Cd=cols(s.Cd), Cv=cols(s.Cv), Ca=cols(s.Ca),
                   rotor_map=cols_or_none(s.rotor_map),
                   wheel_map=cols_or_none(s.wheel_map), fe=None,
                   basis=basis, internal_dofs=())


def _solve(T: ComplexArray, b: ComplexArray) -> tuple[ComplexArray, NDArray[np.bool_]]:
    """``T^-1 b`` per mode (``T`` (k, n, n), ``b`` (k, n)) and where ``T`` is singular
    (there: an eigenvalue exactly, ``b`` returned)."""
    try:
        return (np.asarray(np.linalg.solve(T, b[:, :, None])[:, :, 0], dtype=complex),
                np.zeros(b.shape[0], dtype=bool))
    except np.linalg.LinAlgError:
        out, bad = b.copy(), np.zeros(b.shape[0], bool)
        for i in range(b.shape[0]):
            try:
                out[i] = np.linalg.solve(T[i], b[i])
            except np.linalg.LinAlgError:
                bad[i] = True
        return out, bad


def _newton(p: Pencil, speed: float, s: ComplexArray, x: ComplexArray
            ) -> tuple[ComplexArray, ComplexArray, NDArray[np.bool_]]:
    """Nonlinear inverse iteration from ``s`` (k,), ``x`` (k, n): ``u = T(s)^-1 T'(s) x``,
    ``s <- s - 1 / (v^H u)``, ``x <- u / (v^H u)`` with ``v`` the start (``v^H x = 1``);
    quadratic for a simple eigenvalue. Returns ``s``, ``x`` and where it converged."""
    s = np.array(s, dtype=complex)
    v = np.array(x, dtype=complex)
    v /= np.sum(v.conj() * v, axis=1)[:, None] ** 0.5
    x = v / np.sum(v.conj() * v, axis=1)[:, None]
    done = np.zeros(s.size, dtype=bool)
    for _ in range(MAX_ITER):
        live = ~done
        sl, xl = s[live], x[live]
        T, dT = p.T_dT(sl, speed)
        u, exact = _solve(T, np.einsum("kij,kj->ki", dT, xl))
        a = np.sum(v[live].conj() * u, axis=1)
        ok = ~exact & (a != 0)
        a = np.where(ok, a, 1.0)
        step = np.where(ok, 1.0 / a, 0.0)
        s[live] = sl - step
        x[live] = np.where(ok[:, None], u / a[:, None], xl)
        done[live] = ~ok | (np.abs(step) <= TOL * np.abs(s[live]))
        if done.all():
            break
    return s, x, done


def _clusters(s: ComplexArray, tol: float) -> list[list[int]]:
    """Groups of indices whose ``s`` lie within ``tol`` relative of a neighbour's."""
    order = np.argsort(s.imag, kind="stable")
    groups: list[list[int]] = []
    for i in order:
        if groups and abs(s[i] - s[groups[-1][-1]]) <= tol * max(abs(s[i]), 1e-300):
            groups[-1].append(int(i))
        else:
            groups.append([int(i)])
    return groups


def _linear_starts(p: Pencil, speed: float, sigma: ComplexArray, tol: float, *,
                   by_frequency: bool = False) -> tuple[ComplexArray, ComplexArray]:
    """Starts for ``sigma`` (k,): the eigenpairs of the physical problem linearised at each
    cluster's mean eigenvalue (its stiffness frozen there), assigned one to a mode, the
    nearest (``by_frequency``: the nearest in frequency, for undamped ``sigma``)."""
    n = p.M.shape[0]
    s0 = np.array(sigma, dtype=complex)
    x0 = np.zeros((s0.size, n), dtype=complex)
    Minv = np.linalg.inv(p.M)
    for g in _clusters(s0, tol):
        c = complex(np.mean(s0[g]))
        q = p.mu * c * c + p.gamma * c + 1.0
        Kc = p.K - np.tensordot(1.0 / q, p.P, axes=1)
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-Minv @ Kc, -Minv @ (p.C + speed * p.G)]])
        lam, vec = np.linalg.eig(A)
        d = lam[None, :] - s0[g][:, None]
        cost = np.abs(d.imag) + 1e3 * np.abs(d) * (lam.imag < 0) if by_frequency else np.abs(d)
        from scipy.optimize import linear_sum_assignment

        _, cols = linear_sum_assignment(cost)
        s0[g], x0[g] = lam[cols], vec[:n, cols].T
    return s0, x0


def _rest(p: Pencil, k: int) -> tuple[ComplexArray, ComplexArray, bool]:
    """The ``k`` lowest physical modes at rest: the undamped frequency of each fixed at
    its own stiffness (real part), then the linearisation there, then Newton; and
    whether they converged to ``k`` distinct modes."""
    L = np.linalg.cholesky(p.M)
    Li = np.linalg.inv(L)

    def undamped(w: FloatArray) -> FloatArray:
        q = p.mu * (1j * w[:, None]) ** 2 + p.gamma * (1j * w[:, None]) + 1.0
        Kw = (p.K - np.tensordot(1.0 / q, p.P, axes=1)).real
        return np.asarray(np.linalg.eigvalsh(Li @ Kw @ Li.T), dtype=float)

    w = np.sqrt(np.maximum(undamped(np.zeros(1))[0, :k], 0.0))
    for _ in range(12):
        w = np.sqrt(np.maximum(undamped(w)[np.arange(k), np.arange(k)], 0.0))
    s, x = _linear_starts(p, 0.0, 1j * w, REST_CLUSTER, by_frequency=True)
    s, x, done = _newton(p, 0.0, s, x)
    return s, x, bool(done.all() and not _duplicates(p, s, x))


def _duplicates(p: Pencil, s: ComplexArray, x: ComplexArray) -> bool:
    """Whether modes converged to one: a group of equal eigenvalues whose shapes are not
    independent (a degenerate eigenvalue's are)."""
    U = np.linalg.cholesky(p.M).T
    for g in _clusters(s, 1e-8):
        if len(g) > 1:
            y = U @ x[g].T
            sv = np.linalg.svd(y / np.linalg.norm(y, axis=0), compute_uv=False)
            if sv[-1] < 1e-3 * sv[0]:
                return True
    return False


def _step(p: Pencil, speed: float, s: ComplexArray, x: ComplexArray
          ) -> tuple[ComplexArray, ComplexArray, bool]:
    """The modes at ``speed`` continued from ``s``, ``x`` (a neighbouring speed's): Newton
    from there; where two modes fall onto one (the spin splitting a degenerate pair),
    the crowded modes, and then all, start from the linearisation, which resolves them."""
    s1, x1, done = _newton(p, speed, s, x)
    if done.all() and not _duplicates(p, s1, x1):
        return s1, x1, True
    crowded = [g for g in _clusters(s, CLUSTER) if len(g) > 1]
    if crowded:
        idx = np.concatenate([np.asarray(g) for g in crowded])
        s2, x2 = s.copy(), x.copy()
        s2[idx], x2[idx] = _linear_starts(p, speed, s[idx], CLUSTER)
        s1, x1, done = _newton(p, speed, s2, x2)
        if done.all() and not _duplicates(p, s1, x1):
            return s1, x1, True
    s1, x1 = _linear_starts(p, speed, s, 10 * CLUSTER)
    s1, x1, done = _newton(p, speed, s1, x1)
    return s1, x1, bool(done.all() and not _duplicates(p, s1, x1))


def _kept(system: SecondOrderSystem, n: int) -> int:
    """Modes the lists keep: a basis's modes (not its residual vectors), else all."""
    return n if system.basis is None or system.basis.n_modes is None else min(
        n, system.basis.n_modes)


def physical_modes_stack(system: SecondOrderSystem, speeds: FloatArray, p: Pencil
                         ) -> tuple[ComplexArray, ComplexArray, NDArray[np.intp]]:
    """:func:`~wheeliso.analysis.modal.modes_stack` of a realisation ``system`` (with
    its :func:`pencil` ``p``): eigenvalues ``(N, k)``, physical shapes ``(N, n, k)`` and
    the number of oscillatory modes per speed, ``k`` the modes tracked (the modes kept
    and :data:`EXTRA_MODES` more, at most ``n``)."""
    lam, vt, _, count = physical_rows(system, p, np.atleast_1d(np.asarray(speeds, dtype=float))
                                      )(speeds)
    return lam, np.swapaxes(vt, 1, 2), count


def _ordered(p: Pencil, lam: ComplexArray, vec: ComplexArray, keep: int
             ) -> tuple[ComplexArray, ComplexArray, NDArray[np.intp]]:
    """Modes ``lam`` (N, k), ``vec`` (N, n, k) sorted by frequency (oscillatory first),
    the shapes at unit kinetic energy of the full vector, and how many of them count."""
    osc = oscillatory(lam)
    order = np.argsort(np.where(osc, lam.imag, np.inf), axis=1, kind="stable")
    lam = np.take_along_axis(lam, order, axis=1)
    vec = np.take_along_axis(vec, order[:, None, :], axis=2)
    norms = np.sqrt(np.stack([p.kinetic(lam[i], vec[i]) for i in range(lam.shape[0])]))
    vec = vec / np.where(norms > 0, norms, 1.0)[:, None, :]
    return lam, vec, np.minimum(osc.sum(axis=1), keep)


#: :func:`physical_rows`'s function, :func:`~wheeliso.analysis.modal.row_solver`'s form.
PhysicalRows = Callable[[ArrayLike], tuple[ComplexArray, ComplexArray, ComplexArray,
                                           NDArray[np.intp]]]


def physical_rows(system: SecondOrderSystem, p: Pencil, grid: FloatArray,
                  lam: ComplexArray | None = None, vec: ComplexArray | None = None
                  ) -> PhysicalRows:
    """:func:`physical_modes_stack`'s modes at speeds inside ``grid`` (what tracking
    solves between grid speeds), in :func:`~wheeliso.analysis.modal.row_solver`'s form:
    eigenvalues, physical rows, the same times ``U^T`` (``U``: the physical ``M``'s
    Cholesky factor) at unit norm and the count. Each speed's modes are continued from the nearest
    speed solved so far (the grid's modes ``lam`` (N, k), ``vec`` (N, n, k) where given,
    else rest, and the speeds of this call: up from rest through those >= 0, down through
    the others) in equal steps of at most the largest ``|grid|`` over :data:`MIN_STEPS`."""
    top = float(np.max(np.abs(grid), initial=0.0))
    h = top / MIN_STEPS if top > 0 else 1.0
    known: dict[float, tuple[ComplexArray, ComplexArray]] = {}
    if lam is not None and vec is not None:
        known.update({float(v): (lam[i], vec[i].T) for i, v in enumerate(grid)})
    keys = sorted(known)  # the speeds solved, for the nearest one's lookup
    U = np.linalg.cholesky(p.M).T
    n = p.M.shape[0]
    keep = _kept(system, n)
    spin = bool(np.any(p.G))  # else T(s) does not depend on the speed

    def solve(speeds: ArrayLike) -> tuple[ComplexArray, ComplexArray, ComplexArray,
                                          NDArray[np.intp]]:
        w = np.atleast_1d(np.asarray(speeds, dtype=float)).tolist()
        failed: list[float] = []
        if not known:
            s, x, ok = _rest(p, min(n, keep + EXTRA_MODES))
            known[0.0], failed, keys[:] = (s, x), [] if ok else [0.0], [0.0]
        # up from rest through the speeds >= 0, down through the negative ones
        for v in sorted(set(w), key=lambda v: (v < 0.0, abs(v))):
            i = bisect.bisect_left(keys, v)  # the nearest solved: one of two neighbours
            a = min(keys[max(i - 1, 0):i + 1], key=lambda u: (abs(u - v), u))
            s, x = known[a]
            m = int(np.ceil(abs(v - a) / h)) if spin else 0
            for speed in np.linspace(a, v, m + 1)[1:]:
                s, x, ok = _step(p, float(speed), s, x)
                if not ok:
                    failed.append(float(speed))
            if v not in known:
                bisect.insort(keys, v)
            known[v] = s, x
        if failed:
            warnings.warn(f"{system.name}: the physical modes did not converge at "
                          f"{len(failed)} speeds (first {failed[0]:.6g} rad/s)", stacklevel=4)
        ls, vs, count = _ordered(p, np.stack([known[v][0] for v in w]),
                                 np.stack([known[v][1].T for v in w]), keep)
        vt = np.swapaxes(vs, 1, 2)
        wt = vt @ U.T
        return ls, vt, wt / np.linalg.norm(wt, axis=2, keepdims=True), count

    return solve


def follow(p: Pencil, speed: float, s0: complex, x0: ComplexArray
           ) -> tuple[complex, ComplexArray]:
    """The eigenvalue at ``speed`` of the physical mode ``s0``, ``x0`` (physical rows) of
    a neighbouring speed (Newton from there), and its physical rows (not normalised; of
    the eigenvalue Newton reached, which may be the conjugate of the mode's)."""
    s, x, _ = _newton(p, speed, np.array([s0], dtype=complex),
                      np.asarray(x0, dtype=complex)[None, :p.M.shape[0]])
    return complex(s[0]), x[0]
