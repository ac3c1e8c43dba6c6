"""Control laws: what drives the actuator voltages ``V_a`` (Zhou & Li 2012 Eq. 21 and beyond).

A :class:`ControlLaw` closes the loop of a *plant* -- a
:class:`~wheeliso.models.system.SecondOrderSystem` with its
:class:`~wheeliso.control.piezo.loops.FeedbackLoops` (sensor voltages ``V_s = S_v q'``,
actuator loads ``B_a V_a``) -- at a spin speed and returns a :class:`ClosedLoop`: the
first-order system ``X' = A X + B u``, ``y = C X + D u`` where

* the states begin with the plant's ``X = [q, q']`` (a law with dynamics of its own --
  a positive-position-feedback filter per loop, an observer -- appends its states after
  them),
* the inputs are the plant's (disturbances ``Fx..Tz``),
* the outputs are the plant's (``Fx_out..``) followed by ``Vs_<loop>`` and
  ``Va_<loop>`` for every loop (the study reads the actuator voltages by these names),
* ``with_gain(0.0)`` is the open loop (no actuator voltage) with the same outputs.

A static law on the velocities also returns the closed loop as a second-order system
(:attr:`ClosedLoop.system`); every computation then takes the second-order path, so the
paper's velocity feedback gives the numbers it always gave.

How to add a law: write a frozen dataclass with ``gain``, ``with_gain``, ``close`` and
``describe`` (this module or your own); build its ``close`` from
:func:`plant_state_space`, which gives the open-loop matrices with the actuator voltages
as inputs and the sensor signals as outputs. Nothing else changes:
:func:`~wheeliso.control.study.run.active_control_study` takes it as ``law=``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.modal import ModalResult, classify, energy_factor, modal
from wheeliso.control.laws.time_response import (
    TimeResponse,
    _input_samples,
    _time_grid,
    harmonic_steady_state,
    state_response,
)
from wheeliso.control.piezo.loops import FeedbackLoops, gain_matrix
from wheeliso.errors import InputError, check_finite
from wheeliso.models.modal_basis import oscillatory
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:  # python-control (and scipy.signal) load only when used
    import control

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

__all__ = [
    "ControlLaw",
    "ClosedLoop",
    "LoopPlant",
    "plant_state_space",
    "loop_output_names",
    "VelocityFeedback",
    "velocity_feedback_system",
]


def loop_output_names(loops: FeedbackLoops) -> tuple[str, ...]:
    """``Vs_<loop>`` for every loop, then ``Va_<loop>``: the outputs a closed loop appends."""
    return tuple(f"Vs_{m}" for m in loops.names) + tuple(f"Va_{m}" for m in loops.names)


@dataclass(frozen=True, eq=False)
class ClosedLoop:
    """A plant closed by a control law at spin ``speed`` [rad/s], in first-order form.

    ``X' = A X + B u``, ``y = C X + D u``; ``X`` starts with the plant's ``[q, q']``
    (``states[:2n]``), inputs are the plant's, outputs the plant's plus ``Vs_*, Va_*``.
    ``system`` is the same closed loop as a second-order system when the law is static
    on velocities (then ``A, B, C, D = system.state_matrices(speed)``), else ``None``.
    ``B_windup`` (``n_states`` x loops, zero on the plant's rows) is how the law's own
    states respond to ``sat(Va) - Va`` when the amplifiers clip (anti-windup,
    :mod:`wheeliso.control.laws.anti_windup`); ``None``: they do not (a static law, PPF).
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    speed: float
    plant: SecondOrderSystem
    system: SecondOrderSystem | None = None
    name: str = "closed loop"
    B_windup: FloatArray | None = None

    def __post_init__(self) -> None:
        ns, n2 = self.A.shape[0], 2 * self.plant.n_dofs
        shapes = {"A": (ns, ns), "B": (ns, len(self.inputs)), "C": (len(self.outputs), ns),
                  "D": (len(self.outputs), len(self.inputs))}
        for key, want in shapes.items():
            if getattr(self, key).shape != want:
                raise InputError(f"closed loop {key} must be {want}, got "
                                 f"{getattr(self, key).shape}")
        if ns < n2 or len(self.states) != ns:
            raise InputError(f"closed loop needs >= {n2} named states (the plant's [q, q'] "
                             f"first), got {ns} with {len(self.states)} names")
        if self.inputs != self.plant.inputs:
            raise InputError(f"closed loop inputs must be the plant's {self.plant.inputs}, "
                             f"got {self.inputs}")
        if self.B_windup is not None:
            k = sum(o.startswith("Va_") for o in self.outputs)
            W = self.B_windup
            if W.shape != (ns, k) or np.any(W[:n2] != 0):
                raise InputError(f"closed loop B_windup must be ({ns}, {k}) with zero plant "
                                 f"rows (the law's own states only), got {W.shape}")

    @classmethod
    def from_system(cls, system: SecondOrderSystem, speed: float, *,
                    plant: SecondOrderSystem) -> ClosedLoop:
        """The second-order closed loop ``system`` at ``speed`` (a static law)."""
        A, B, C, D = system.state_matrices(check_finite("speed", speed))
        states = system.dofs + tuple(f"{d}_dot" for d in system.dofs)
        return cls(A, B, C, D, states, system.inputs, system.outputs, float(speed), plant,
                   system, system.name)

    @property
    def n_states(self) -> int:
        """Number of states (``2 n`` plus the law's own)."""
        return int(self.A.shape[0])

    def output_index(self, name: str) -> int:
        """Index of the output called ``name``; raises with the available names."""
        if name not in self.outputs:
            raise InputError(f"unknown output {name!r}; available: {', '.join(self.outputs)}")
        return self.outputs.index(name)

    def eigenvalues(self) -> ComplexArray:
        """Eigenvalues of ``A`` [rad/s] (unsorted)."""
        return np.asarray(np.linalg.eigvals(self.A), dtype=complex)

    def modes(self, eigensolution: tuple[ComplexArray, ComplexArray] | None = None
              ) -> ModalResult:
        """Oscillatory modes sorted by frequency; shapes are the plant-``q`` part of the
        eigenvectors with unit kinetic energy (typed on the plant's rotor map).

        ``eigensolution``: ``np.linalg.eig(self.A)`` when already computed (its
        eigenvalues also serve a stability check); the modes are then read from it on
        the first-order form for a static law too, the same modes to round-off on a model
        without rigid-body or internal coordinates (``modal`` drops those).
        """
        if self.system is not None and eigensolution is None:
            return modal(self.system, self.speed)
        lam, vec = np.linalg.eig(self.A) if eigensolution is None else eigensolution
        keep = np.flatnonzero(oscillatory(lam))
        keep = keep[np.argsort(lam[keep].imag, kind="stable")]
        n = self.plant.n_dofs
        q = vec[:n, keep]
        q = q / np.linalg.norm(energy_factor(self.plant) @ q, axis=0)
        types = classify(self.plant, [self.speed], q[None])[0]
        return ModalResult(speed=self.speed, eigenvalues=np.asarray(lam[keep], dtype=complex),
                           shapes=q, types=tuple(str(t) for t in types), dofs=self.plant.dofs)

    def _phasor(self, amplitudes: Mapping[str, complex]) -> ComplexArray:
        U = np.zeros(len(self.inputs), dtype=complex)
        for name, val in amplitudes.items():
            U[self.plant.input_index(name)] = complex(val)
        return U

    def harmonic_state(
        self, omega: float, amplitudes: Mapping[str, complex]
    ) -> tuple[ComplexArray, ComplexArray]:
        """Complex steady amplitudes of the states ``X`` and outputs ``Y`` for
        ``u = Re(U e^{i omega t})`` (named input amplitudes ``U``)."""
        w = check_finite("omega", omega)
        if self.system is not None:
            n = self.system.n_dofs
            disp = replace(self.system, Cd=np.eye(n), Cv=np.zeros((n, n)),
                           Ca=np.zeros((n, n)), outputs=self.system.dofs)
            Q = harmonic_steady_state(disp, self.speed, w, amplitudes)
            Y = harmonic_steady_state(self.system, self.speed, w, amplitudes)
            return np.asarray(np.concatenate([Q, 1j * w * Q]), dtype=complex), Y
        U = self._phasor(amplitudes)
        X = np.linalg.solve(1j * w * np.eye(self.n_states) - self.A, self.B @ U)
        return np.asarray(X, dtype=complex), np.asarray(self.C @ X + self.D @ U, dtype=complex)

    def steady_state(self, omega: float, amplitudes: Mapping[str, complex]) -> ComplexArray:
        """Complex output amplitudes ``Y`` for ``u = Re(U e^{i omega t})``."""
        if self.system is not None:
            return harmonic_steady_state(self.system, self.speed, omega, amplitudes)
        return self.harmonic_state(omega, amplitudes)[1]

    def response(self, t: ArrayLike, *, u: ArrayLike | Mapping[str, ArrayLike] | None = None,
                 x0: ArrayLike | None = None, method: str = "zoh") -> TimeResponse:
        """Exact zoh/foh time response on the uniform grid ``t`` [s] (see
        :func:`~wheeliso.control.laws.time_response.state_response`)."""
        tt = _time_grid(t)
        U = _input_samples(self.inputs, tt, len(self.inputs), u)
        X, Y = state_response(self.A, self.B, self.C, self.D, tt, U, x0=x0, method=method)
        return TimeResponse(t=tt, outputs=Y, states=X, output_names=self.outputs,
                            dof_names=self.plant.dofs, speed=self.speed)

    def state_space(self, *, inputs: Sequence[str] | None = None,
                    outputs: Sequence[str] | None = None) -> control.StateSpace:
        """A named ``control.StateSpace``; ``inputs``/``outputs`` select subsets by name."""
        i_idx = (list(range(len(self.inputs))) if inputs is None
                 else [self.plant.input_index(s) for s in inputs])
        o_idx = (list(range(len(self.outputs))) if outputs is None
                 else [self.output_index(s) for s in outputs])
        import control

        return control.ss(
            self.A, self.B[:, i_idx], self.C[o_idx], self.D[np.ix_(o_idx, i_idx)],
            inputs=[self.inputs[i] for i in i_idx], outputs=[self.outputs[i] for i in o_idx],
            states=list(self.states), name=self.name.replace(" ", "_"),
        )


@runtime_checkable
class ControlLaw(Protocol):
    """What turns a plant and its loops into a :class:`ClosedLoop` at a speed.

    ``gain`` is the law's scalar gain (the abscissa of a gain study) and
    ``with_gain(0.0)`` its open loop; ``describe()`` is one line for reports.
    """

    @property
    def gain(self) -> float:
        """The law's scalar gain [-]."""
        ...

    def with_gain(self, gain: float) -> ControlLaw:
        """The same law with gain ``gain``."""
        ...

    def close(self, system: SecondOrderSystem, loops: FeedbackLoops,
              speed: float) -> ClosedLoop:
        """The closed loop of ``system`` and ``loops`` at spin ``speed`` [rad/s]."""
        ...

    def describe(self) -> str:
        """One line naming the law and its parameters."""
        ...


@dataclass(frozen=True, eq=False)
class LoopPlant:
    """The open-loop plant at one speed, first order with ``X = [q, q']``::

        X' = A X + B u + B_va V_a,     y = C X + D u + D_va V_a,
        V_s = S_vel X  (= S_v q'),     S_pos X = S_v q  (the sensor signal integrated)

    ``D_va`` is nonzero when outputs read accelerations (``Ca``, support reactions).
    """

    system: SecondOrderSystem
    loops: FeedbackLoops
    speed: float
    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray
    B_va: FloatArray
    D_va: FloatArray
    S_vel: FloatArray
    S_pos: FloatArray

    @property
    def states(self) -> tuple[str, ...]:
        """``<dof>`` then ``<dof>_dot``."""
        return self.system.dofs + tuple(f"{d}_dot" for d in self.system.dofs)


def plant_state_space(system: SecondOrderSystem, loops: FeedbackLoops,
                      speed: float) -> LoopPlant:
    """The building blocks of a law's :meth:`ControlLaw.close` (see :class:`LoopPlant`)."""
    _check_loops(system, loops)
    va = tuple(f"Va_{m}" for m in loops.names)
    aug = replace(system, B=np.hstack([system.B, loops.B_a]), inputs=system.inputs + va)
    A, Bs, Cs, Ds = aug.state_matrices(check_finite("speed", speed))
    m, n, k = system.n_inputs, system.n_dofs, loops.n_pairs
    zero = np.zeros((k, n))
    return LoopPlant(system, loops, float(speed), A, Bs[:, :m], Cs, Ds[:, :m], Bs[:, m:],
                     Ds[:, m:], np.hstack([zero, loops.S_v]), np.hstack([loops.S_v, zero]))


def _check_loops(system: SecondOrderSystem, loops: FeedbackLoops) -> None:
    if loops.n_dofs != system.n_dofs:
        raise InputError(f"loops act on {loops.n_dofs} dofs, the system has {system.n_dofs}")


def velocity_feedback_system(system: SecondOrderSystem, loops: FeedbackLoops,
                             H: FloatArray) -> SecondOrderSystem:
    """``V_a = H V_s`` as a second-order system: ``C + C_c``, ``C_c = -B_a H S_v`` (Eq. 25).

    The outputs gain ``"Vs_<name>"`` (``S_v q'``) and ``"Va_<name>"`` (``H S_v q'``)
    after the system's own, so the open loop (``H = 0``) shares the output list.
    """
    _check_loops(system, loops)
    Cc = -loops.B_a @ H @ loops.S_v
    k, n = loops.n_pairs, system.n_dofs
    rows = np.vstack([loops.S_v, H @ loops.S_v])
    return replace(
        system,
        C=system.C + Cc,
        Cd=np.vstack([system.Cd, np.zeros((2 * k, n))]),
        Cv=np.vstack([system.Cv, rows]),
        Ca=np.vstack([system.Ca, np.zeros((2 * k, n))]),
        outputs=system.outputs + loop_output_names(loops),
        name=f"{system.name} (closed loop)",
    )


@dataclass(frozen=True)
class VelocityFeedback:
    """Direct velocity feedback ``V_a = Gc V_s`` through a current amplifier (Eq. 21).

    Parameters
    ----------
    gain : float
        Signal gain ``Gc`` [-]; positive is negative feedback (adds damping) for the
        paper's element (``-B_a S_v`` positive semi-definite).
    groups : {"independent", "common"} or tuple of tuple of int
        One loop per pair, one common loop over all pairs (every actuator gets ``Gc``
        times the sum of the sensor voltages), or one common loop per group of pair
        indices (see :func:`~wheeliso.control.piezo.loops.gain_matrix`).
    """

    gain: float = 0.0
    groups: str | tuple[tuple[int, ...], ...] = "independent"

    def __post_init__(self) -> None:
        check_finite("gain", self.gain)
        if isinstance(self.groups, str):
            if self.groups not in ("independent", "common"):
                raise InputError(f"groups must be 'independent', 'common' or index lists, "
                                 f"got {self.groups!r}")
        else:
            object.__setattr__(self, "groups", tuple(tuple(int(i) for i in g)
                                                     for g in self.groups))
        object.__setattr__(self, "gain", float(self.gain))

    def with_gain(self, gain: float) -> VelocityFeedback:
        """The same loops with gain ``gain``."""
        return replace(self, gain=gain)

    def gain_matrix(self, loops: FeedbackLoops) -> FloatArray:
        """``H`` of ``V_a = H V_s`` for ``loops``."""
        return gain_matrix(loops, self.gain, groups=self.groups)

    def second_order(self, system: SecondOrderSystem, loops: FeedbackLoops) -> SecondOrderSystem:
        """The closed loop as a second-order system (speed-independent)."""
        return velocity_feedback_system(system, loops, self.gain_matrix(loops))

    def close(self, system: SecondOrderSystem, loops: FeedbackLoops,
              speed: float) -> ClosedLoop:
        """The closed loop at ``speed`` [rad/s], with its second-order form."""
        return ClosedLoop.from_system(self.second_order(system, loops), speed, plant=system)

    def describe(self) -> str:
        """E.g. ``"velocity feedback, independent loops, Gc = 200"``."""
        kind = self.groups if isinstance(self.groups, str) else "grouped"
        return f"velocity feedback, {kind} loops, Gc = {self.gain:g}"
