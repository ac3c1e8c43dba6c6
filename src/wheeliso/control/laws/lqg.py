"""LQR state feedback with a Kalman-filter observer (LQG) on the reduced modal plant.

Designed by scipy's Riccati solver (python-control's ``lqr``, ``lqe`` with
``method="scipy"``, step for step, without importing it) on the plant of
:func:`~wheeliso.control.laws.law.plant_state_space` at one design speed (the Ritz basis of
the study, :func:`~wheeliso.control.study.basis.control_basis`), then used as a fixed
controller (:class:`~wheeliso.control.laws.output_feedback.OutputFeedback`) at every speed.

**Cost** (weights from the design file)::

    J = E[ y_F^T W_F y_F + rho V_a^T V_a ],   y_F = C_F X + D_F V_a

``y_F`` the forces at O (``Fx_out, Fy_out, Fz_out``, weight ``force_weight`` [1/N^2]),
``rho`` = ``voltage_weight`` [1/V^2] on every actuator voltage. Hence
``Q = C_F^T W_F C_F``, ``N = C_F^T W_F D_F``, ``R = rho I + D_F^T W_F D_F``.

**Noise assumptions.** Process noise: white forces at the wheel's centre of mass on
``Fx, Fy, Fz`` (the inputs the imbalance loads), independent, each of intensity
``process_noise`` [N^2 s] (``E[w(t) w(t')] = W delta(t - t')``; one-sided PSD ``2 W``
[N^2/Hz]). Sensor noise: white on every current-amplifier voltage ``V_s``, independent,
intensity ``sensor_noise`` [V^2 s]. The controller reads ``V_s`` (velocity sensors);
:func:`noise_rms` gives the RMS force at O the sensor noise alone causes in closed loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from wheeliso.control.laws.law import LoopPlant, plant_state_space
from wheeliso.control.laws.output_feedback import OutputFeedback, closed_matrices
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError, check_positive
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["LQGDesign", "LQGProblem", "lqg_problem", "lqg_controller", "noise_rms",
           "FORCES_AT_O", "NOISE_INPUTS"]

#: The outputs the cost weighs and the inputs the process noise enters.
FORCES_AT_O = ("Fx_out", "Fy_out", "Fz_out")
NOISE_INPUTS = ("Fx", "Fy", "Fz")


@dataclass(frozen=True)
class LQGDesign:
    """What a design file asks of LQG (``[control.lqg]`` or a ``[[control.compare]]`` row).

    ``force_weight`` [1/N^2], ``voltage_weight`` [1/V^2], ``process_noise`` [N^2 s],
    ``sensor_noise`` [V^2 s] (module docstring); ``n_modes`` the design model's size
    (:func:`design_plant`; ``None``: the whole plant given, the study's Ritz basis).
    Defaults: the forces weighed at 1/N^2 against 1e-4/V^2 (1 N is worth 100 V), 1 N^2 s
    of force noise against 1e-2 V^2 s on each sensor (a slow observer: on the paper's
    platform this keeps the law stable from 0 to 4000 rpm, while 1e-6 V^2 s does not).
    """

    force_weight: float = 1.0
    voltage_weight: float = 1.0e-4
    process_noise: float = 1.0
    sensor_noise: float = 1.0e-2
    n_modes: int | None = None
    name: str = "lqg"
    where: str = "control.lqg"

    def __post_init__(self) -> None:
        for key in ("force_weight", "voltage_weight", "process_noise", "sensor_noise"):
            check_positive(f"{self.where}.{key}", getattr(self, key))
        if self.n_modes is not None and (isinstance(self.n_modes, bool) or not isinstance(
                self.n_modes, int) or self.n_modes < 1):
            raise InputError(f"{self.where}.n_modes = {self.n_modes!r}: a whole number >= 1")

    def describe(self) -> str:
        """One line of the design's parameters."""
        return (f"LQG, W_F = {self.force_weight:g} 1/N^2, rho = {self.voltage_weight:g} "
                f"1/V^2, W = {self.process_noise:g} N^2 s, V = {self.sensor_noise:g} V^2 s")

    def design(self, system: SecondOrderSystem, loops: FeedbackLoops,
               speed: float) -> OutputFeedback:
        """The LQG controller of ``system`` at ``speed`` [rad/s]."""
        red, red_loops = (system, loops) if self.n_modes in (None, system.n_dofs) else (
            design_plant(system, loops, self.n_modes, self.where))
        return lqg_controller(lqg_problem(plant_state_space(red, red_loops, speed), self),
                              self)


def design_plant(system: SecondOrderSystem, loops: FeedbackLoops, n_modes: int,
                 where: str = "control.lqg") -> tuple[SecondOrderSystem, FeedbackLoops]:
    """The design model: the ``n_modes`` lowest coordinates of a modal (Ritz) plant.

    ``system`` must be modal (``M = I``, ``K`` diagonal, ascending: the study's
    :func:`~wheeliso.control.study.basis.control_basis`); truncating it keeps the Riccati
    equations well conditioned (the static shapes of the basis sit at kHz). The
    neglected coordinates are the spillover the speed-range check then sees.
    """
    M, K = system.dense().M, system.dense().K
    n = system.n_dofs
    off = K - np.diag(np.diag(K))
    if np.abs(M - np.eye(n)).max() > 1e-8 or np.abs(off).max() > 1e-8 * np.abs(K).max():
        raise InputError(f"{where}: the design plant must be modal (M = I, K diagonal), "
                         f"got {system.name}")
    if n_modes > n:
        raise InputError(f"{where}.n_modes = {n_modes}: the plant has {n} coordinates")
    keep = np.sort(np.argsort(np.diag(K), kind="stable")[:n_modes])
    d = system.dense()
    sub = SecondOrderSystem.build(
        M=d.M[np.ix_(keep, keep)], C=d.C[np.ix_(keep, keep)], K=d.K[np.ix_(keep, keep)],
        G1=d.G1[np.ix_(keep, keep)], dofs=[system.dofs[i] for i in keep], B=d.B[keep],
        inputs=list(system.inputs), Cd=d.Cd[:, keep], Cv=d.Cv[:, keep], Ca=d.Ca[:, keep],
        outputs=list(system.outputs),
        rotor_map=None if system.rotor_map is None else system.rotor_map[:, keep],
        name=f"{system.name} (design model, {n_modes} modes)")
    return sub, FeedbackLoops(loops.S_v[:, keep], loops.B_a[keep], loops.names)


@dataclass(frozen=True, eq=False)
class LQGProblem:
    """The weighted problem on plant ``plant``: LQR ``Q, R, N``; Kalman ``G`` (noise
    input map), ``QN``, ``RN``; ``C_F``, ``D_F`` the weighted forces' rows."""

    plant: LoopPlant
    Q: FloatArray
    R: FloatArray
    N: FloatArray
    G: FloatArray
    QN: FloatArray
    RN: FloatArray
    C_F: FloatArray
    D_F: FloatArray


def lqg_problem(p: LoopPlant, d: LQGDesign) -> LQGProblem:
    """Cost and noise matrices of :class:`LQGDesign` ``d`` on ``p``."""
    missing = [o for o in FORCES_AT_O if o not in p.system.outputs] + [
        i for i in NOISE_INPUTS if i not in p.system.inputs]
    if missing:
        raise InputError(f"{d.where}: the plant lacks {', '.join(missing)}")
    rows = [p.system.outputs.index(o) for o in FORCES_AT_O]
    Cf, Df = p.C[rows], p.D_va[rows]
    k = p.B_va.shape[1]
    Q = d.force_weight * Cf.T @ Cf
    N = d.force_weight * Cf.T @ Df
    R = d.voltage_weight * np.eye(k) + d.force_weight * Df.T @ Df
    G = p.B[:, [p.system.inputs.index(i) for i in NOISE_INPUTS]]
    QN = d.process_noise * np.eye(len(NOISE_INPUTS))
    RN = d.sensor_noise * np.eye(k)
    return LQGProblem(p, Q, R, N, G, QN, RN, Cf, Df)


def lqg_controller(prob: LQGProblem, d: LQGDesign) -> OutputFeedback:
    """``x' = (A - B_va K - L S_vel) x + L V_s``, ``V_a = -K x`` (``K`` and ``L`` from the
    two Riccati equations: :func:`lqr_gain`, :func:`lqe_gain`); an observer, so its
    anti-windup map is ``B_va`` (:mod:`wheeliso.control.laws.anti_windup`)."""
    p = prob.plant
    try:
        K = lqr_gain(p.A, p.B_va, prob.Q, prob.R, prob.N)
        L = lqe_gain(p.A, prob.G, p.S_vel, prob.QN, prob.RN)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise InputError(f"{d.where}: the LQG Riccati equations have no stabilising "
                         f"solution ({exc}); change the weights") from None
    K, L = np.asarray(K, dtype=float), np.asarray(L, dtype=float)
    A_k = p.A - p.B_va @ K - L @ p.S_vel
    k = p.B_va.shape[1]
    return OutputFeedback(A_k, L, -K, np.zeros((k, k)), sensor="velocity",
                          label=d.name, details=d.describe().removeprefix("LQG, "),
                          state_prefix="xhat", B_w=p.B_va)


def lqr_gain(A: FloatArray, B: FloatArray, Q: FloatArray, R: FloatArray,
             N: FloatArray) -> FloatArray:
    """The state-feedback gain ``K`` of ``lqr`` with cross weight ``N``: python-control's
    ``lqr(A, B, Q, R, N, method="scipy")`` operation for operation (scipy's generalised
    CARE with ``E = I``, then ``K = R^-1 (B^T X E + N^T)``), without importing
    python-control and ``scipy.signal`` (about 2 s of CPU, issue 28)."""
    E = np.eye(A.shape[0])
    X = scipy.linalg.solve_continuous_are(A, B, Q, R, s=N, e=E)
    return np.asarray(np.linalg.solve(R, B.T @ X @ E + N.T), dtype=float)


def lqe_gain(A: FloatArray, G: FloatArray, C: FloatArray, QN: FloatArray,
             RN: FloatArray) -> FloatArray:
    """The Kalman gain ``L`` of python-control's ``lqe(A, G, C, QN, RN, method="scipy")``,
    operation for operation: the dual CARE ``(A^T, C^T, G QN G^T, RN)``, ``L = (RN^-1 C P)^T``."""
    At, Ct = np.array(A.T, ndmin=2), np.array(C.T, ndmin=2)
    P = scipy.linalg.solve_continuous_are(At, Ct, G @ QN @ G.T, RN)
    return np.asarray(np.linalg.solve(RN, Ct.T @ P).T, dtype=float)


def noise_rms(system: SecondOrderSystem, loops: FeedbackLoops, law: OutputFeedback,
              speed: float, sensor_noise: float, outputs: tuple[str, ...] = FORCES_AT_O,
              ) -> dict[str, float]:
    """RMS [output units] of ``outputs`` caused by white sensor noise of intensity
    ``sensor_noise`` [V^2 s] on every ``V_s`` read by ``law``, closed loop at ``speed``.

    The noise enters the controller as ``x_c' += B_k n`` (and ``V_a += g D_k n``);
    ``rms^2 = diag(C P C^T)`` with ``A P + P A^T + B_n W B_n^T = 0``. Needs ``D_k = 0``
    (else the RMS of white noise through a feedthrough is infinite).
    """
    if np.any(law.D_k != 0) or law.n_states == 0:
        raise InputError(f"noise RMS needs a strictly proper controller, {law.label} is not")
    p = plant_state_space(system, loops, speed)
    A, _, C, _ = closed_matrices(p, law)
    n2 = p.A.shape[0]
    Bn = np.vstack([np.zeros((n2, loops.n_pairs)), law.B_k])
    if np.max(np.linalg.eigvals(A).real) >= 0:
        raise InputError(f"{law.label} is unstable at {speed:g} rad/s: no noise RMS")
    P = scipy.linalg.solve_continuous_lyapunov(A, -sensor_noise * Bn @ Bn.T)
    idx = [system.outputs.index(o) for o in outputs]
    var = np.einsum("ij,jk,ik->i", C[idx], P, C[idx])
    return {o: float(np.sqrt(max(v, 0.0))) for o, v in zip(outputs, var, strict=True)}
