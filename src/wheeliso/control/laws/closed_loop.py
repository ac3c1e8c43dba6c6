"""The closed loop of a second-order system and its piezo loops (Zhou & Li 2012, Eqs. 24-29).

Sensors and actuators are :class:`~wheeliso.control.piezo.loops.FeedbackLoops` on the
generalised coordinates ``q`` of a :class:`~wheeliso.models.system.SecondOrderSystem`:

* sensor voltages ``V_s = S_v q'``  (current amplifier, Eq. 19; ``S_v`` is (n_s, n)),
* actuator loads ``F = B_a V_a``    (Eq. 22-24; ``B_a`` is (n, n_a)),
* a control law (:mod:`wheeliso.control.laws.law`), the paper's ``V_a = H V_s`` (Eq. 21;
  ``H = Gc I`` for independent loops, :class:`~wheeliso.control.laws.law.VelocityFeedback`).

For velocity feedback, moving the feedback load to the left-hand side gives (Eq. 25)::

    M q'' + (C + C_c + Omega G1) q' + K q = B u,      C_c = -B_a H S_v

For the paper's element (sensor on the bottom face, actuator on top, see
:mod:`wheeliso.control.piezo.beam`) ``-B_a S_v`` is positive semi-definite, so a
positive gain ``Gc`` is negative velocity feedback and adds damping. (The paper writes
``C_c = Bc K_uf Gc Rf cp d31 z b`` with its opposite sign for ``K_uf``.)

:func:`closed_loop` is the one entry point: ``closed_loop(system, loops, law, speed=W)``
returns the :class:`~wheeliso.control.laws.law.ClosedLoop` of any law;
``closed_loop(system, loops, gain, groups=...)`` (a number or gain array instead of a
law) is the compatibility path and returns the velocity-feedback closed loop as a
second-order system.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.modal import damping_ratio
from wheeliso.control.laws.law import (
    ClosedLoop,
    ControlLaw,
    VelocityFeedback,
    velocity_feedback_system,
)
from wheeliso.control.piezo.loops import (
    FeedbackLoops,
    gain_matrix,
    loop_from_element,
    with_rayleigh_damping,
)
from wheeliso.errors import InputError, check_finite
from wheeliso.models.sparse_linalg import to_dense
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:  # python-control (and scipy.signal) load only when used
    import control

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
Groups = str | Sequence[Sequence[int]]

__all__ = [
    "FeedbackLoops",
    "loop_from_element",
    "gain_matrix",
    "with_rayleigh_damping",
    "closed_loop",
    "closed_loop_state_space",
    "ModalDamping",
    "damping_ratios",
    "StabilityResult",
    "check_stability",
    "dissipative",
]


@overload
def closed_loop(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw, *,
                speed: float, groups: Groups = ...) -> ClosedLoop: ...


@overload
def closed_loop(system: SecondOrderSystem, loops: FeedbackLoops, law: float | ArrayLike, *,
                speed: None = ..., groups: Groups = ...) -> SecondOrderSystem: ...


def closed_loop(
    system: SecondOrderSystem,
    loops: FeedbackLoops,
    law: ControlLaw | float | ArrayLike,
    *,
    speed: float | None = None,
    groups: Groups = "independent",
) -> ClosedLoop | SecondOrderSystem:
    """The closed loop of ``system`` and ``loops`` under ``law``.

    Parameters
    ----------
    law : ControlLaw, float or array
        A :class:`~wheeliso.control.laws.law.ControlLaw`: returns its
        :class:`~wheeliso.control.laws.law.ClosedLoop` at ``speed`` [rad/s] (required).
        A gain (scalar, one per loop, or the (k, k) matrix ``H``; compatibility path):
        velocity feedback ``V_a = H V_s`` with ``groups`` as in
        :func:`~wheeliso.control.piezo.loops.gain_matrix`, returned as the second-order system
        ``C + C_c``, ``C_c = -B_a H S_v`` (Eq. 25) with the outputs ``"Vs_<name>"``
        (``S_v q'``) and ``"Va_<name>"`` (``H S_v q'``) after the system's own, so the
        open loop (``gain = 0``) and the closed loop share the same output list.
    """
    if isinstance(law, ControlLaw):
        if speed is None:
            raise InputError(f"speed is required to close the loop with {law.describe()}, "
                             "got None; allowed: a finite spin speed [rad/s]")
        return law.close(system, loops, check_finite("speed", speed))
    if speed is not None:
        raise InputError(f"speed = {speed!r} is only taken with a ControlLaw; a gain gives "
                         "the speed-independent second-order closed loop")
    if loops.n_dofs != system.n_dofs:
        raise InputError(f"loops act on {loops.n_dofs} dofs, the system has {system.n_dofs}")
    return velocity_feedback_system(system, loops, gain_matrix(loops, law, groups=groups))


def closed_loop_state_space(
    system: SecondOrderSystem,
    loops: FeedbackLoops,
    gain: ControlLaw | float | ArrayLike,
    speed: float,
    *,
    groups: Groups = "independent",
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
) -> control.StateSpace:
    """The closed loop at spin ``speed`` [rad/s] as a named ``control.StateSpace``.

    ``gain`` is a :class:`~wheeliso.control.laws.law.ControlLaw` or a velocity-feedback gain
    (with ``groups``). States ``X = [q, q']`` (names ``<dof>``, ``<dof>_dot``, then the
    law's own), inputs the system's inputs (e.g. disturbance forces at node 1), outputs
    the system's outputs plus ``Vs_*``/``Va_*``; ``inputs``/``outputs`` select subsets.
    """
    if isinstance(gain, ControlLaw):
        cl = closed_loop(system, loops, gain, speed=speed)
    else:
        cl = ClosedLoop.from_system(closed_loop(system, loops, gain, groups=groups), speed,
                                    plant=system)
    return cl.state_space(inputs=inputs, outputs=outputs)


@dataclass(frozen=True, eq=False)
class ModalDamping:
    """Complex eigenvalues ``lambda = s + i wd`` (one per oscillating pair, ``wd >= 0``,
    sorted by ``wd``) and damping ratios ``z = -s / sqrt(s^2 + wd^2)`` (Eq. 29)."""

    eigenvalues: NDArray[np.complex128]
    damping_ratios: FloatArray
    speed: float

    @property
    def frequencies_hz(self) -> FloatArray:
        """Damped frequencies ``wd / (2 pi)`` [Hz]."""
        return self.eigenvalues.imag / (2 * np.pi)


def damping_ratios(system: SecondOrderSystem, speed: float) -> ModalDamping:
    """Eigenvalues and damping ratios of ``system`` at spin ``speed`` [rad/s] (Eqs. 28-29).

    Complex pairs are reported once (``wd > 0``); real eigenvalues (overdamped, rigid)
    are kept with ``wd = 0``. A zero eigenvalue gets ``z = 0``.
    """
    A = system.state_matrices(check_finite("speed", speed))[0]
    eig: ComplexArray = np.linalg.eigvals(A).astype(np.complex128)
    scale = max(np.abs(eig).max(), 1e-300)
    keep = eig[eig.imag > 1e-12 * scale]
    real = (eig[np.abs(eig.imag) <= 1e-12 * scale].real + 0j).astype(np.complex128)
    both: ComplexArray = np.concatenate([keep, real])
    lam: ComplexArray = both[np.lexsort((both.real, both.imag))]
    z = damping_ratio(lam)
    return ModalDamping(eigenvalues=lam, damping_ratios=z, speed=float(speed))


@dataclass(frozen=True, eq=False)
class StabilityResult:
    """Largest eigenvalue real part [1/s] of the closed loop per gain."""

    gains: FloatArray
    max_real_part: FloatArray
    stable: NDArray[np.bool_]


def check_stability(
    system: SecondOrderSystem,
    loops: FeedbackLoops,
    gains: ArrayLike,
    speed: float,
    *,
    groups: Groups = "independent",
    law: ControlLaw | None = None,
    action: str = "raise",
    rtol: float = 1e-9,
    eigenvalues: Sequence[ArrayLike] | None = None,
) -> StabilityResult:
    """Closed-loop stability over scalar ``gains`` at spin ``speed`` [rad/s].

    The gains are applied to ``law`` (``law.with_gain(g)``); without a law, to velocity
    feedback over ``groups`` (:class:`~wheeliso.control.laws.law.VelocityFeedback`).

    Unstable means ``max Re(lambda) > rtol * max |lambda|`` (the relative tolerance keeps
    the round-off of an undamped loop, ``Re ~ 1e-15 |lambda|``, from counting).
    ``action="raise"`` raises :class:`InputError` naming the first destabilising gain,
    ``"warn"`` warns, ``"ignore"`` only reports. ``eigenvalues``: the closed loops'
    eigenvalues per gain when already computed (e.g. with the modes), not solved again.
    """
    if action not in ("raise", "warn", "ignore"):
        raise InputError(f"action must be 'raise', 'warn' or 'ignore', got {action!r}")
    g = np.atleast_1d(np.asarray(gains, dtype=float))
    worst = np.empty(g.size)
    stable = np.empty(g.size, dtype=bool)
    base = VelocityFeedback(0.0, groups=_groups(groups)) if law is None else law
    if eigenvalues is not None and len(eigenvalues) != g.size:
        raise InputError(f"eigenvalues: one array per gain ({g.size}), got {len(eigenvalues)}")
    for i, gi in enumerate(g):
        lam = (base.with_gain(float(gi)).close(system, loops, speed).eigenvalues()
               if eigenvalues is None else np.asarray(eigenvalues[i], dtype=complex))
        worst[i] = lam.real.max()
        stable[i] = worst[i] <= rtol * np.abs(lam).max()
    if not stable.all():
        bad = g[~stable]
        msg = (
            f"gain = {bad[0]:.6g} destabilises the loop at speed {speed:.6g} rad/s "
            f"(max Re(lambda) = {worst[~stable][0]:.3g} 1/s; unstable gains: "
            f"{', '.join(f'{b:.4g}' for b in bad[:5])}{'...' if bad.size > 5 else ''}); "
            "allowed: gains whose closed loop has no eigenvalue with positive real part "
            "(check the sensor/actuator polarity: Gc > 0 is negative feedback only when "
            "-B_a S_v is positive semi-definite)"
        )
        if action == "raise":
            raise InputError(msg)
        if action == "warn":
            warnings.warn(msg, stacklevel=2)
    return StabilityResult(gains=g, max_real_part=worst, stable=stable)


def dissipative(closed: ClosedLoop) -> bool:
    """Whether ``closed`` is a second-order loop ``M q'' + (D + Omega G1) q' + K q`` with
    ``M``, ``K`` and the symmetric part of ``D`` positive definite (Cholesky of each):
    then every eigenvalue has a negative real part at every speed. (For an eigenpair,
    ``x^H (s^2 M + s D' + K) x = 0`` divided by ``s``, real part:
    ``Re(s) (m + k / |s|^2) = -x^H D_sym x < 0``; the gyroscopic ``G1`` is skew and drops
    out.) Velocity feedback on the paper's element with ``Gc >= 0`` is such a loop
    (``-B_a S_v`` positive semi-definite, Rayleigh ``C`` definite)."""
    cs = closed.system
    if cs is None:
        return False
    dense = [to_dense(a, name=cs.name) for a in (cs.M, cs.K, cs.C)]
    dense[2] = 0.5 * (dense[2] + dense[2].T)
    try:
        for a in dense:
            np.linalg.cholesky(a)
    except np.linalg.LinAlgError:
        return False
    return True


def _groups(groups: Groups) -> str | tuple[tuple[int, ...], ...]:
    return groups if isinstance(groups, str) else tuple(tuple(g) for g in groups)
