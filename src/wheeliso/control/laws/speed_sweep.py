"""A control law's closed loop at many spin speeds at once: eigenvalues and steady states.

The plant depends on the spin speed ``W`` only through its gyroscopic term,
``M q'' + (C + W G1) q' + K q = B u``, so its first-order matrices
(:meth:`~wheeliso.models.system.SecondOrderSystem.state_matrices`) are affine in ``W``:
``A(W) = A(0) + W dA/dW``, and so are the output maps ``C(W)`` (through ``Ca``); ``B``
and ``D`` do not depend on it. The laws here close that plant with fixed matrices
(:class:`~wheeliso.control.laws.law.VelocityFeedback`: a constant ``C_c``;
:class:`~wheeliso.control.laws.output_feedback.OutputFeedback`: a controller designed once),
so their closed loops are affine in ``W`` too. Each matrix at ``W`` is then the line
through the closings at the two ends of the speed range,
``X(W) = X_lo + t (X_hi - X_lo)``, ``t = (W - W_lo) / (W_hi - W_lo)``: two closings
instead of one per speed, and one batched LAPACK call for a stack of speeds instead of a
Python loop. The line is exact in exact arithmetic; in floating point the entries agree
with a closing at ``W`` to a few units of round-off of the larger end.

Any other :class:`~wheeliso.control.laws.law.ControlLaw` (a user's law may schedule its
gains with speed) is closed at every speed as before.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.response import harmonic_response
from wheeliso.control.laws.law import ClosedLoop, ControlLaw, VelocityFeedback
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

__all__ = ["affine_in_speed", "sweep_eigenvalues", "sweep_steady_state"]

#: Speeds per batched LAPACK call (a (64, 132, 132) complex stack is 18 MB).
CHUNK = 64


def affine_in_speed(law: ControlLaw) -> bool:
    """Whether ``law``'s closed loop is known to be affine in speed (module docstring):
    exactly the library's velocity feedback and fixed output feedback, not subclasses."""
    return type(law) in (VelocityFeedback, OutputFeedback)


def _ends(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
          s: FloatArray) -> tuple[ClosedLoop, ClosedLoop, float, float]:
    lo, hi = float(s.min()), float(s.max())
    return law.close(system, loops, lo), law.close(system, loops, hi), lo, hi


def _stacks(ends: tuple[ClosedLoop, ClosedLoop, float, float], s: FloatArray,
            chunk: int, w: FloatArray | None = None
            ) -> Iterator[tuple[slice, Any, FloatArray, FloatArray, FloatArray]]:
    """``(rows, A, B, C, D)`` per chunk of speeds ``s``: stacks of the closed loop's
    matrices on the line through its two end closings ``ends`` (:func:`_ends`). With the
    frequencies ``w`` (one per speed), ``i w I - A`` (complex) instead of ``A``: its real
    part ``-(t dA) - A_lo`` formed in place, the same doubles as negating ``A`` made as
    above (and its zero signs: those of ``-A.astype(complex) + 1j w I``)."""
    a, b, lo, hi = ends
    t = (s - lo) / (hi - lo)
    lines = [(x, y - x) for x, y in ((a.A, b.A), (a.B, b.B), (a.C, b.C), (a.D, b.D))]
    n = a.A.shape[0]
    idx = np.arange(n)
    for i in range(0, s.size, chunk):
        rows = slice(i, min(i + chunk, s.size))
        ti = t[rows, None, None]
        out: list[Any] = []
        for j, (x0, dx) in enumerate(lines):
            if j == 0 and w is not None:
                Z = np.empty((ti.shape[0], n, n), dtype=complex)
                re = Z.real
                np.multiply(-ti, dx, out=re)
                re -= x0
                Z.imag[...] = -0.0
                Z[:, idx, idx] += 1j * w[rows, None]
                out.append(Z)
                continue
            m = ti * dx
            m += x0
            out.append(m)
        yield rows, out[0], out[1], out[2], out[3]


def sweep_eigenvalues(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                      speeds: Sequence[float] | FloatArray, *, chunk: int = CHUNK
                      ) -> list[ComplexArray]:
    """The eigenvalues of ``law.close(system, loops, W).A`` (unsorted) at every speed
    ``W`` [rad/s]; batched on the affine line where :func:`affine_in_speed`."""
    s = np.asarray(speeds, dtype=float).reshape(-1)
    if not affine_in_speed(law) or s.size < 3 or s.min() == s.max():
        return [law.close(system, loops, float(W)).eigenvalues() for W in s]
    out: list[ComplexArray] = []
    for _, A, _, _, _ in _stacks(_ends(system, loops, law, s), s, chunk):
        out.extend(np.asarray(np.linalg.eigvals(A), dtype=complex))
    return out


def sweep_steady_state(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                       speeds: Sequence[float] | FloatArray, forcing: ComplexArray, *,
                       frequencies: Sequence[float] | FloatArray | None = None,
                       chunk: int = CHUNK) -> tuple[ComplexArray, tuple[str, ...]]:
    """Complex steady outputs ``Y`` (n_speeds, n_outputs) of the closed loop at every
    speed ``W`` [rad/s] for ``u = Re(U e^{i w t})``, ``U = forcing[i]`` (in the order of
    ``system.inputs``) and ``w = frequencies[i]`` [rad/s] (default ``W``: synchronous),
    and the output names (the plant's, then ``Vs_*``, ``Va_*``). A speed without forcing
    has ``Y = 0`` (not solved).

    Velocity feedback: its second-order closed loop
    (:meth:`~wheeliso.control.laws.law.VelocityFeedback.second_order`, built once) through
    :func:`~wheeliso.analysis.response.harmonic_response`, the path
    :meth:`~wheeliso.control.laws.law.ClosedLoop.steady_state` takes at each speed. Fixed
    output feedback: ``Y = C X + D U``, ``(i w I - A) X = B U`` solved for stacks of
    speeds on the affine line. Any other law: closed and solved at each speed.
    """
    s_all = np.asarray(speeds, dtype=float).reshape(-1)
    w_all = s_all if frequencies is None else np.asarray(frequencies, dtype=float).reshape(-1)
    F_all = np.asarray(forcing, dtype=complex).reshape(s_all.size, system.n_inputs)
    live = np.flatnonzero(np.any(F_all != 0, axis=1))
    s, w, F = s_all[live], w_all[live], F_all[live]
    if type(law) is VelocityFeedback:
        closed = law.second_order(system, loops)
        names = closed.outputs
        y = (np.asarray(harmonic_response(closed, s, F, frequencies=w).outputs, dtype=complex)
             if s.size else np.zeros((0, len(names)), dtype=complex))
    elif not affine_in_speed(law) or s.size < 3 or s.min() == s.max():
        rows = []
        names = law.close(system, loops, float(s_all[0])).outputs
        for i, W in enumerate(s):
            amps = {n: complex(v) for n, v in zip(system.inputs, F[i], strict=True) if v != 0}
            rows.append(law.close(system, loops, float(W)).steady_state(float(w[i]), amps))
        y = np.asarray(rows, dtype=complex).reshape(s.size, len(names))
    else:
        ends = _ends(system, loops, law, s)
        names = ends[0].outputs
        y = np.empty((s.size, len(names)), dtype=complex)
        for rows_, Z, B, C, D in _stacks(ends, s, chunk, w):  # Z = i w I - A
            U = F[rows_, :, None]
            X = np.linalg.solve(Z, B @ U)
            y[rows_] = (C @ X + D @ U)[:, :, 0]
    Y = np.zeros((s_all.size, len(names)), dtype=complex)
    Y[live] = y
    return Y, names
