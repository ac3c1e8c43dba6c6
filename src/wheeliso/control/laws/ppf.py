"""Positive position feedback (PPF): a second-order filter per loop tuned to one mode.

PPF (Goh & Caughey 1985; Fanson & Caughey 1990, AIAA J. 28(4) 717-724) feeds the
position-like sensor signal ``z_i = S_pos X`` (the charge of the sensor layer, here the
time integral of the current-amplifier voltage ``V_s``) through a lightly damped filter
per loop and back, with positive sign, to the actuator of the same pair::

    eta_i'' + 2 zeta_f w_f eta_i' + w_f^2 eta_i = w_f^2 z_i,     V_a,i = sigma_i G eta_i

``sigma_i = sign(s_i . b_i)`` makes the loop positive position feedback for either sign
convention of the pair (``s_i`` the sensor row of ``S_v``, ``b_i`` the actuator column
of ``B_a``). On one mode ``xi`` (``w``, shape ``phi`` with unit kinetic energy) the loops
reduce to the standard single-mode form of Fanson & Caughey::

    xi'' + w^2 xi = g w^2 eta,   eta'' + 2 zeta_f w_f eta' + w_f^2 eta = w_f^2 xi,
    g = G c / w^2,   c = Re(phi^H B_a diag(sigma) S_v phi) > 0

stable for ``0 < g < 1`` (the static stiffness ``w^2 w_f^2 (1 - g)`` stays positive).

**Tuning rule (double pole).** Matching the closed-loop characteristic polynomial
``(s^2 + w^2)(s^2 + 2 zeta_f w_f s + w_f^2) - g w^2 w_f^2`` to ``(s^2 + 2 zeta w s + w^2)^2``
term by term gives, for a chosen ``g``::

    w_f = w / sqrt(1 - g),    zeta_f = sqrt(g),    zeta = sqrt(g / (1 - g)) / 2

(both closed-loop pairs at the mode's frequency with the same damping ``zeta``: the
pole-placement design of PPF, the equal-damping point). This is the "maximum damping"
criterion of Paknejad et al., "A novel design of positive position feedback controller
based on maximum damping and H2 optimization", J. Vib. Control (2020). The reachability of a
chosen PPF pole placement is treated in Vibration 5(4) (2022) 641-658,
doi:10.3390/vibration5040038. The closed form itself is derived in docs/control.md.
``frequency_hz`` / ``damping`` override ``w_f`` / ``zeta_f``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from wheeliso.analysis.modal import modal
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError, check_finite
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["PPFTuning", "ppf_tuning", "PPFDesign", "ppf_filter", "static_gain_limit"]


@dataclass(frozen=True)
class PPFTuning:
    """The double-pole tuning for gain ``g``: filter frequency over the mode's
    ``frequency_ratio`` = ``w_f / w``, filter damping ``filter_damping`` = ``zeta_f``
    and the damping ratio both closed-loop pairs reach, ``closed_loop_damping``."""

    g: float
    frequency_ratio: float
    filter_damping: float
    closed_loop_damping: float


def ppf_tuning(g: float, where: str = "control.ppf") -> PPFTuning:
    """The double-pole PPF tuning for the nondimensional gain ``0 < g < 1``."""
    g = check_finite(f"{where}.gain", g)
    if not 0.0 < g < 1.0:
        raise InputError(f"{where}.gain = {g:g}: the PPF gain g must lie in (0, 1) "
                         "(g >= 1 makes the loop statically unstable)")
    return PPFTuning(g, 1.0 / np.sqrt(1.0 - g), float(np.sqrt(g)),
                     float(0.5 * np.sqrt(g / (1.0 - g))))


@dataclass(frozen=True)
class PPFDesign:
    """What a design file asks of PPF (``[control.ppf]`` or a ``[[control.compare]]`` row).

    ``gain`` the nondimensional ``g`` on the target mode; ``mode`` the target, 1-based
    in frequency order at the design speed (``None``: the mode nearest the spin
    frequency there, the one the imbalance excites); ``frequency_hz`` / ``damping``
    replace the tuned filter frequency / damping.
    """

    gain: float = 0.05
    mode: int | None = None
    frequency_hz: float | None = None
    damping: float | None = None
    name: str = "ppf"
    where: str = "control.ppf"

    def __post_init__(self) -> None:
        w = self.where
        ppf_tuning(self.gain, w)
        if self.mode is not None and (isinstance(self.mode, bool) or self.mode < 1):
            raise InputError(f"{w}.mode = {self.mode!r}: a mode number >= 1")
        if self.frequency_hz is not None and not check_finite(
                f"{w}.frequency_hz", self.frequency_hz) > 0:
            raise InputError(f"{w}.frequency_hz = {self.frequency_hz:g}: must be > 0")
        if self.damping is not None and not 0 < check_finite(
                f"{w}.damping_ratio", self.damping) < 1:
            raise InputError(f"{w}.damping_ratio = {self.damping:g}: must lie in (0, 1)")

    def describe(self) -> str:
        """One line of the design's parameters."""
        mode = "nearest the spin frequency" if self.mode is None else f"mode {self.mode}"
        return f"PPF on {mode}, g = {self.gain:g}"

    def design(self, system: SecondOrderSystem, loops: FeedbackLoops,
               speed: float) -> OutputFeedback:
        """The PPF controller tuned on ``system`` at ``speed`` [rad/s]."""
        m = modal(system, speed)
        freqs = np.abs(m.eigenvalues)
        if freqs.size == 0:
            raise InputError(f"{self.where}: the plant has no vibration mode to tune to")
        if self.mode is None:
            idx = int(np.argmin(np.abs(m.eigenvalues.imag - abs(speed))))
        elif self.mode > freqs.size:
            raise InputError(f"{self.where}.mode = {self.mode}: the plant has "
                             f"{freqs.size} vibration modes at the design speed")
        else:
            idx = self.mode - 1
        w, phi = float(freqs[idx]), m.shapes[:, idx]
        sigma = np.sign(np.einsum("ij,ji->i", loops.S_v, loops.B_a))
        sigma[sigma == 0] = 1.0
        c = float(np.real(np.conj(phi) @ loops.B_a @ (sigma[:, None] * loops.S_v) @ phi))
        if not c > 0:
            raise InputError(f"{self.where}.mode = {idx + 1}: the loops do not reach this "
                             f"mode ({w / 2 / np.pi:.3g} Hz), nothing to tune to")
        t = ppf_tuning(self.gain, self.where)
        wf = t.frequency_ratio * w if self.frequency_hz is None else 2 * np.pi * self.frequency_hz
        zf = t.filter_damping if self.damping is None else self.damping
        G = self.gain * w**2 / c
        G_max = static_gain_limit(system, loops, sigma)
        if G >= G_max:
            raise InputError(
                f"{self.where}.gain = {self.gain:g} on mode {idx + 1} needs G = {G:.4g}, above "
                f"the static stability limit {G_max:.4g} of K - G P (at most g = "
                f"{self.gain * G_max / G:.3g} on this mode)")
        details = (f"mode {idx + 1} at {w / 2 / np.pi:.3f} Hz, g = {self.gain:g}, filter "
                   f"{wf / 2 / np.pi:.3f} Hz, zeta_f = {zf:.3f}, G = {G:.4g} V/(V s)")
        return ppf_filter(loops.n_pairs, wf, zf, G * sigma, label=self.name, details=details)


def static_gain_limit(system: SecondOrderSystem, loops: FeedbackLoops,
                      sigma: FloatArray) -> float:
    """The largest ``G`` keeping the static stiffness ``K - G P`` positive definite,
    ``P = sym(B_a diag(sigma) S_v)`` (the filters pass ``z`` unchanged at DC). Below it
    the collocated loops are stable at every speed (the gyroscopic forces do no work);
    ``inf`` when ``P`` has no positive direction."""
    d = system.dense()
    P = loops.B_a @ (sigma[:, None] * loops.S_v)
    P = 0.5 * (P + P.T)
    mu = scipy.linalg.eigh(P, d.K, eigvals_only=True)
    return float(1.0 / mu.max()) if mu.max() > 0 else float("inf")


def ppf_filter(k: int, wf: float, zf: float, gains: FloatArray, *, label: str = "ppf",
               details: str = "") -> OutputFeedback:
    """``k`` identical PPF filters ``w_f^2 / (s^2 + 2 zeta_f w_f s + w_f^2)`` with output
    gains ``gains`` (signs included) on the position signal; states ``[eta, eta']``."""
    eye, zero = np.eye(k), np.zeros((k, k))
    A = np.block([[zero, eye], [-wf**2 * eye, -2 * zf * wf * eye]])
    B = np.vstack([zero, wf**2 * eye])
    C = np.hstack([np.diag(np.asarray(gains, dtype=float)), zero])
    return OutputFeedback(A, B, C, zero, sensor="position", label=label, details=details,
                          state_prefix="eta")
