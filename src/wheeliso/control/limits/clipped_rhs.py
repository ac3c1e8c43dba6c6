"""The right-hand side and Jacobian the clipped run-up integrates (one evaluation cheap).

:func:`dynamics` gives ``f(t, X) = A(W, W') X + B u + B_va (sat(Va) - Va)`` and its Jacobian
for :mod:`wheeliso.control.limits.clipped`. The arithmetic, element by element, is the one
of writing it out: one product gives ``A0 X``, ``V0 X`` and the non-zero rows of
``A1 X``, ``Aa X`` and ``V1 X`` (``X'`` and ``Va`` are affine in ``W`` and ``W'``; only the
plant's accelerations depend on them), then ``B u`` and the speed terms are added in that
order. What makes an evaluation cheap is only where the results go: the product lands in
a buffer made once (its row blocks are views of it), the speed terms are formed in
buffers of their own and added in place, and the clipping correction is skipped when no
actuator is clipped (then ``sat(Va) - Va`` is exactly zero and so is its image, whose
addition could only turn a derivative of ``-0.0`` into ``+0.0``). The integrator
therefore sees the same numbers as before this arrangement and takes the same steps: the
run-ups of ``zhou_li_2012_actuator_limits`` and of the four laws of
``benchmarks/bench_control_laws.py`` gave the same states to the bit
(tests/control/test_clipped_rhs.py checks the values against the formula written out).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.limits.clipped_inputs import RunUpInputs
from wheeliso.control.limits.clipped_model import ClippedModel
from wheeliso.errors import InputError

FloatArray = NDArray[np.float64]
Function = Callable[[float, FloatArray], FloatArray]

__all__ = ["dynamics"]


def _rows(rows: NDArray[np.intp]) -> NDArray[np.intp] | slice:
    """``rows`` (ascending), as a slice when they are one run."""
    if rows.size and rows[-1] - rows[0] + 1 == rows.size:
        return slice(int(rows[0]), int(rows[-1]) + 1)
    return rows


def _adder(rows: NDArray[np.intp], block: FloatArray
           ) -> Callable[[FloatArray, float], None]:
    """``add(dx, s)``: ``dx[rows] += s * block`` with ``s * block`` formed in a buffer."""
    where, tmp = _rows(rows), np.empty(rows.size)
    multiply, add = np.multiply, np.add
    if isinstance(where, slice):
        def add_slice(dx: FloatArray, s: float) -> None:
            d = dx[where]
            add(d, multiply(block, s, out=tmp), out=d)
        return add_slice

    def add_rows(dx: FloatArray, s: float) -> None:
        dx[where] += multiply(block, s, out=tmp)
    return add_rows


def dynamics(mod: ClippedModel, u: RunUpInputs, limit: float, most: int
             ) -> tuple[Function, Function, list[int]]:
    """``(rhs, jac, count)`` of the run with ``limit`` (inf: linear); ``count[0]`` counts
    the evaluations of either, ``most`` at most
    (:data:`~wheeliso.control.limits.clipped.MAX_SOLVER_EVALUATIONS`)."""
    ns, k = mod.A0.shape[0], mod.V0.shape[0]
    r1, ra, rv = (np.flatnonzero(np.any(m != 0, axis=1)) for m in (mod.A1, mod.Aa, mod.V1))
    stack = np.vstack([mod.A0, mod.V0, mod.A1[r1], mod.Aa[ra], mod.V1[rv]])
    c1, c2, c3, c4 = (int(c) for c in np.cumsum([ns, k, r1.size, ra.size]))
    y = np.empty(stack.shape[0])  # the product's rows, and views of its blocks
    y0, yv, yv1 = y[:c1], y[c1:c2], y[c4:]
    add_w, add_a = _adder(r1, y[c2:c3]), _adder(ra, y[c3:c4])
    B, Vu, Bva = mod.B, mod.Vu, mod.Bva
    vu = bool(np.any(Vu != 0))
    clip = math.isfinite(limit)
    sat, image = np.empty(k), np.empty(ns)
    matmul, add, maximum, minimum, subtract = (np.matmul, np.add, np.maximum, np.minimum,
                                               np.subtract)
    one = u.one
    count = [0]
    last: list[Any] = [None, None]  # the integrator asks for several values at one time

    def at(tk: float) -> tuple[float, float, FloatArray]:
        count[0] += 1
        if count[0] > most:
            raise InputError(f"the clipped run-up needs more than {most} "
                             "solver evaluations (MAX_SOLVER_EVALUATIONS): shorten the run "
                             "(control.clipped_duration_s) or raise the limit "
                             "(control.voltage_limit_V); a law whose own states see the "
                             "commanded voltage (an LQG observer with control.anti_windup "
                             "= false) may chatter when clipped")
        if last[0] != tk:
            last[0], last[1] = tk, one(tk)
        return last[1]

    def rhs(tk: float, x: FloatArray) -> FloatArray:
        W, a, uk = at(tk)
        matmul(stack, x, out=y)
        dx = B @ uk  # a new array each call: the caller may keep it
        add(y0, dx, out=dx)
        add_w(dx, W)
        if a != 0.0:
            add_a(dx, a)
        if clip:
            va = yv
            if vu:
                va = va + Vu @ uk
            if rv.size:
                va[rv] += W * yv1
            volts = va.tolist()
            if max(volts) > limit or min(volts) < -limit:  # else sat(Va) - Va = 0
                maximum(va, -limit, out=sat)
                minimum(sat, limit, out=sat)
                add(dx, matmul(Bva, subtract(sat, va, out=sat), out=image), out=dx)
        return dx

    def jac(tk: float, x: FloatArray) -> FloatArray:
        W, a, uk = at(tk)
        A = mod.A0 + W * mod.A1 + a * mod.Aa
        if not clip:
            return A
        V = mod.V0 + W * mod.V1
        cut = np.abs(V @ x + mod.Vu @ uk) > limit  # d sat / d Va = 0 there
        return np.asarray(A - mod.Bva[:, cut] @ V[cut], dtype=float)

    return rhs, jac, count
