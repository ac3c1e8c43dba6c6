"""A time-domain realisation of a viscoelastic system: internal coordinates, one spine.

A system with :attr:`~wheeliso.models.system.SecondOrderSystem.moduli` has the dynamic
stiffness ``K(f) = K + sum_j (r_j(f) - 1) K_j`` (:mod:`wheeliso.models.moduli`). Time-domain
analyses (run-ups, impulses, control) and the Campbell diagram need instead constant
matrices; :func:`realise` gives a :class:`~wheeliso.models.system.SecondOrderSystem` without
``moduli``, with internal coordinates (``internal_dofs``) whose frequency response is
``K(f)`` over a stated band, to a stated error.

Method
------
Each material's ratio ``r(f) = E*(f) / E_ref`` is fitted over the band by minioscillators
(the GHM form of Golla and Hughes, J. Appl. Mech. 52 (1985) 897-906, and McTavish and
Hughes, J. Vib. Acoust. 115 (1993) 103-110)::

    r(s) = r_0 + sum_k a_k (s^2 + 2 zeta w_k s) / (s^2 + 2 zeta w_k s + w_k^2)

with :data:`OSCILLATORS_PER_DECADE` frequencies ``w_k`` per decade from one decade below
the band to one above, ``zeta`` = :data:`ZETA` (critically damped: each minioscillator
alone has no oscillatory mode) and ``r_0, a_k >= 0`` from non-negative least squares on
``r`` relative to ``|r|``, so every frequency of the band counts alike and every
minioscillator is passive; ``r_0`` is at least :data:`MIN_RELAXED_FRACTION` of the band's
lowest ``|r|`` (a static stiffness). A Prony material is fitted the same way (a Maxwell
arm is a minioscillator without mass; with a mass, ``M`` stays positive definite and the
fit stays within the error it reports).

On the term's positive eigen-subspace ``K_j = R L R^T`` (``p`` coordinates), minioscillator
``k`` adds ``p`` internal coordinates ``z`` with mass ``(a_k / w_k^2) L``, damping
``(2 zeta a_k / w_k) L``, stiffness ``a_k L`` and coupling ``-a_k R L`` to the physical
coordinates, whose own stiffness holds the term at its unrelaxed ratio ``r_0 + sum a_k``.
Eliminating ``z`` gives ``r(s) K_j`` exactly. ``M`` stays positive definite and
block-diagonal (physical, internal), so every analysis that factors ``M`` works unchanged;
``K`` stays symmetric positive semi-definite (its static condensation on the physical
coordinates is the relaxed stiffness, ``r_0 K_j``); ``C`` gains the positive dampers. The
fastest internal pole is about ``w_k`` of the highest minioscillator, ten times the band's
top, so time steps of the run-ups stay well-conditioned.

The error reported per material is the largest ``|r_realised(f) - r(f)| / |r(f)|`` on a
grid of :data:`ERROR_POINTS_PER_DECADE` points per decade over the band. Outside the band
nothing is claimed.

A constant loss factor (``E* = E (1 + i eta)`` at every frequency, and so at 0 Hz) has no
causal realisation: its relaxation function would answer before the load. It is refused
(:func:`constant_loss_refusal`), unless the caller asks for a band-limited fit of it
(``constant_loss="fit"``, the Campbell diagram's choice in the pipeline), which the
report then states.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_positive
from wheeliso.models.moduli import Modulus, ModulusTerm
from wheeliso.models.system import ModalBasis, SecondOrderSystem

__all__ = ["ERROR_POINTS_PER_DECADE", "MAX_INTERNAL_DOFS", "MIN_RELAXED_FRACTION",
           "OSCILLATORS_PER_DECADE", "ZETA", "MaterialRealisation", "RealisationReport",
           "constant_loss_refusal", "realise", "realised_ratio"]

FloatArray = NDArray[np.float64]

#: Minioscillator frequencies per decade: three keep a fractional model within 1e-4 and
#: a discrete Prony arm within about 1 % (tests/unit/test_realisation.py).
OSCILLATORS_PER_DECADE = 3
#: Decades of minioscillator frequencies beyond each end of the band (the material's
#: relaxation outside the band still shapes ``r`` inside it).
BEYOND_DECADES = 1.0
#: Damping ratio of every minioscillator: critically damped.
ZETA = 1.0
#: The relaxed ratio ``r_0`` is at least this fraction of the band's lowest ``|r|``.
MIN_RELAXED_FRACTION = 1e-3
#: Most internal coordinates of one realisation (the state of a Campbell diagram or a
#: run-up is dense: twice the coordinates squared).
MAX_INTERNAL_DOFS = 1500
#: Points per decade of the grid the reported error is taken on (at least 200 in all).
ERROR_POINTS_PER_DECADE = 50
#: An eigenvalue of ``K_j`` below this fraction of its largest is outside its subspace.
RANK_TOL = 1e-10
#: A loss factor at 0 Hz above this is a constant loss (no causal material has one:
#: ``Im E*(0)`` of a real relaxation function is zero).
CONSTANT_LOSS_TOL = 1e-12


@dataclass(frozen=True)
class MaterialRealisation:
    """How one material of a system was realised.

    Attributes
    ----------
    name : str
        The material's name (:attr:`~wheeliso.models.moduli.Modulus.name`).
    band_hz : tuple of float
        The band ``(f_min, f_max)`` [Hz] the realisation claims.
    n_internal : int
        Internal coordinates it adds (minioscillators times the rank of its term).
    n_oscillators : int
        Minioscillators (each adds one internal coordinate per dimension of the term's
        subspace).
    max_relative_error : float
        Largest ``|r_realised(f) - r(f)| / |r(f)|`` over the band.
    constant_loss : bool
        Whether the material is a constant loss factor fitted over the band (no causal
        model exists; nothing holds outside the band).
    """

    name: str
    band_hz: tuple[float, float]
    n_internal: int
    n_oscillators: int
    max_relative_error: float
    constant_loss: bool = False

    def line(self) -> str:
        """One line for a report."""
        how = ("a constant loss factor, not causal: fitted over the band only, "
               if self.constant_loss else "")
        return (f"{self.name}: {how}{self.n_oscillators} minioscillators, "
                f"{self.n_internal} internal coordinates, {self.band_hz[0]:g} .. "
                f"{self.band_hz[1]:g} Hz, largest error of E*(f) "
                f"{100 * self.max_relative_error:.2g} %")


@dataclass(frozen=True)
class RealisationReport:
    """The realisation of a viscoelastic system: per material, and in all."""

    materials: tuple[MaterialRealisation, ...]
    n_internal: int

    @property
    def max_relative_error(self) -> float:
        """The largest error over every material."""
        return max((m.max_relative_error for m in self.materials), default=0.0)

    @property
    def has_constant_loss(self) -> bool:
        """Whether some material is a constant loss factor fitted over its band."""
        return any(m.constant_loss for m in self.materials)

    def lines(self) -> tuple[str, ...]:
        """One line per material."""
        return tuple(m.line() for m in self.materials)


@dataclass(frozen=True)
class _Oscillators:
    """A fitted ratio ``r_0 + sum a_k h(s; w_k)`` relative to the reference."""

    r0: float
    a: FloatArray
    w: FloatArray  # [rad/s]

    def ratio(self, frequency_hz: FloatArray) -> NDArray[np.complex128]:
        return realised_ratio(self.r0, self.a, self.w, frequency_hz)


def _basis(frequency_hz: FloatArray, w: FloatArray) -> NDArray[np.complex128]:
    """``h(s; w_k) = (s^2 + 2 zeta w_k s) / (s^2 + 2 zeta w_k s + w_k^2)``, (len(f), len(w))."""
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)[:, None]
    g = s * s + 2.0 * ZETA * w * s
    return np.asarray(g / (g + w * w))


def realised_ratio(r0: float, a: FloatArray, w: FloatArray,
                   frequency_hz: FloatArray) -> NDArray[np.complex128]:
    """The ratio ``r0 + sum_k a_k h(s; w_k)`` of minioscillators ``a_k`` at ``w_k``
    [rad/s] (damping ratio :data:`ZETA`) at ``frequency_hz`` [Hz]."""
    return np.asarray(r0 + _basis(frequency_hz, np.asarray(w, float)) @ np.asarray(a, float))


def constant_loss_refusal(name: str, loss: float) -> str:
    """The one-line refusal of a constant loss factor in the time domain."""
    return (f"{name}: a constant loss factor (loss factor {loss:g} down to 0 Hz) has no "
            "causal time-domain realisation, so run-ups, impulses, control and the "
            "Campbell diagram cannot use it; use a FractionalDerivative or Prony model, a "
            "measured modulus table, or fit_prony(...) over the band that matters")


def _loss_at_rest(modulus: Modulus) -> float:
    """``Im r(0) / Re r(0)``: 0 for any causal material; 0 when the material refuses 0 Hz
    (a measured table: it is fitted over its band)."""
    try:
        r = complex(modulus.ratio(np.array([0.0]))[0])
    except InputError:
        return 0.0
    return abs(r.imag) / max(abs(r.real), 1e-300)


def _band(modulus: Modulus, lo: float, hi: float) -> tuple[float, float]:
    """The band, inside the material's own (a measured table's) where it has one."""
    own = getattr(modulus.material, "band_hz", None)
    if own is None:
        return lo, hi
    a, b = max(lo, float(own[0])), min(hi, float(own[1]))
    if not b > a:
        raise InputError(f"{modulus.name} covers {float(own[0]):g} .. {float(own[1]):g} Hz, "
                         f"outside the band {lo:g} .. {hi:g} Hz the realisation needs")
    return a, b


def _fit(modulus: Modulus, lo: float, hi: float) -> _Oscillators:
    """Minioscillators fitted to ``modulus.ratio`` over ``[lo, hi]`` (module docstring)."""
    from scipy.optimize import nnls
    decades = np.log10(hi / lo) + 2 * BEYOND_DECADES
    n = int(np.ceil(decades * OSCILLATORS_PER_DECADE)) + 1
    w = 2 * np.pi * np.geomspace(lo / 10 ** BEYOND_DECADES, hi * 10 ** BEYOND_DECADES, n)
    f = np.geomspace(lo, hi, 8 * n)
    r = modulus.ratio(f)
    scale = np.abs(r)
    basis = np.hstack([np.ones((f.size, 1)), _basis(f, w)]) / scale[:, None]
    A = np.vstack([basis.real, basis.imag])
    b = np.concatenate([(r / scale).real, (r / scale).imag])
    floor = MIN_RELAXED_FRACTION * float(scale[0])
    coef, _ = nnls(A, b - floor * A[:, 0])
    keep = coef[1:] > 0.0
    return _Oscillators(r0=float(coef[0]) + floor, a=coef[1:][keep], w=w[keep])


def _realised(modulus: Modulus, lo: float, hi: float,
          constant_loss: Literal["refuse", "fit"]) -> tuple[_Oscillators, MaterialRealisation]:
    loss = _loss_at_rest(modulus)
    is_constant = loss > CONSTANT_LOSS_TOL
    if is_constant and constant_loss == "refuse":
        raise InputError(constant_loss_refusal(modulus.name, loss))
    lo, hi = _band(modulus, lo, hi)
    osc = _fit(modulus, lo, hi)
    decades = np.log10(hi / lo)
    f = np.geomspace(lo, hi, max(200, int(np.ceil(ERROR_POINTS_PER_DECADE * decades))))
    target = modulus.ratio(f)
    err = float(np.max(np.abs(osc.ratio(f) - target) / np.abs(target)))
    info = MaterialRealisation(name=modulus.name, band_hz=(lo, hi), n_internal=0,
                               n_oscillators=int(osc.a.size), max_relative_error=err,
                               constant_loss=is_constant)
    return osc, info


def _subspace(term: ModulusTerm) -> tuple[FloatArray, FloatArray]:
    """``R, L`` with ``K_j = R diag(L) R^T``, ``L > 0`` (the term's positive subspace)."""
    k = np.asarray(term.K.toarray() if hasattr(term.K, "toarray") else term.K, dtype=float)
    lam, vec = np.linalg.eigh(0.5 * (k + k.T))
    top = float(np.max(np.abs(lam), initial=0.0))
    if np.any(lam < -1e-8 * max(top, 1e-300)):
        raise InputError(f"{term.modulus.name} stiffness term is not positive "
                         f"semi-definite (eigenvalue {float(lam.min()):g})")
    keep = lam > RANK_TOL * top
    return vec[:, keep], lam[keep]


def _blocks(system: SecondOrderSystem, arms: list[_Oscillators],
            subspaces: list[tuple[FloatArray, FloatArray]]
            ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, list[str]]:
    """The realised ``M, C, K``, the output map ``Cd`` and the internal coordinates' names.

    A term's output share ``Cd_j`` (reactions through the material) follows the same
    elimination: ``(r_0 + sum a_k - 1) Cd_j`` on the physical coordinates and ``-a_k
    Cd_j R`` on minioscillator ``k``'s, so ``y = (Cd + (r(s) - 1) Cd_j) q``.
    """
    n = system.n_dofs
    K_pp = np.array(system.K, dtype=float)
    Cd_p = np.array(system.Cd, dtype=float)
    diag: list[FloatArray] = [np.zeros((3, 0))]  # rows: mass, damping, stiffness
    couple: list[FloatArray] = [np.zeros((n, 0))]
    out: list[FloatArray] = [np.zeros((system.n_outputs, 0))]
    names: list[str] = []
    for j, (term, arm, (R, L)) in enumerate(zip(system.moduli, arms, subspaces, strict=True)):
        unrelaxed = arm.r0 + float(arm.a.sum()) - 1.0
        K_pp += unrelaxed * np.asarray(term.K, dtype=float)
        if term.Cd is not None:
            Cd_p += unrelaxed * np.asarray(term.Cd, dtype=float)
        for k, (a, w) in enumerate(zip(arm.a, arm.w, strict=True)):
            diag.append(np.vstack([a / w ** 2 * L, 2.0 * ZETA * a / w * L, a * L]))
            couple.append(-a * R * L)
            out.append(np.zeros((system.n_outputs, L.size)) if term.Cd is None
                       else -a * np.asarray(term.Cd, dtype=float) @ R)
            names += [f"visco{j}_osc{k}_z{i}" for i in range(L.size)]
    N = n + len(names)
    M, C, K = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
    M[:n, :n], C[:n, :n], K[:n, :n] = system.M, system.C, K_pp
    i = np.arange(n, N)
    M[i, i], C[i, i], K[i, i] = np.hstack(diag)
    K[:n, n:] = np.hstack(couple)
    K[n:, :n] = K[:n, n:].T
    return M, C, K, np.hstack([Cd_p, *out]), names


def _pad(a: FloatArray, rows: int, cols: int) -> FloatArray:
    """``a`` with zero rows and columns added to ``(rows, cols)``."""
    out = np.zeros((rows, cols))
    out[:a.shape[0], :a.shape[1]] = a
    return out


def _pad_map(a: FloatArray | None, rows: int, cols: int) -> FloatArray | None:
    """:func:`_pad` of an optional map."""
    return None if a is None else _pad(a, rows, cols)


def realise(system: SecondOrderSystem, *, f_min_hz: float, f_max_hz: float,
            constant_loss: Literal["refuse", "fit"] = "refuse"
            ) -> tuple[SecondOrderSystem, RealisationReport]:
    """A system without ``moduli`` whose frequency response is ``system``'s ``K(f)`` over
    ``[f_min_hz, f_max_hz]``, with internal coordinates (``internal_dofs``) after the
    physical ones, and the report of each material's realisation.

    ``constant_loss``: ``"refuse"`` (run-ups, impulses, control) or ``"fit"``
    (minioscillators fitted over the band all the same, stated in the report). An elastic
    system is returned as it is, with an empty report. Dense (a sparse system is made
    dense first, bounded); at most :data:`MAX_INTERNAL_DOFS` internal coordinates.
    """
    lo, hi = check_positive("f_min_hz", f_min_hz), check_positive("f_max_hz", f_max_hz)
    if not hi > lo:
        raise InputError(f"f_max_hz must be > f_min_hz ({lo:g} Hz), got {hi!r}")
    if constant_loss not in ("refuse", "fit"):
        raise InputError(f"constant_loss must be 'refuse' or 'fit', got {constant_loss!r}")
    if not system.is_viscoelastic:
        return system, RealisationReport(materials=(), n_internal=0)
    system = system.dense()
    found = [_realised(t.modulus, lo, hi, constant_loss) for t in system.moduli]
    arms = [a for a, _ in found]
    subspaces = [_subspace(t) for t in system.moduli]
    infos = tuple(replace(info, n_internal=int(a.a.size * L.size))
                  for (a, info), (_, L) in zip(found, subspaces, strict=True))
    total = sum(i.n_internal for i in infos)
    if total > MAX_INTERNAL_DOFS:
        raise InputError(f"{system.name}: the realisation over {lo:g} .. {hi:g} Hz needs "
                         f"{total} internal coordinates, at most {MAX_INTERNAL_DOFS} allowed "
                         "(MAX_INTERNAL_DOFS): reduce the model first (a modal basis) or "
                         "narrow the band")
    M, C, K, Cd, names = _blocks(system, arms, subspaces)
    n, N = system.n_dofs, system.n_dofs + len(names)
    eye = np.eye(n, N)
    basis = system.basis
    if basis is not None:
        basis = ModalBasis(vectors=np.hstack([basis.vectors, np.zeros(
            (basis.vectors.shape[0], N - n))]), parent_dofs=basis.parent_dofs,
            frequencies_hz=np.concatenate([basis.frequencies_hz, np.zeros(N - n)]),
            n_modes=basis.n_modes)
    out = replace(
        system, M=M, C=C, K=K, G1=_pad(np.asarray(system.G1, float), N, N),
        dofs=system.dofs + tuple(names), B=_pad(system.B, N, system.n_inputs),
        Cd=Cd, Cv=_pad(system.Cv, system.n_outputs, N),
        Ca=_pad(system.Ca, system.n_outputs, N),
        rotor_map=_pad_map(system.rotor_map, 6, N),
        wheel_map=_pad_map(system.wheel_map, 5, N),
        fe=None if system.fe is None else system.fe.projected(eye),
        basis=basis, moduli=(), internal_dofs=tuple(range(n, N)))
    return out, RealisationReport(materials=infos, n_internal=N - n)
