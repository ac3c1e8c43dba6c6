"""H2-optimal output feedback (SLICOT's ``SB10HD``, python-control's ``h2syn``, called
through slycot directly: extra ``h2``).

The generalised plant carries the LQG problem of :mod:`wheeliso.control.laws.lqg` (same
weights, same noise assumptions) in the standard form::

    exogenous w = [w_F (Fx, Fy, Fz), n (sensor noise)]   control u = V_a
    z = [sqrt(W_F) y_F ; sqrt(rho) V_a],                measured y = V_s + sqrt(V) n
    B1 = [G sqrt(W), 0],  D12 = [sqrt(W_F) D_F ; sqrt(rho) I],  D21 = [0, sqrt(V) I]

so the H2 controller minimises the same cost; it is computed by SLICOT's ``SB10HD``
instead of the two Riccati equations of ``lqr``/``lqe`` (an independent check of the
LQG law: tests/control/test_laws_lqg_h2.py). Without slycot :func:`h2_available`
returns the reason and the comparison skips the law with that message.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wheeliso.control.laws.anti_windup import observer_windup
from wheeliso.control.laws.law import plant_state_space
from wheeliso.control.laws.lqg import LQGDesign, LQGProblem, lqg_problem
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem

__all__ = ["H2Design", "h2_available", "h2_controller", "H2_UNAVAILABLE"]

#: The message of a skipped H2 law.
H2_UNAVAILABLE = ("H2 synthesis skipped: slycot is not installed (pip install "
                  "'wheeliso[h2]')")


def h2_available() -> str | None:
    """``None`` when slycot's ``sb10hd`` can run, else why not (one line)."""
    try:
        import slycot  # noqa: F401
    except ImportError:
        return H2_UNAVAILABLE
    return None


@dataclass(frozen=True)
class H2Design(LQGDesign):
    """The LQG weights of :class:`~wheeliso.control.laws.lqg.LQGDesign`, synthesised by
    ``h2syn`` (``[control.h2]`` or a ``[[control.compare]]`` row with ``law = "h2"``)."""

    name: str = "h2"
    where: str = "control.h2"

    def describe(self) -> str:
        """One line of the design's parameters."""
        return "H2" + super().describe().removeprefix("LQG")

    def design(self, system: SecondOrderSystem, loops: FeedbackLoops,
               speed: float) -> OutputFeedback:
        """The H2 controller of ``system`` at ``speed`` [rad/s] (needs slycot)."""
        reason = h2_available()
        if reason is not None:
            raise InputError(f"{self.where}: {reason}")
        return h2_controller(lqg_problem(plant_state_space(system, loops, speed), self),
                             self)


def h2_controller(prob: LQGProblem, d: H2Design) -> OutputFeedback:
    """``h2syn`` on the generalised plant of the module docstring: slycot's ``sb10hd``
    with python-control's arguments, without importing python-control (about 2 s of CPU
    with ``scipy.signal``, issue 28). SB10HD's central
    controller is an observer of the plant in its coordinates (checked by
    :func:`~wheeliso.control.laws.anti_windup.observer_windup`), so its anti-windup map is
    ``B_va``."""
    from slycot import sb10hd  # the routine of python-control's h2syn, called directly

    p = prob.plant
    n, k = p.A.shape[0], p.B_va.shape[1]
    nw, nf = prob.G.shape[1], prob.C_F.shape[0]
    B1 = np.hstack([prob.G * np.sqrt(d.process_noise), np.zeros((n, k))])
    C1 = np.vstack([np.sqrt(d.force_weight) * prob.C_F, np.zeros((k, n))])
    D12 = np.vstack([np.sqrt(d.force_weight) * prob.D_F, np.sqrt(d.voltage_weight) * np.eye(k)])
    D21 = np.hstack([np.zeros((k, nw)), np.sqrt(d.sensor_noise) * np.eye(k)])
    B = np.hstack([B1, p.B_va])
    C = np.vstack([C1, p.S_vel])
    D = np.block([[np.zeros((nf + k, nw + k)), D12], [D21, np.zeros((k, k))]])
    try:
        out = sb10hd(n, B.shape[1], C.shape[0], k, k, p.A, B, C, D)
    except Exception as exc:  # slycot raises its own error types
        raise InputError(f"{d.where}: h2syn failed ({exc}); change the weights") from None
    Ak, Bk, Ck, Dk = (np.asarray(m, dtype=float) for m in out[:4])
    return OutputFeedback(Ak, Bk, Ck, Dk, sensor="velocity", label=d.name,
                          details=d.describe().removeprefix("H2, "), state_prefix="xk",
                          B_w=observer_windup(p, Ak, Bk, Ck, Dk))
