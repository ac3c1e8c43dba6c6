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
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from wheeliso.errors import InputError
from wheeliso.models.basis_vectors import (
    RESIDUAL_BLOCKS,
    FloatArray,
    Stiffness,
    diagonalised,
    factorize_stiffness,
    load_shapes,
    residual_blocks,
    residual_vectors,
    static_shapes,
    undamped_modes,
)
from wheeliso.models.damped import (
    FLOOR_FACTOR,
    REFERENCE_BASIS_MODES,
    ModalConvergence,
    damped_frequencies,
    frequencies_at,
    mode_set_reference,
    oscillatory,
    reference_frequencies,
)
from wheeliso.models.overdamped import Carried, carrying
from wheeliso.models.system import ModalBasis, SecondOrderSystem

log = logging.getLogger("wheeliso.models.modal_basis")

__all__ = ["RESIDUAL_BLOCKS", "REFERENCE_BASIS_MODES", "FLOOR_FACTOR", "Stiffness",
           "factorize_stiffness", "load_shapes", "residual_vectors", "undamped_modes",
           "modal_reduction", "project_onto_basis", "corrected_projection", "ModeSet",
           "mode_set", "oscillatory", "damped_frequencies", "ModalConvergence",
           "modal_convergence", "choose_n_modes", "reference_frequencies"]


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
                         stiffness: Stiffness | None = None,
                         static: FloatArray | None = None) -> SecondOrderSystem:
    """:func:`project_onto_basis` on the modes ``phi`` (``omega^2`` ``w2``) followed by
    their :func:`residual_vectors` (``stiffness``: the factorisation to reuse; ``static``:
    the static shapes already solved)."""
    w2r, V = residual_vectors(system, phi, stiffness=stiffness, static=static)
    return project_onto_basis(system, np.concatenate([w2, w2r]), np.hstack([phi, V]),
                              n_modes=phi.shape[1] if V.shape[1] else None)


@dataclass(frozen=True, eq=False)
class ModeSet:
    """The lowest modes of ``system``, solved once, with the factorisation of ``K`` they
    were solved with: every candidate basis of a check is cut from it, each candidate's
    vectors (modes and residual vectors) made once."""

    system: SecondOrderSystem
    w2: FloatArray
    phi: FloatArray
    stiffness: Stiffness
    _bases: dict[tuple[int, bool], tuple[FloatArray, FloatArray, int | None]] = field(
        default_factory=dict, repr=False, compare=False)
    _made: dict[tuple[int, bool], SecondOrderSystem] = field(
        default_factory=dict, repr=False, compare=False)
    _blocks: list[FloatArray] = field(default_factory=list, repr=False, compare=False)
    _ended: list[bool] = field(default_factory=list, repr=False, compare=False)
    _matrices: dict[tuple[int, bool], tuple[FloatArray, FloatArray, FloatArray]] = field(
        default_factory=dict, repr=False, compare=False)

    def reduction(self, n_modes: int, *, static_correction: bool = True) -> SecondOrderSystem:
        """:func:`modal_reduction` on the ``n_modes`` lowest of these modes (each made once:
        the response check and the analysis share it)."""
        key = self._key(n_modes, static_correction)
        if key in self._made:
            return self._made[key]
        w2, V, n = self._basis(*key)
        red = project_onto_basis(self.system, w2, V, n_modes=n,
                                 matrices=self._projected(key, V))
        if sum(map(_size, self._made.values())) + _size(red) <= KEEP_BYTES:
            self._made[key] = red
        return red

    def frequency_model(self, n_modes: int, *, static_correction: bool = True
                        ) -> SecondOrderSystem:
        """The matrices of :meth:`reduction` alone (``M = I``, ``K``, ``C``, ``G1``, the same
        numbers, projected once for both), for the damped frequencies of the check: no
        maps, mesh or moduli."""
        key = self._key(n_modes, static_correction)
        w2, V, n = self._basis(*key)
        K, C, G1 = (A.copy() for A in self._projected(key, V))
        return SecondOrderSystem.build(M=np.eye(V.shape[1]), K=K, C=C, G1=G1,
                                       dofs=[f"q{i + 1}" for i in range(V.shape[1])],
                                       name=f"{self.system.name} [{_label(V.shape[1], n)}]")

    def _projected(self, key: tuple[int, bool], V: FloatArray
                   ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``K`` (symmetrised), ``C`` and ``G1`` (skew-symmetrised) of the candidate
        ``key`` projected on its vectors ``V``, made once (:func:`project_onto_basis`'s)."""
        if key not in self._matrices:
            K, G1 = _project(self.system.K, V), _project(self.system.G1, V)
            self._matrices[key] = (0.5 * (K + K.T), _project(self.system.C, V),
                                   0.5 * (G1 - G1.T))
        return self._matrices[key]

    def _key(self, n_modes: int, static_correction: bool) -> tuple[int, bool]:
        if not 1 <= n_modes <= self.phi.shape[1]:
            raise InputError(f"n_modes must be in [1, {self.phi.shape[1]}], got {n_modes!r}")
        return int(n_modes), bool(static_correction)

    def static(self) -> FloatArray:
        """``K^-1`` of the load shapes (:func:`static_shapes`): one solve for every
        candidate and the reference."""
        if (0, True) not in self._bases:
            self._bases[(0, True)] = (np.zeros(0), static_shapes(self.system, self.stiffness),
                                      None)
        return self._bases[(0, True)][1]

    def blocks(self, k: int) -> list[FloatArray]:
        """The first ``k`` blocks of residual vectors of the loads against all these modes
        (:func:`residual_blocks`; fewer where the sequence ends), each made once: the
        largest candidate's residual vectors and the projected reference share them."""
        if len(self._blocks) < k and not self._ended:
            more = residual_blocks(self.system, self.phi, self.stiffness, self.static(), k,
                                   self._blocks)
            self._ended.extend([True] if len(more) < k else [])
            self._blocks[:] = more
        return self._blocks[:k]

    def blocks_on(self, n_modes: int, k: int) -> list[FloatArray]:
        """The first ``k`` blocks of residual vectors of the loads against the ``n_modes``
        lowest of these modes (:func:`residual_blocks`, made on each call)."""
        return residual_blocks(self.system, self.phi[:, :n_modes], self.stiffness,
                               self.static(), k)

    def _basis(self, n_modes: int, static_correction: bool
               ) -> tuple[FloatArray, FloatArray, int | None]:
        """``omega^2``, vectors and mode count of a candidate (:func:`corrected_projection`'s)."""
        key = (n_modes, static_correction)
        if key in self._bases:
            return self._bases[key]
        w2, phi = self.w2[:n_modes], self.phi[:, :n_modes]
        out: tuple[FloatArray, FloatArray, int | None] = (w2, phi, None)
        if static_correction and n_modes == self.phi.shape[1]:
            w2r, V = diagonalised(self.system, self.blocks(RESIDUAL_BLOCKS))
            out = (np.concatenate([w2, w2r]), np.hstack([phi, V]),
                   phi.shape[1] if V.shape[1] else None)
        elif static_correction:
            w2r, V = residual_vectors(self.system, phi, stiffness=self.stiffness,
                                      static=self.static())
            out = (np.concatenate([w2, w2r]), np.hstack([phi, V]),
                   phi.shape[1] if V.shape[1] else None)
        if sum(b[1].nbytes for b in self._bases.values()) + out[1].nbytes <= KEEP_BYTES:
            self._bases[key] = out
        return out


#: Most bytes of basis vectors and expansions a :class:`ModeSet` keeps of the reductions
#: it made (every candidate of a check at 30k dofs; at 10^5 dofs the largest are made again
#: rather than kept).
KEEP_BYTES = 256 * 2**20


def _size(red: SecondOrderSystem) -> int:
    b = red.basis
    n = 0 if b is None else np.asarray(b.vectors).nbytes
    e = None if red.fe is None else red.fe.expansion
    return n + (0 if e is None else int(getattr(e, "nbytes", 0) or 0))


def mode_set(system: SecondOrderSystem, n_modes: int, *,
             stiffness: Stiffness | None = None) -> ModeSet:
    """The ``n_modes`` lowest modes of ``system`` and its factorisation (:class:`ModeSet`;
    ``stiffness``: the factorisation of ``system``'s ``K`` already made)."""
    st = factorize_stiffness(system) if stiffness is None else stiffness
    w2, phi = undamped_modes(system, n_modes, stiffness=st)
    return ModeSet(system, w2, phi, st)


def project_onto_basis(
    system: SecondOrderSystem, w2: FloatArray, phi: FloatArray, *,
    n_modes: int | None = None,
    matrices: tuple[FloatArray, FloatArray, FloatArray] | None = None,
) -> SecondOrderSystem:
    """The system in the coordinates of the basis ``phi``: ``q = phi p``.

    ``w2`` are the basis vectors' ``omega^2`` (kept in ``basis.frequencies_hz``);
    ``phi`` need not hold modes only (:func:`wheeliso.control.study.run.control_basis` adds
    static shapes). ``n_modes``: how many leading vectors are modes, the rest residual
    vectors (:attr:`~wheeliso.models.system.ModalBasis.n_modes`). A viscoelastic
    system's :attr:`~wheeliso.models.system.SecondOrderSystem.moduli` are projected too
    (``phi^T K_j phi``, ``Cd_j phi``): the reduced model's ``K(f)`` is the projection of
    the full one's at every frequency, while its basis stays the undamped modes of the
    reference ``K``. ``matrices``: the projected ``K`` (symmetrised), ``C`` and ``G1``
    (skew-symmetrised) already made on ``phi`` (:class:`ModeSet`'s), not made again.
    """
    size = phi.shape[1]
    if matrices is None:
        K, G1 = _project(system.K, phi), _project(system.G1, phi)
        matrices = (0.5 * (K + K.T), _project(system.C, phi), 0.5 * (G1 - G1.T))
    rmap = None if system.rotor_map is None else system.rotor_map @ phi
    basis = ModalBasis(vectors=phi, parent_dofs=system.dofs,
                       frequencies_hz=np.sqrt(w2) / (2 * np.pi), n_modes=n_modes)
    fe = None if system.fe is None else system.fe.projected(phi)
    label = _label(size, n_modes)
    return SecondOrderSystem.build(
        M=np.eye(size), K=matrices[0], C=matrices[1], G1=matrices[2],
        dofs=[f"q{i + 1}" for i in range(size)], B=phi.T @ system.B, inputs=system.inputs,
        Cd=system.Cd @ phi, Cv=system.Cv @ phi, Ca=system.Ca @ phi, outputs=system.outputs,
        rotor_map=rmap,
        wheel_map=None if system.wheel_map is None else system.wheel_map @ phi,
        wheel_stiffness=system.wheel_stiffness, name=f"{system.name} [{label}]", fe=fe,
        basis=basis, moduli=tuple(t.projected(phi) for t in system.moduli),
    )


def _label(size: int, n_modes: int | None) -> str:
    return f"{size} modes" if n_modes is None else (
        f"{n_modes} modes + {size - n_modes} residual vectors")


def _project(A: object, phi: FloatArray) -> FloatArray:
    """``phi^T A phi`` for a dense or sparse ``A`` (never forms a dense ``A``)."""
    return np.asarray(phi.T @ np.asarray(A @ phi))  # type: ignore[operator]


def modal_convergence(
    system: SecondOrderSystem,
    n_modes: Sequence[int],
    speeds: ArrayLike,
    *,
    n_compare: int = 6,
    static_correction: bool = True,
    modes: ModeSet | Carried | None = None,
    stop_below: float | None = None,
    rayleigh: tuple[float, float] | None = None,
) -> ModalConvergence:
    """Errors of :func:`modal_reduction` frequencies vs the full gyroscopic solution
    (one factorisation of ``K`` for the reference, the modes and the residual vectors;
    ``modes``: the modes already solved, at least ``max(n_modes)`` of them, or what
    :func:`~wheeliso.models.overdamped.carrying` found on them for ``n_compare`` and
    ``rayleigh``, not counted again). For a sparse system the reference's own error is
    estimated too (the floor: ``ModalConvergence.floor``, ``beyond_floor``).
    ``stop_below``: the sizes after the first whose error is at most this are not tried
    (growth, smallest first). Nearly overdamped modes above the modes among the
    ``n_compare`` lowest damped frequencies (damped as ``rayleigh = (aa, bb)`` says, or as
    read from ``C``) are carried: every mode below ``2 / bb`` the only size, or the
    one-line refusal (:func:`~wheeliso.models.overdamped.carrying`)."""
    sp = np.atleast_1d(np.asarray(speeds, dtype=float))
    sizes = [int(m) for m in n_modes]
    if not sizes or min(sizes) < 1 or max(sizes) > system.n_dofs:
        raise InputError(f"n_modes must be sizes in [1, {system.n_dofs}], got {list(n_modes)}")
    base = modes.modes if isinstance(modes, Carried) else modes
    if base is None or base.phi.shape[1] < max(sizes) or base.system is not system:
        base = modes = mode_set(system, max(sizes))  # one eigen-solution for every size
    carried = carrying(modes or base, n_compare, rayleigh, sizes)
    modes, sizes = carried.modes, list(carried.candidates)
    ref, floor = mode_set_reference(modes, sp, n_compare)
    reduced = np.empty((len(sizes), sp.size, n_compare))
    for i, nm in enumerate(sizes):
        reduced[i] = frequencies_at(modes.frequency_model(nm, static_correction=static_correction),
                                  sp, n_compare)
        if stop_below is not None and np.max(np.abs(reduced[i] - ref) / ref) <= stop_below:
            sizes, reduced = sizes[:i + 1], reduced[:i + 1]
            break
    err = np.max(np.abs(reduced - ref[None]) / ref[None], axis=2)
    conv = ModalConvergence(tuple(sizes), sp, ref, err)
    if floor is None:
        return conv
    rel = np.abs(reduced - ref[None]) / ref[None]
    return replace(conv, floor=floor,
                   beyond_floor=np.max(rel - FLOOR_FACTOR * floor[None], axis=2))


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
    modes: ModeSet | Carried | None = None,
    static_correction: bool = True,
    every: bool = True,
    rayleigh: tuple[float, float] | None = None,
) -> tuple[int, ModalConvergence]:
    """:func:`choose_n_modes` and the convergence check it was chosen by (``modes``: the
    modes already solved, see :func:`modal_convergence`; ``every``: every candidate's
    error, else the sizes after the first within ``tol`` are not tried: the same choice;
    ``rayleigh``: as :func:`modal_convergence` takes it, which may carry more modes).

    Where no size is within ``tol`` of the reference, the smallest within it once the
    reference's own error is allowed for is chosen (converged to the solver's accuracy:
    :meth:`ModalConvergence.at_floor`, logged); where none is either, the error names
    the reference's own accuracy."""
    if not tol > 0:
        raise InputError(f"tol must be > 0, got {tol!r}")
    usable = [c for c in candidates if n_compare <= c <= system.n_dofs]
    if not usable:
        raise InputError(f"no candidate size in {list(candidates)} fits {system.n_dofs} dofs")
    conv = modal_convergence(system, usable, speeds, n_compare=n_compare, modes=modes,
                             static_correction=static_correction,
                             stop_below=None if every else tol, rayleigh=rayleigh)
    usable = list(conv.n_modes)  # the sizes tried, or the one carrying overdamped modes
    ok = np.flatnonzero(conv.max_error() <= tol)
    if ok.size:
        return usable[int(ok[0])], conv
    floor = np.flatnonzero(conv.at_floor(tol))
    if floor.size:
        assert conv.floor is not None
        log.info("%s: %d modes converged to the solver's accuracy: error %.2g against the "
                 "full model's frequencies, whose own error is up to %.2g", system.name,
                 usable[int(floor[0])], conv.max_error()[floor[0]], conv.floor.max())
        return usable[int(floor[0])], conv
    own = "" if conv.floor is None else (
        f", the full model's own {conv.floor.max():.2g}")
    raise InputError(
        f"tol = {tol:g} not reached with up to {usable[-1]} modes "
        f"(error {conv.max_error()[-1]:.3g}{own}); allow more candidates"
    )
