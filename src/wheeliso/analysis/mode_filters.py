"""Which of a first-order form's eigenpairs are no vibration modes of the physical
system: rigid-body motions (:func:`rigid_body`) and, on a realisation, the modes of its
internal coordinates (:func:`internal_share`). :mod:`wheeliso.analysis.modal` uses both and
re-exports them. Which modes are degenerate, their shapes any mix of each other
(:func:`degenerate`: no finer speed grid tells them apart, :mod:`wheeliso.analysis.campbell`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from wheeliso.models.system import SecondOrderSystem

__all__ = ["DEGENERATE", "INTERNAL_SHARE", "RIGID_MODE_HZ", "RIGID_STRAIN", "degenerate",
           "internal_share", "rigid_body"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: A mode with more than this share of its kinetic-plus-strain energy in the internal
#: coordinates of a realisation is dropped from the mode lists.
INTERNAL_SHARE = 0.5


#: Below this ``|lambda| / 2 pi`` [Hz] a strain-free mode is a rigid-body one (the value
#: of :data:`wheeliso.structure.op2.RIGID_BODY_HZ`, a period of 100 s).
RIGID_MODE_HZ = 0.01
#: A mode is strain-free when ``v^H K v / v^H M v`` is below this share of the largest
#: ``|lambda|^2``: round-off leaves about 1e-14 on a rigid motion, an elastic mode has
#: ``(w / w_max)^2``.
RIGID_STRAIN = 1e-12


def rigid_body(system: SecondOrderSystem, lam: ComplexArray,
               vec: ComplexArray) -> NDArray[np.bool_]:
    """Mask ``(N, k)`` of the rigid-body modes among eigenvalues ``lam (N, k)`` with
    displacements ``vec (N, n, k)``: below :data:`RIGID_MODE_HZ` and strain-free
    (:data:`RIGID_STRAIN`).

    A free structure's rigid-body modes are double zeros of the first-order form, which
    round-off splits into a random mix of pairs ``+-e``, ``+-i e`` and ``+-a +- i b``
    (``|e|`` 1e-7 to 1e-3 rad/s), so the upper half-plane (:func:`oscillatory`) keeps
    some and not others; they are all dropped from the vibration modes instead. A slow
    elastic mode (a backward whirl falling with speed) strains its support and stays. A
    spinning wheel turns one rigid pair of a free system into its nutation (``H / I`` of
    the whole system, strain-free): dropped below ``RIGID_MODE_HZ``, kept above.
    """
    out = np.abs(lam) < 2 * np.pi * RIGID_MODE_HZ
    if not out.any():
        return np.asarray(out)
    system = system.dense()
    K, M = np.asarray(system.K, dtype=float), np.asarray(system.M, dtype=float)
    for i in np.flatnonzero(out.any(axis=1)):
        cols = np.flatnonzero(out[i])
        v = vec[i][:, cols]
        strain = np.sum(v.conj() * (K @ v), axis=0).real
        kinetic = np.sum(v.conj() * (M @ v), axis=0).real
        w_max = np.abs(lam[i]).max()
        out[i, cols] = np.abs(strain) <= RIGID_STRAIN * w_max**2 * kinetic
    return np.asarray(out)


def internal_share(system: SecondOrderSystem, lam: ComplexArray,
                   vec: ComplexArray) -> FloatArray:
    """Share ``(N, k)`` of each mode's energy ``|lambda|^2 v^H M v + v^H K v`` (diagonal
    blocks) in ``system.internal_dofs``; ``lam (N, k)``, displacements ``vec (N, n, k)``."""
    system = system.dense()
    idx = np.asarray(system.internal_dofs, dtype=np.intp)
    phys = np.setdiff1d(np.arange(system.n_dofs), idx)
    w2 = np.abs(lam) ** 2

    def energy(rows: NDArray[np.intp]) -> FloatArray:
        v = vec[:, rows, :]
        M, K = (np.asarray(a, dtype=float)[np.ix_(rows, rows)] for a in (system.M, system.K))
        kin = np.sum(v.conj() * (M @ v), axis=1).real
        pot = np.sum(v.conj() * (K @ v), axis=1).real
        return np.asarray(w2 * kin + pot)

    e_int, e_phys = energy(idx), energy(phys)
    total = e_int + e_phys
    return np.asarray(np.where(total > 0, e_int / np.where(total > 0, total, 1.0), 0.0))


#: Modes within this relative frequency of another are degenerate (an x/y pair at rest):
#: any mix of them is a mode.
DEGENERATE = 1e-6


def degenerate(lam: ComplexArray) -> NDArray[np.bool_]:
    """Per mode of the eigenvalues ``lam`` ``(..., n)`` (a row of a stack each), whether
    another of its row lies within :data:`DEGENERATE` of its frequency."""
    f = np.abs(lam.imag)
    gap = np.abs(f[..., :, None] - f[..., None, :])
    diagonal = np.arange(f.shape[-1])
    gap[..., diagonal, diagonal] = np.inf
    return np.asarray(np.any(gap <= DEGENERATE * np.maximum(f[..., :, None], 1e-300),
                             axis=-1))
