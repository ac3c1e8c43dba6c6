"""The closed loop of a clipped run-up: matrices affine in the spin speed and its rate.

:func:`clipped_model` closes ``law`` at 0 and 1 rad/s, checks that the closed loop is
affine in ``W`` up to the top speed (a law designed once, fixed gains), and returns the
matrices :func:`~wheeliso.control.limits.clipped.clipped_run_up` integrates: ``A`` affine
in ``W`` and ``W'`` (the acceleration adds ``W' G1`` on the stiffness side), the outputs at
O, the commanded voltages and the map of ``sat(Va) - Va`` into the states (the plant's
actuator columns plus, with anti-windup, the law's ``B_windup``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.laws.law import ClosedLoop, ControlLaw, plant_state_space
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.errors import InputError
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["ClippedModel", "clipped_model"]

#: Relative mismatch above which a law's closed loop is not affine in the speed.
_AFFINE_RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class ClippedModel:
    """The closed loop's matrices, affine in ``W`` and ``W'``, and the clipping maps.

    Outputs at O: ``y = (C0 + W C1 + W' Ca) X + D u + Dva (sat - Va)``; commanded
    voltages ``Va = (V0 + W V1) X + Vu u``; ``Bva`` maps ``sat(Va) - Va`` into ``X'``
    (the plant's ``B_va`` plus, with anti-windup, the law's ``B_windup``)."""

    A0: FloatArray
    A1: FloatArray
    Aa: FloatArray
    B: FloatArray
    C0: FloatArray
    C1: FloatArray
    Ca: FloatArray
    D: FloatArray
    Dva: FloatArray
    V0: FloatArray
    V1: FloatArray
    Vu: FloatArray
    Bva: FloatArray
    Bwin: FloatArray  # the law's B_windup (zeros without)
    work: FloatArray  # (k, ns): B_a^T q' of each actuator
    outputs: tuple[str, ...]


def _affine(law: ControlLaw, system: SecondOrderSystem, loops: FeedbackLoops,
            top: float) -> tuple[ClosedLoop, ClosedLoop]:
    """The closed loop at 0 and at 1 rad/s, checked to be affine up to ``top``."""
    c0, c1 = law.close(system, loops, 0.0), law.close(system, loops, 1.0)
    ct = law.close(system, loops, top)
    for key in ("A", "C"):
        m0, m1, mt = (getattr(c, key) for c in (c0, c1, ct))
        scale = max(float(np.abs(mt).max()), 1e-300)
        if np.abs(m0 + top * (m1 - m0) - mt).max() > _AFFINE_RTOL * scale:
            raise InputError(f"{law.describe()}: its closed loop is not affine in the spin "
                             f"speed ({key} at {top:.6g} rad/s); the clipped run-up needs "
                             "a law designed once (fixed gains)")
    maps = [np.zeros(0) if c.B_windup is None else c.B_windup for c in (c0, c1, ct)]
    if not all(np.array_equal(m, maps[0]) for m in maps[1:]):
        raise InputError(f"{law.describe()}: its anti-windup map B_windup changes with the "
                         "spin speed; the clipped run-up needs a fixed one")
    return c0, c1


def clipped_model(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                  top: float, anti_windup: bool) -> ClippedModel:
    """The matrices of ``law``'s closed loop on the reduced ``system`` (affine in the
    speed up to ``top`` [rad/s]); ``anti_windup`` adds the law's ``B_windup`` to ``Bva``."""
    if system.is_sparse:
        raise InputError("the clipped run-up needs a reduced (dense) system; pass the "
                         "control Ritz basis (control_basis)")
    c0, c1 = _affine(law, system, loops, top)
    n, ns = system.n_dofs, c0.n_states
    plant = plant_state_space(system, loops, 0.0)
    Bva = np.zeros((ns, loops.n_pairs))
    Bva[:2 * n] = plant.B_va
    Bwin = np.zeros_like(Bva) if c0.B_windup is None else c0.B_windup
    if anti_windup:
        Bva = Bva + Bwin
    MiG = np.linalg.solve(system.M, system.G1)  # W' G1 q on the stiffness side
    Aa = np.zeros((ns, ns))
    Aa[n:2 * n, :n] = -MiG
    names = tuple(o.name for o in TRANSMITTED_OUTPUTS if o.name in system.outputs)
    out = np.array([c0.output_index(o) for o in names], dtype=np.intp)
    pout = np.array([system.outputs.index(o) for o in names], dtype=np.intp)
    Ca = np.zeros((out.size, ns))
    Ca[:, :n] = -(system.Ca @ MiG)[pout]
    va = np.array([c0.output_index(f"Va_{m}") for m in loops.names], dtype=np.intp)
    work = np.zeros((loops.n_pairs, ns))
    work[:, n:2 * n] = loops.B_a.T
    return ClippedModel(A0=c0.A, A1=c1.A - c0.A, Aa=Aa, B=c0.B, C0=c0.C[out],
                  C1=(c1.C - c0.C)[out], Ca=Ca, D=c0.D[out], Dva=plant.D_va[pout],
                  V0=c0.C[va], V1=(c1.C - c0.C)[va], Vu=c0.D[va], Bva=Bva, Bwin=Bwin, work=work,
                  outputs=names)
