"""Anti-windup of laws with states of their own: the controller sees the voltage applied.

A fixed controller on the sensor signal ``z`` (:mod:`wheeliso.control.laws.output_feedback`)::

    x_c' = A_k x_c + B_k z + B_w (sat(V_a) - V_a) / g,     V_a = g (C_k x_c + D_k z)

``B_w`` is how the controller's state responds to the shortfall of its own output, the
anti-windup gain ``Lambda`` of the general linear scheme (Kothare, Campo, Morari & Nett,
"A unified framework for the study of anti-windup designs", Automatica 30(12), 1994,
1869-1883: every linear anti-windup scheme feeds ``sat(u) - u`` back into the controller's
state equation through some such gain). Without saturation the term is zero, so the
linear closed loop does not depend on ``B_w``.

**Observer-based laws** (LQG, H2). Their controller is an observer of the design plant
``X' = A X + B_va V_a``, ``z = S X``, with a gain on its estimate::

    x_c' = A x_c + B_va V_a + L (z - S x_c),     V_a = C_k x_c

i.e. ``A_k = A + B_va C_k - L S``, ``B_k = L``. Written with the voltage the plant
really receives, ``B_va sat(V_a)``, it is the form above with ``B_w = B_va`` (the
observer-based choice of ``Lambda``). Then the estimation error ``e = X - x_c`` of a
plant equal to the design plant obeys ``e' = (A - L S) e`` whatever the voltage, clipped
or not (subtract the two state equations: the ``B_va sat(V_a)`` terms cancel): the
observer stays consistent with the plant, and the saturated loop is the state feedback
``sat(C_k x_c)`` on a correct estimate (tests/control/test_anti_windup.py). Without it
the error equation gains ``-B_va (sat(V_a) - V_a)``: the observer integrates a voltage
the plant never received and its estimate drifts while the amplifiers clip.
:func:`observer_windup` recognises a controller in this form (``lqr`` + ``lqe``, and the
central H2 controller of SLICOT's SB10HD, which comes in the plant's coordinates).

**PPF** needs none: its filters are driven by the sensor signal alone (``B_k z``), not
by ``V_a``; their state is the filtered measurement whatever the amplifier does, so there
is nothing to wind up (``B_w = 0``). Static laws (velocity feedback) have no state.

The gain ``g`` of :class:`~wheeliso.control.laws.output_feedback.OutputFeedback` sits after
the controller (an amplifier): the controller sees the applied voltage referred back to
its own output, ``sat(V_a) / g``, hence the ``1 / g`` (at the designed ``g = 1`` exactly
the observer-based scheme).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.laws.law import LoopPlant

FloatArray = NDArray[np.float64]

__all__ = ["observer_windup", "OBSERVER_FORM_RTOL"]

#: Relative residual of ``A_k - (A + B_va C_k - B_k S)`` below which a controller is taken
#: to be in observer form (the H2 controller of SB10HD: about 1e-17 of ``|A_k|``).
OBSERVER_FORM_RTOL = 1e-9


def observer_windup(p: LoopPlant, A_k: FloatArray, B_k: FloatArray, C_k: FloatArray,
                    D_k: FloatArray) -> FloatArray | None:
    """``B_va`` of the design plant ``p`` when the velocity-sensor controller ``(A_k, B_k,
    C_k, D_k = 0)`` is an observer of it in its own coordinates (module docstring), else
    ``None``."""
    A_k, B_k, C_k = (np.asarray(m, dtype=float) for m in (A_k, B_k, C_k))
    if (A_k.shape != p.A.shape or B_k.shape != p.S_vel.T.shape
            or np.any(np.asarray(D_k) != 0)):
        return None
    res = A_k - (p.A + p.B_va @ C_k - B_k @ p.S_vel)
    scale = max(float(np.abs(A_k).max()), 1e-300)
    if float(np.abs(res).max()) > OBSERVER_FORM_RTOL * scale:
        return None
    return np.array(p.B_va, dtype=float)
