"""Complex moduli of viscoelastic materials, ``E*(f) = E'(f) (1 + i eta(f))``.

Three models, each a frozen dataclass with ``modulus(frequency_hz)`` (complex, Pa):

- :class:`ConstantLoss`: ``E* = E (1 + i eta)`` at every frequency. It is the usual
  reading of a single-frequency test, and it has no causal time-domain realisation (its
  impulse response starts before the impulse): frequency-domain analyses may use it,
  run-ups and control may not (:meth:`ConstantLoss.prony` says so and names the others).
- :class:`FractionalDerivative`: the four-parameter fractional Zener model of Bagley and
  Torvik (J. Rheol. 27 (1983) 201-210), ``E* = (E_0 + E_inf (i w tau)^alpha) /
  (1 + (i w tau)^alpha)``: relaxed modulus ``E_0`` at low frequency, ``E_inf`` at high
  frequency, a loss peak about ``w tau = (E_0 / E_inf)^(1 / (2 alpha))``.
- :class:`Prony`: the generalised Maxwell model, ``E* = E_inf + sum_k E_k i w tau_k /
  (1 + i w tau_k)``, a spring beside Maxwell arms (spring ``E_k`` in series with a damper
  of time constant ``tau_k``). Each arm is one internal variable in the time domain, so a
  Prony series is the realisation run-ups and control can use.
  :func:`fit_prony` fits one to any model or measured table over a stated frequency band
  and reports the largest error over that band.

Units: Pa, Hz (the keywords say so), s; SI inside.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_positive

__all__ = ["ComplexModulus", "ConstantLoss", "FractionalDerivative", "Prony", "PronyFit",
           "fit_prony"]

#: Relaxation times per decade of frequency in :func:`fit_prony`: two per decade keeps
#: the arms' loss peaks (one decade and a bit wide each) overlapping, so the fitted loss
#: factor has no ripple worth a percent for smooth targets.
ARMS_PER_DECADE = 2
#: The relaxed modulus of a fitted series is at least this fraction of ``|E*|`` at the
#: band's low end, so a mount fitted to any target keeps a static stiffness (a constant
#: loss factor over a band would otherwise fit with none, and the plate would drift).
MIN_RELAXED_FRACTION = 1e-3
#: The widest band :func:`fit_prony` accepts: 12 decades (25 arms; any measured modulus
#: table spans far less).
MAX_FIT_DECADES = 12.0


class ComplexModulus(Protocol):
    """Anything with a complex modulus: a model here, or a measured table
    (:class:`~wheeliso.fe.modulus_table.ModulusTable`)."""

    def modulus(self, frequency_hz: NDArray[np.float64] | float) -> NDArray[np.complex128]:
        """``E*`` [Pa] at ``frequency_hz``."""
        ...


def _frequencies(frequency_hz: NDArray[np.float64] | float) -> NDArray[np.float64]:
    f = np.asarray(frequency_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        raise InputError("frequency_hz must be finite and >= 0 Hz")
    return f


@dataclass(frozen=True)
class ConstantLoss:
    """``E* = E (1 + i eta)``: storage modulus ``E`` [Pa] > 0, loss factor ``eta`` >= 0."""

    E: float
    eta: float

    def __post_init__(self) -> None:
        check_positive("E", self.E)
        check_positive("eta (loss factor)", self.eta, allow_zero=True)

    def modulus(self, frequency_hz: NDArray[np.float64] | float) -> NDArray[np.complex128]:
        """``E*`` [Pa] at ``frequency_hz`` (the same at every frequency)."""
        f = _frequencies(frequency_hz)
        return np.full(f.shape, self.E * (1.0 + 1j * self.eta), dtype=complex)

    def prony(self) -> Prony:
        """Refused: a constant loss factor has no causal time-domain realisation."""
        raise InputError(
            f"a constant loss factor (eta = {self.eta!r}) has no causal time-domain "
            "realisation, so run-ups, impulses, control and the Campbell diagram cannot "
            "use it; use a fractional-derivative or Prony (generalised Maxwell) model, "
            "or fit_prony(...) over the band that matters")


@dataclass(frozen=True)
class FractionalDerivative:
    """The fractional Zener model: ``E_0`` < ``E_inf`` [Pa], ``tau`` [s] > 0, ``0 < alpha
    <= 1`` (``alpha = 1`` is the standard linear solid, one Maxwell arm)."""

    E_0: float
    E_inf: float
    tau: float
    alpha: float

    def __post_init__(self) -> None:
        check_positive("E_0", self.E_0)
        check_positive("tau", self.tau)
        if not (np.isfinite(self.E_inf) and self.E_inf > self.E_0):
            raise InputError(f"E_inf must be finite and > E_0 ({self.E_0!r} Pa), got "
                             f"{self.E_inf!r}: the modulus stiffens with frequency")
        if not (np.isfinite(self.alpha) and 0.0 < self.alpha <= 1.0):
            raise InputError(f"alpha must be in (0, 1], got {self.alpha!r}")

    def modulus(self, frequency_hz: NDArray[np.float64] | float) -> NDArray[np.complex128]:
        """``E*`` [Pa] at ``frequency_hz``."""
        z = (2j * np.pi * _frequencies(frequency_hz) * self.tau) ** self.alpha
        return np.asarray((self.E_0 + self.E_inf * z) / (1.0 + z))


@dataclass(frozen=True)
class Prony:
    """``E* = E_inf + sum_k E_k i w tau_k / (1 + i w tau_k)``: ``E_inf`` [Pa] > 0 the
    relaxed modulus, arms ``E_k`` [Pa] >= 0 with relaxation times ``tau_k`` [s] > 0."""

    E_inf: float
    E_k: tuple[float, ...]
    tau_k: tuple[float, ...]

    def __post_init__(self) -> None:
        check_positive("E_inf", self.E_inf)
        if len(self.E_k) != len(self.tau_k):
            raise InputError(f"a Prony series needs one tau per arm, got {len(self.E_k)} "
                             f"moduli and {len(self.tau_k)} times")
        for k, (e, t) in enumerate(zip(self.E_k, self.tau_k, strict=True)):
            check_positive(f"E_k[{k}]", e, allow_zero=True)
            check_positive(f"tau_k[{k}]", t)

    def modulus(self, frequency_hz: NDArray[np.float64] | float) -> NDArray[np.complex128]:
        """``E*`` [Pa] at ``frequency_hz``."""
        w = 2.0 * np.pi * _frequencies(frequency_hz)
        iwt = 1j * w[..., None] * np.asarray(self.tau_k)
        return np.asarray(self.E_inf + np.sum(np.asarray(self.E_k) * iwt / (1.0 + iwt),
                                              axis=-1))

    def relaxation(self, t_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """The relaxation modulus ``E(t) = E_inf + sum E_k exp(-t / tau_k)`` [Pa]."""
        t = np.asarray(t_s, dtype=float)
        return np.asarray(self.E_inf + np.sum(
            np.asarray(self.E_k) * np.exp(-t[..., None] / np.asarray(self.tau_k)), axis=-1))


@dataclass(frozen=True)
class PronyFit:
    """A Prony series fitted over ``band_hz``, and its largest relative error
    ``|E*_fit - E*| / |E*|`` over the band (checked on a grid four times the fit's)."""

    prony: Prony
    band_hz: tuple[float, float]
    max_relative_error: float


def fit_prony(target: ComplexModulus, *, f_min_hz: float,
              f_max_hz: float) -> PronyFit:
    """Fit a :class:`Prony` series to ``target.modulus`` over ``[f_min_hz, f_max_hz]``.

    Relaxation times are fixed, :data:`ARMS_PER_DECADE` per decade from half a decade
    below the band to half a decade above; the moduli come from non-negative least squares
    on ``E*`` relative to ``|E*|`` (so every frequency counts alike), which keeps each arm
    passive, with the relaxed modulus at least :data:`MIN_RELAXED_FRACTION` of the band's
    lowest ``|E*|``. The error is then measured on a grid four times finer than the fit's.
    """
    lo, hi = check_positive("f_min_hz", f_min_hz), check_positive("f_max_hz", f_max_hz)
    if not hi > lo or np.log10(hi / lo) > MAX_FIT_DECADES:
        raise InputError(f"the fit band must have f_max_hz > f_min_hz and span at most "
                         f"{MAX_FIT_DECADES:g} decades, got {lo!r} .. {hi!r} Hz")
    decades = np.log10(hi / lo)
    n_arms = int(np.ceil((decades + 1.0) * ARMS_PER_DECADE)) + 1
    tau = 1.0 / (2.0 * np.pi * np.geomspace(lo / np.sqrt(10), hi * np.sqrt(10), n_arms))
    f_fit = np.geomspace(lo, hi, 8 * n_arms)
    e_target = target.modulus(f_fit)
    scale = np.abs(e_target)
    iwt = 1j * 2.0 * np.pi * f_fit[:, None] * tau
    basis = np.hstack([np.ones((len(f_fit), 1)), iwt / (1.0 + iwt)]) / scale[:, None]
    a = np.vstack([basis.real, basis.imag])
    b = np.concatenate([(e_target / scale).real, (e_target / scale).imag])
    floor = MIN_RELAXED_FRACTION * float(scale[0])  # E_inf >= floor: a static stiffness
    from scipy.optimize import nnls

    coef, _ = nnls(a, b - floor * a[:, 0])
    coef[0] += floor
    prony = Prony(E_inf=float(coef[0]), E_k=tuple(float(c) for c in coef[1:]),
                  tau_k=tuple(float(t) for t in tau))
    f_check = np.geomspace(lo, hi, 32 * n_arms)
    e_check = target.modulus(f_check)
    err = float(np.max(np.abs(prony.modulus(f_check) - e_check) / np.abs(e_check)))
    return PronyFit(prony=prony, band_hz=(lo, hi), max_relative_error=err)
