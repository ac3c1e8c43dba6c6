"""A fixed linear controller from the sensor signals to the actuator voltages.

The laws with dynamics of their own (positive position feedback, LQG, H2) all close the
plant the same way: a state-space controller ``K(s)``

    x_c' = A_k x_c + B_k z,      V_a = g (C_k x_c + D_k z)

driven by the sensor signal ``z`` -- the current-amplifier voltages ``V_s = S_vel X``
(``sensor="velocity"``) or their time integral ``S_pos X = S_v q`` (``"position"``, a
charge amplifier) -- with the plant of :func:`~wheeliso.control.laws.law.plant_state_space`
in positive feedback (the actuator voltage is the controller's output, as in
``V_a = Gc V_s``). ``g`` is the law's scalar :attr:`OutputFeedback.gain` (1 = as
designed); ``with_gain(0)`` is the plant alone, without the controller's states.

The controller is independent of the plant's size, so a law designed on a reduced modal
plant closes the full FE model as well as the Ritz basis (same loops, other dofs).

``B_w`` (optional) is how the controller's state responds to the shortfall of its own
output when the amplifiers clip, ``x_c' += B_w (sat(V_a) - V_a) / g`` (anti-windup:
:mod:`wheeliso.control.laws.anti_windup`); the closed loop carries it as
:attr:`~wheeliso.control.laws.law.ClosedLoop.B_windup`. ``None``: the controller does not see
its output (PPF's filters are driven by the sensor alone).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.laws.law import ClosedLoop, LoopPlant, loop_output_names, plant_state_space
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError, check_finite
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["OutputFeedback", "SENSOR_SIGNALS", "closed_matrices"]

#: The sensor signals a controller can read (see the module docstring).
SENSOR_SIGNALS = ("velocity", "position")


@dataclass(frozen=True, eq=False)
class OutputFeedback:
    """``V_a = g K(s) z``: a state-space controller on the sensor signals (a ControlLaw).

    ``A_k`` (r, r), ``B_k`` (r, k), ``C_k`` (k, r), ``D_k`` (k, k) for ``k`` loops;
    ``r = 0`` is a static law. ``label`` names the law in reports, ``details`` its
    parameters (one line, :meth:`describe`); ``state_prefix`` names its states.
    ``B_w`` (r, k) or ``None``: the anti-windup map (module docstring).
    """

    A_k: FloatArray
    B_k: FloatArray
    C_k: FloatArray
    D_k: FloatArray
    sensor: str = "velocity"
    gain: float = 1.0
    label: str = "output feedback"
    details: str = ""
    state_prefix: str = "xc"
    B_w: FloatArray | None = None

    def __post_init__(self) -> None:
        A, B = np.atleast_2d(self.A_k).astype(float), np.asarray(self.B_k, dtype=float)
        C, D = np.asarray(self.C_k, dtype=float), np.atleast_2d(self.D_k).astype(float)
        r, k = A.shape[0] if A.size else 0, D.shape[0]
        A, B, C = A.reshape(r, r), B.reshape(r, k), C.reshape(k, r)
        if D.shape != (k, k):
            raise InputError(f"controller D_k must be square (k, k), got {D.shape}")
        if not all(np.all(np.isfinite(m)) for m in (A, B, C, D)):
            raise InputError(f"controller of {self.label} has non-finite entries")
        if self.sensor not in SENSOR_SIGNALS:
            raise InputError(f"sensor must be one of {', '.join(SENSOR_SIGNALS)}, got "
                             f"{self.sensor!r}")
        for name, m in (("A_k", A), ("B_k", B), ("C_k", C), ("D_k", D)):
            object.__setattr__(self, name, m)
        if self.B_w is not None:
            W = np.asarray(self.B_w, dtype=float)
            if W.shape != (r, k) or not np.all(np.isfinite(W)):
                raise InputError(f"controller B_w of {self.label} must be finite ({r}, {k}), "
                                 f"got shape {W.shape}")
            object.__setattr__(self, "B_w", W)
        object.__setattr__(self, "gain", check_finite("gain", self.gain))

    @property
    def n_states(self) -> int:
        """The controller's own states ``r``."""
        return int(self.A_k.shape[0])

    @property
    def n_loops(self) -> int:
        """Sensor/actuator pairs ``k`` the controller reads and drives."""
        return int(self.D_k.shape[0])

    def with_gain(self, gain: float) -> OutputFeedback:
        """The same controller scaled by ``gain`` (0: open loop)."""
        return replace(self, gain=gain)

    def describe(self) -> str:
        """E.g. ``"PPF on w2, ..., g = 1"``."""
        tail = f", {self.details}" if self.details else ""
        return f"{self.label}{tail}, gain x{self.gain:g}"

    def close(self, system: SecondOrderSystem, loops: FeedbackLoops,
              speed: float) -> ClosedLoop:
        """The closed loop at ``speed`` [rad/s]: states ``[q, q', x_c]``."""
        if loops.n_pairs != self.n_loops:
            raise InputError(f"{self.label} drives {self.n_loops} loops, the plant has "
                             f"{loops.n_pairs}")
        p = plant_state_space(system, loops, speed)
        A, B, C, D = closed_matrices(p, self)
        states = p.states
        if self.gain != 0.0:
            states = states + tuple(f"{self.state_prefix}{i}" for i in range(self.n_states))
        return ClosedLoop(A, B, C, D, states, system.inputs,
                          system.outputs + loop_output_names(loops), float(speed), system,
                          name=self.label, B_windup=self.windup_rows(p.A.shape[0]))

    def windup_rows(self, n_plant: int) -> FloatArray | None:
        """``B_w / g`` below ``n_plant`` zero rows (the closed loop's :attr:`~wheeliso.
        control.laws.ClosedLoop.B_windup`); ``None`` without ``B_w`` or at gain 0."""
        if self.B_w is None or self.gain == 0.0:
            return None
        return np.vstack([np.zeros((n_plant, self.n_loops)), self.B_w / self.gain])

    def sensor_rows(self, p: LoopPlant) -> FloatArray:
        """``z = Z X``: the rows of the signal the controller reads."""
        return p.S_vel if self.sensor == "velocity" else p.S_pos


def closed_matrices(p: LoopPlant, law: OutputFeedback
                    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``A, B, C, D`` of ``p`` closed by ``law`` (outputs: the plant's, ``V_s``, ``V_a``).

    With ``V_a = g (C_k x_c + D_k Z X)``::

        [X  ]'   [A + g B_va D_k Z   g B_va C_k] [X  ]   [B]
        [x_c]  = [B_k Z              A_k       ] [x_c] + [0] u
    """
    k, m = law.n_loops, p.B.shape[1]
    g, Z = law.gain, law.sensor_rows(p)
    if g == 0.0:  # the plant alone: no voltage, no controller states
        C = np.vstack([p.C, p.S_vel, np.zeros((k, p.A.shape[0]))])
        return p.A, p.B, C, np.vstack([p.D, np.zeros((2 * k, m))])
    r = law.n_states
    va_x = g * law.D_k @ Z          # V_a from the plant states
    va_c = g * law.C_k              # V_a from the controller states
    A = np.block([[p.A + p.B_va @ va_x, p.B_va @ va_c], [law.B_k @ Z, law.A_k]])
    B = np.vstack([p.B, np.zeros((r, m))])
    C = np.vstack([
        np.hstack([p.C + p.D_va @ va_x, p.D_va @ va_c]),
        np.hstack([p.S_vel, np.zeros((k, r))]),
        np.hstack([va_x, va_c]),
    ])
    return A, B, C, np.vstack([p.D, np.zeros((2 * k, m))])
