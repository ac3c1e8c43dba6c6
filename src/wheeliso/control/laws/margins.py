"""Stability margins of a control law: per loop (gain, phase) and the multi-loop disk margin.

Every law here is (or is converted to) an
:class:`~wheeliso.control.laws.output_feedback.OutputFeedback` ``V_a = K(s) z`` on the plant
``z = P(s) V_a``, positive feedback. In the negative-feedback convention of
python-control the loop transfer at the plant input is ``L(s) = -K(s) P(s)`` (k x k).

* **Per loop** (:func:`loop_margins`): the loop broken at actuator ``i`` with the others
  closed, ``L_i(s) = -c_i / v_i`` (``v_i`` injected at actuator ``i``, ``c_i`` the
  controller's output ``i``); the crossovers are bracketed on its frequency response on
  :func:`frequency_grid` and refined on the exact response by :func:`crossover_margins`
  (python-control's ``stability_margins`` rule for frequency data, without its spline
  through the samples; no transfer-function polynomials, which are ill-conditioned for
  ~100 states).
* **Disk margin** (:func:`disk_margin`): Seiler, Packard & Gahinet, "An introduction to
  disk margins", IEEE Control Systems Magazine 40(5), 2020, 78-95. For the symmetric
  disk (skew ``sigma = 0``) a stable loop tolerates every simultaneous, independent,
  complex gain ``f_i`` in the disk ``D(alpha) = {(1 + d/2)/(1 - d/2) : |d| < alpha}`` on
  all loops iff ``alpha < 1 / sup_w mu(S - I/2)``, ``S = (I + L)^-1``; here ``mu`` is
  bounded above by ``sigma_max(D (S - I/2) D^-1)`` with the diagonal ``D`` of
  ``scipy.linalg.matrix_balance`` (any diagonal ``D`` bounds ``mu`` from above), so the
  reported ``alpha`` is a guaranteed (conservative) disk margin. ``alpha`` gives the
  gain range ``[(2 - alpha)/(2 + alpha), (2 + alpha)/(2 - alpha)]`` and the phase
  ``+-2 atan(alpha / 2)`` (their section "Disk margins and gain/phase margins"). SISO,
  ``mu`` is ``|S - 1/2|`` exactly.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.optimize import brentq

from wheeliso.control.laws.law import ControlLaw, LoopPlant, VelocityFeedback, plant_state_space
from wheeliso.control.laws.output_feedback import OutputFeedback, closed_matrices
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

__all__ = ["LoopMargin", "DiskMargin", "as_output_feedback", "frequency_grid",
           "crossover_margins", "loop_margins", "disk_margin", "margins_at",
           "disk_margin_from_sensitivity",
           "disk_gain_phase"]


@dataclass(frozen=True)
class LoopMargin:
    """Margins of loop ``loop`` broken at its actuator, the others closed: gain margin
    [dB] (``inf``: none), phase margin [deg] (``inf``: no gain crossover)."""

    loop: str
    gain_margin_dB: float
    phase_margin_deg: float


@dataclass(frozen=True)
class DiskMargin:
    """The symmetric multi-loop disk margin ``alpha`` at ``speed`` [rad/s], the
    frequency of its worst point [Hz] and the gain [dB] / phase [deg] it guarantees."""

    speed: float
    alpha: float
    frequency_hz: float
    gain_margin_dB: float
    phase_margin_deg: float


def as_output_feedback(law: ControlLaw, loops: FeedbackLoops) -> OutputFeedback:
    """``law`` as an :class:`OutputFeedback` (velocity feedback: ``D_k = H``, no states)."""
    if isinstance(law, OutputFeedback):
        return law
    if isinstance(law, VelocityFeedback):
        k = loops.n_pairs
        return OutputFeedback(np.zeros((0, 0)), np.zeros((0, k)), np.zeros((k, 0)),
                              law.gain_matrix(loops), label="velocity")
    raise InputError(f"margins need a linear output-feedback law, got {type(law).__name__}")


def frequency_grid(lam: NDArray[np.generic], n: int = 600) -> FloatArray:
    """Angular frequencies [rad/s]: ``n`` log-spaced points from 0.01 x the lowest to
    10 x the highest pole frequency, plus every pole's ``|Im|`` (the resonance peaks)."""
    lam = np.asarray(lam, dtype=complex)
    mags = np.abs(lam[np.abs(lam) > 0])
    lo, hi = 0.01 * mags.min(), 10.0 * mags.max()
    peaks = np.abs(lam.imag)
    grid = np.concatenate([np.geomspace(lo, hi, n), peaks[peaks > lo]])
    return np.unique(grid)


def _modal_form(A: FloatArray, B: FloatArray, C: FloatArray
                ) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
    """``lam, left, right`` with ``C (s I - A)^-1 B = left diag(1 / (s - lam)) right``."""
    lam, V = np.linalg.eig(A)
    return lam, C @ V, np.linalg.solve(V, B)


def _response(A: FloatArray, B: FloatArray, C: FloatArray, w: FloatArray) -> ComplexArray:
    """``C (i w I - A)^-1 B`` on the grid ``w``, shape (n_w, p, m), by one eigensolution:
    ``left diag(1 / (i w - lam))`` at every frequency stacked into one ``(n_w p, n)``
    matrix, times ``right`` in one product."""
    lam, left, right = _modal_form(A, B, C)
    inv = 1.0 / (1j * w[:, None] - lam[None, :])
    scaled = left[None, :, :] * inv[:, None, :]
    p, n = left.shape
    return (scaled.reshape(w.size * p, n) @ right).reshape(w.size, p, right.shape[1])


def _negative_siso(A: FloatArray, B: FloatArray, C: FloatArray, w: FloatArray
                   ) -> tuple[ComplexArray, Callable[[float], complex]]:
    """``L = -C (s I - A)^-1 B`` (one input and output) on the grid ``w`` and anywhere."""
    lam, left, right = _modal_form(A, B, C)
    coef = -(left[0] * right[:, 0])

    def at(x: float) -> complex:
        return complex(coef @ (1.0 / (1j * x - lam)))

    return np.asarray((1.0 / (1j * w[:, None] - lam[None, :])) @ coef), at


def crossover_margins(w: FloatArray, resp: ComplexArray,
                      at: Callable[[float], complex]) -> tuple[float, float]:
    """Gain margin [-] and phase margin [deg] of the SISO loop transfer ``L`` sampled as
    ``resp`` on the increasing grid ``w`` [rad/s], ``at(w)`` its exact value anywhere.

    The rule of python-control's ``stability_margins`` on frequency data (0.10): phase
    crossovers where ``angle(-L)`` changes sign between grid points with ``Re L <= 0``
    at the first, gain crossovers where ``|L| - 1`` does; each refined by ``brentq``,
    here on the exact ``L`` instead of a spline through the samples; the gain margin
    ``1 / |L|`` closest to 1 in log scale (``inf`` without a crossover) and the phase
    margin ``angle(L) mod 360 - 180`` smallest in magnitude (``inf`` without one).
    """
    arg = np.angle(-resp)
    i180 = np.flatnonzero(np.diff(np.sign(arg)))
    i180 = i180[resp[i180].real <= 0]
    w180 = [brentq(lambda x: float(np.angle(-at(x))), w[i], w[i + 1]) for i in i180]
    with np.errstate(divide="ignore"):
        gms = np.array([1.0 / abs(at(x)) for x in w180])
    ic = np.flatnonzero(np.diff(np.sign(np.abs(resp) - 1.0)))
    wc = [brentq(lambda x: float(abs(at(x)) - 1.0), w[i], w[i + 1]) for i in ic]
    pms = np.array([np.remainder(np.angle(at(x), deg=True), 360.0) - 180.0 for x in wc])
    gm = float("inf")
    if gms.size and not np.isinf(gms).all():
        with np.errstate(divide="ignore"):
            gm = float(gms[np.argmin(np.abs(np.log(gms)))])
    pm = float(pms[np.argmin(np.abs(pms))]) if pms.size else float("inf")
    return gm, pm


def _loop_transfer(p: LoopPlant, law: OutputFeedback, w: FloatArray) -> ComplexArray:
    """``L(i w) = -K(i w) P(i w)`` at the plant input (n_w, k, k)."""
    Z = law.sensor_rows(p)
    P = _response(p.A, p.B_va, Z, w)
    K = np.broadcast_to(law.gain * law.D_k, (w.size, law.n_loops, law.n_loops)).astype(complex)
    if law.n_states:
        K = K + law.gain * _response(law.A_k, law.B_k, law.C_k, w)
    return -np.einsum("wij,wjk->wik", K, P)


def loop_margins(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                 speed: float) -> tuple[LoopMargin, ...]:
    """Gain and phase margins of every loop at ``speed`` [rad/s] (module docstring)."""
    return _loop_margins(*_closed_at(system, loops, law, speed), loops)


def margins_at(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
               speed: float) -> tuple[tuple[LoopMargin, ...], DiskMargin]:
    """:func:`loop_margins` and :func:`disk_margin` at one ``speed`` [rad/s], on one
    plant and one eigensolution of the closed loop (the same floats as each alone)."""
    at = _closed_at(system, loops, law, speed)
    return _loop_margins(*at, loops), _disk_margin(*at, speed)


def _closed_at(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
               speed: float) -> tuple[OutputFeedback, LoopPlant, NDArray[np.generic]]:
    """``law`` as output feedback, the plant at ``speed`` and the closed loop's poles."""
    of = as_output_feedback(law, loops)
    p = plant_state_space(system, loops, speed)
    return of, p, np.linalg.eigvals(closed_matrices(p, of)[0])


def _loop_margins(of: OutputFeedback, p: LoopPlant, lam: NDArray[np.generic],
                  loops: FeedbackLoops) -> tuple[LoopMargin, ...]:
    w = frequency_grid(lam)
    Z = of.sensor_rows(p)
    out = []
    for i, name in enumerate(loops.names):
        keep = np.ones(of.n_loops)
        keep[i] = 0.0
        others = replace(of, C_k=keep[:, None] * of.C_k, D_k=keep[:, None] * of.D_k)
        A = closed_matrices(p, others)[0]
        r = A.shape[0] - p.A.shape[0]
        B = np.concatenate([p.B_va[:, i], np.zeros(r)])[:, None]
        C = of.gain * np.concatenate([of.D_k[i] @ Z, of.C_k[i]])[None, :] if r else (
            of.gain * (of.D_k[i] @ Z)[None, :])
        gm, pm = crossover_margins(w, *_negative_siso(A, B, C, w))
        out.append(LoopMargin(name, _db(gm), _phase_margin(pm)))
    return tuple(out)


def _phase_margin(pm: float) -> float:
    """python-control's ``pm = 180 + phase(L)`` at the gain crossover, with the phase
    taken in (-360, 0]; a crossover at positive phase (a collocated rate loop: ``L``
    positive real) then reads ``pm > 180``. The margin is the distance to -180 deg the
    short way: ``180 - |phase|`` with the phase wrapped to (-180, 180]."""
    if pm is None or not np.isfinite(pm):
        return float("inf")
    phase = (float(pm) - 180.0 + 180.0) % 360.0 - 180.0
    return float(180.0 - abs(phase))


def _db(gm: float | None) -> float:
    if gm is None or not np.isfinite(gm) or gm <= 0:
        return float("inf")
    return float(20.0 * np.log10(gm))


def disk_margin_from_sensitivity(S: NDArray[np.generic]) -> tuple[float, int]:
    """``alpha = 1 / max_w mu_ub(S - I/2)`` and the index of the worst frequency, for
    sensitivities ``S`` of shape (n_w, k, k) of a stable loop."""
    Sc: ComplexArray = np.asarray(S, dtype=complex)
    k = Sc.shape[1]
    M = Sc - 0.5 * np.eye(k)[None]
    if k == 1:
        peak = np.abs(M[:, 0, 0])
    else:
        peak = _balanced_peaks(M)
    j = int(np.argmax(peak))
    return float(1.0 / peak[j]) if peak[j] > 0 else float("inf"), j


def _balanced_peaks(M: ComplexArray) -> FloatArray:
    """Per frequency, the smaller 2-norm (largest singular value) of ``m`` and of its
    diagonal similarity ``D m D^-1`` (Osborne/Parlett-Reinsch balancing on ``|m|``),
    where that can decide the largest over the frequencies.

    The balanced norm is at most the plain one, so it is worked out frequency by frequency
    in decreasing order of the plain norm, and only until the plain norm falls below the
    largest value found: every frequency after is below it either way and keeps its plain
    norm, which cannot change the largest value or where it lies (``np.argmax``'s first
    index among equals: a skipped frequency is strictly below). The few matrix balancings
    (each a Python call of ``scipy.linalg.matrix_balance``) replace one per frequency, 5161
    for the four laws of ``zhou_li_2012_control_laws``."""
    plain = np.linalg.svd(M, compute_uv=False)[:, 0]
    peak = plain.copy()
    best = -np.inf
    for j in np.argsort(-plain, kind="stable"):
        if plain[j] < best:
            break
        _, (scale, _) = scipy.linalg.matrix_balance(np.abs(M[j]), permute=False,
                                                    separate=True)
        bal = M[j] / scale[:, None] * scale[None, :]
        peak[j] = np.minimum(plain[j], np.linalg.svd(bal[None], compute_uv=False)[0, 0])
        best = max(best, peak[j])
    return np.asarray(peak, dtype=np.float64)


def disk_gain_phase(alpha: float) -> tuple[float, float]:
    """Gain margin [dB] and phase margin [deg] of the symmetric disk ``D(alpha)``."""
    if alpha >= 2.0:
        return float("inf"), float(np.degrees(2 * np.arctan(alpha / 2)))
    return (float(20 * np.log10((2 + alpha) / (2 - alpha))),
            float(np.degrees(2 * np.arctan(alpha / 2))))


def disk_margin(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                speed: float) -> DiskMargin:
    """The multi-loop symmetric disk margin at ``speed`` [rad/s] (0 if unstable)."""
    return _disk_margin(*_closed_at(system, loops, law, speed), speed)


def _disk_margin(of: OutputFeedback, p: LoopPlant, lam: NDArray[np.generic],
                 speed: float) -> DiskMargin:
    if not lam.real.max() < 0:
        return DiskMargin(float(speed), 0.0, float("nan"), 0.0, 0.0)
    w = frequency_grid(lam)
    L = _loop_transfer(p, of, w)
    S = np.linalg.inv(np.eye(of.n_loops)[None] + L)
    alpha, j = disk_margin_from_sensitivity(S)
    gm, pm = disk_gain_phase(alpha)
    return DiskMargin(float(speed), alpha, float(w[j] / (2 * np.pi)), gm, pm)
