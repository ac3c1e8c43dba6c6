"""A run-up with the actuator voltages clipped at their limit (nonlinear time simulation).

The closed loop of any :class:`~wheeliso.control.laws.law.ControlLaw` is
``X' = A(W) X + B u`` with the commanded voltages ``Va = C_va X + D_va u`` among its
outputs; the plant receives them through ``B_va`` (the plant's actuator columns of
:func:`~wheeliso.control.laws.law.plant_state_space`, zero on the law's own states). With
saturated amplifiers the plant receives ``sat(Va) = clip(Va, -V_lim, V_lim)`` instead::

    X' = A(W, W') X + B u + (B_va + B_windup) (sat(Va) - Va)
    y  = C(W, W') X + D u + D_va (sat(Va) - Va)

``B_windup`` (:attr:`~wheeliso.control.laws.law.ClosedLoop.B_windup`, with ``anti_windup``,
the default) drives the law's own states with the applied voltage: an LQG or H2 observer
then sees ``sat(Va)``, as the plant does, and stays consistent with it
(:mod:`wheeliso.control.laws.anti_windup`); PPF and velocity feedback have none to drive.
With ``anti_windup=False`` the law's states see the commanded voltage (the controller
does not know its amplifier saturates): an observer-based law clipped well below its
demand then chatters (the saturated loop acts as a relay on a fast, inconsistent
observer), which the integrator resolves only with ever shorter steps, and the run stops
at :data:`MAX_SOLVER_EVALUATIONS` with an error that says so. The spin follows a
:class:`~wheeliso.disturbance.SpeedProfile` as in :mod:`wheeliso.analysis.run_up`:
``A`` is affine in ``W`` (the gyroscopic term, checked), and the angular acceleration
adds ``W' G1`` to the stiffness; each harmonic of the disturbances runs on the phase
``h theta(t)`` with its amplitude at ``W(t)`` plus the acceleration term.

Integrator: ODEPACK's LSODA (switches between Adams and BDF: the Ritz basis's static
shapes are stiff, the response itself is not) through ``scipy.integrate.odeint``, which
steps to each output sample and interpolates there in compiled code (``solve_ivp`` with
``method="LSODA"`` and ``t_eval`` runs the same code from a Python loop: 15-45 % more CPU
for the same accuracy; ``method`` names another ``solve_ivp`` method to use that), with
its Jacobian given (``A`` minus the saturated channels' feedback), relative tolerance
``rtol = 1e-7`` and, by default, an absolute tolerance per state of
:data:`ATOL_RELATIVE` ``= 1e-8`` times the largest steady harmonic amplitude of its
group (``q``, ``q'``, the law's own states) of the linear closed loop over the ramp's
speeds. (One ``atol`` for modal coordinates, velocities and observer states of very
different sizes made the integrator resolve, to 1e-12 absolute, the ringing of the
lightly excited local modes that each switching of a saturated amplifier starts: three
times the evaluations for the same accuracy, some 5e-6 of the peak force against a run at
``rtol = 1e-9``, ``atol = 1e-15`` on the benchmark platform.) The outputs are sampled
at ``samples_per_period`` points per period of the highest excitation frequency (the
run-up's rule). The same integrator with no limit gives the linear run beside it, so the
two differ only by the saturation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.run_up import run_up_samples
from wheeliso.as_data import AsData
from wheeliso.control.laws.law import ControlLaw
from wheeliso.control.limits.clipped_inputs import RunUpInputs
from wheeliso.control.limits.clipped_model import ClippedModel, clipped_model
from wheeliso.control.limits.clipped_rhs import Function, dynamics
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.disturbance import Disturbance, SpeedProfile
from wheeliso.errors import InputError, check_positive
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

FloatArray = NDArray[np.float64]

__all__ = ["ClippedSimulation", "clipped_run_up", "MAX_CLIPPED_SAMPLES",
           "MAX_SOLVER_EVALUATIONS", "DEFAULT_METHOD", "DEFAULT_RTOL", "ATOL_RELATIVE"]

#: Most output samples of one clipped run (each holds the outputs of two runs).
MAX_CLIPPED_SAMPLES = 200_000
#: Most right-hand-side evaluations of the integrator per run (0.1-0.3 ms each on the
#: paper's platform: about a minute). A smooth clipped run of velocity feedback or PPF
#: needs some 1e4 per 0.1 s; a law that chatters at the limit (module docstring) hits it.
MAX_SOLVER_EVALUATIONS = 500_000
DEFAULT_METHOD = "LSODA"
DEFAULT_RTOL = 1e-7
#: Default absolute tolerance of each state, relative to the largest steady amplitude of
#: its group (``q``, ``q'``, the law's own states) over the run's speeds (module docstring).
ATOL_RELATIVE = 1e-8
#: Speeds of the ramp at which that amplitude is computed.
_SCALE_SPEEDS = 33


@dataclass(frozen=True, eq=False, repr=False)
class ClippedSimulation(AsData):
    """A run-up with clipped and with unclipped actuators (module docstring).

    Attributes
    ----------
    times, speeds : ndarray, shape (n,)
        Samples [s] and spin speeds [rad/s].
    output_names : tuple of str
        The outputs at O (``Fx_out..``).
    linear, clipped : ndarray, shape (n, p)
        Those outputs without and with the voltage limit [N, N m].
    loop_names : tuple of str
    va_linear : ndarray, shape (n, k)
        Actuator voltages of the linear run [V].
    va_commanded, va_applied : ndarray, shape (n, k)
        Commanded and applied (clipped) voltages of the clipped run [V].
    limit : float
        Voltage limit [V].
    work_linear, work_clipped : ndarray, shape (k,)
        Work of each actuator on the structure over the run [J] (``int q'^T B_a Va dt``;
        negative: it takes energy out).
    law, description, method : str
    rtol : float
    atol : ndarray, shape ``(n_states,)``
        Absolute tolerance of each state (the closed loop's units).
    states_linear, states_clipped : ndarray, shape ``(n, n_states)``
        The closed loop's states of both runs (``[q, q']``, then the law's own).
    evaluations : int
        Right-hand-side evaluations of the clipped run.
    anti_windup : bool
        Whether the law's own states saw the applied voltage (module docstring).
    windup_map : bool
        Whether the law has states that respond to its voltage (a ``B_windup``: LQG, H2);
        without, ``anti_windup`` changes nothing.
    """

    times: FloatArray
    speeds: FloatArray
    output_names: tuple[str, ...]
    linear: FloatArray
    clipped: FloatArray
    loop_names: tuple[str, ...]
    va_linear: FloatArray
    va_commanded: FloatArray
    va_applied: FloatArray
    limit: float
    work_linear: FloatArray
    work_clipped: FloatArray
    law: str
    description: str
    method: str
    rtol: float
    atol: FloatArray
    states_linear: FloatArray
    states_clipped: FloatArray
    evaluations: int
    anti_windup: bool = True
    windup_map: bool = False

    def output(self, name: str, *, clipped: bool = True) -> FloatArray:
        """The output ``name`` over time, clipped run (default) or linear."""
        if name not in self.output_names:
            raise InputError(f"unknown output {name!r}; available: "
                             f"{', '.join(self.output_names)}")
        j = self.output_names.index(name)
        return (self.clipped if clipped else self.linear)[:, j]

    def peak(self, name: str, *, clipped: bool = True) -> float:
        """Largest ``|output|`` over the run."""
        return float(np.abs(self.output(name, clipped=clipped)).max())

    @property
    def saturated_fraction(self) -> float:
        """Share of the samples at which some actuator is clipped."""
        sat = np.abs(self.va_commanded) > self.limit
        return float(sat.any(axis=1).mean())

    def plot(self, *, output: str = "Fx_out", fig: Any = None) -> Any:
        """Clipped against linear ``output`` and ``Va`` over time, limit marked."""
        from wheeliso.plot.limits import plot_clipped

        return plot_clipped(self, output=output, fig=fig)


def _integrate(mod: ClippedModel, u: RunUpInputs,
               t: FloatArray, x0: FloatArray, limit: float, method: str, rtol: float,
               atol: FloatArray) -> tuple[FloatArray, int]:
    """States at ``t`` of the run with ``limit`` (inf: linear) and the evaluations used:
    LSODA through ``scipy.integrate.odeint``, any other method through ``solve_ivp``
    (module docstring)."""
    rhs, jac, count = dynamics(mod, u, limit, MAX_SOLVER_EVALUATIONS)
    if method == "LSODA":
        X = _odepack(rhs, jac, t, x0, rtol, atol)
    else:
        from scipy.integrate import solve_ivp

        sol = solve_ivp(rhs, (float(t[0]), float(t[-1])), x0, method=method, t_eval=t,
                        rtol=rtol, atol=atol, jac=jac)
        if not sol.success:
            raise InputError(f"the clipped run-up failed to integrate: {sol.message}")
        X = np.asarray(sol.y.T, dtype=float)
    finite = np.isfinite(X).all(axis=1)
    if not finite.all():
        raise InputError("the clipped run-up failed to integrate: non-finite states from "
                         f"t = {t[np.argmin(finite)]:.6g} s (the start or the model holds "
                         "inf or nan)")
    return X, count[0]


def _odepack(rhs: Function, jac: Function, t: FloatArray, x0: FloatArray, rtol: float,
             atol: FloatArray) -> FloatArray:
    """ODEPACK's LSODA from ``x0`` at ``t[0]`` to each ``t`` (its own interpolation), with
    the full Jacobian ``jac``; no step count of its own per sample (``mxstep``): the
    evaluation bound of :func:`~wheeliso.control.limits.clipped_rhs.dynamics` governs."""
    import warnings

    from scipy.integrate import ODEintWarning, odeint

    with warnings.catch_warnings():  # a failure is raised below, with its message
        warnings.simplefilter("ignore", ODEintWarning)
        X, info = odeint(rhs, x0, t, Dfun=jac, rtol=rtol, atol=atol, tfirst=True,
                         full_output=True, mxstep=MAX_SOLVER_EVALUATIONS)
    if info["message"] != "Integration successful.":
        raise InputError(f"the clipped run-up failed to integrate: {info['message']}")
    return np.asarray(X, dtype=float)


def _signals(mod: ClippedModel, profile: SpeedProfile, t: FloatArray, X: FloatArray,
             U: FloatArray, limit: float) -> tuple[FloatArray, FloatArray, FloatArray,
                                                   FloatArray]:
    """Outputs at O, commanded and applied ``Va`` and each actuator's work [J]."""
    W, a = profile.speed(t)[:, None], profile.acceleration(t)[:, None]
    va = X @ mod.V0.T + W * (X @ mod.V1.T) + U @ mod.Vu.T
    applied = np.clip(va, -limit, limit)
    y = (X @ mod.C0.T + W * (X @ mod.C1.T) + a * (X @ mod.Ca.T) + U @ mod.D.T
         + (applied - va) @ mod.Dva.T)
    power = applied * (X @ mod.work.T)
    work = np.asarray(np.trapezoid(power, t, axis=0), dtype=float)
    return y, va, applied, work


def _start(law: ControlLaw, system: SecondOrderSystem, loops: FeedbackLoops, wheel: Wheel,
           disturbances: Sequence[Disturbance], W0: float, ns: int,
           initial: str) -> FloatArray:
    """Rest, or the linear closed loop's steady state at the first speed."""
    if initial == "rest":
        return np.zeros(ns)
    cl = law.close(system, loops, W0)
    x = np.zeros(ns)
    for d in disturbances:
        for h in d.harmonics(wheel, [W0]):
            amps = {n: complex(p[0]) for n, p in h.phasors.items() if p[0] != 0}
            if amps and h.order * W0 != 0:
                x += cl.harmonic_state(h.order * W0, amps)[0].real
    return x


def _state_scale(mod: ClippedModel, u: RunUpInputs, n: int) -> FloatArray:
    """Per state, the largest steady harmonic amplitude of its group (``q``, ``q'``, the
    law's own states) of the linear closed loop at :data:`_SCALE_SPEEDS` speeds of the
    ramp (a floor of 1e-300 keeps a run without load well defined)."""
    ns = mod.A0.shape[0]
    peak = np.zeros(ns)
    for i in np.unique(np.linspace(0, u.grid.size - 1, _SCALE_SPEEDS).astype(int)):
        W = float(u.grid[i])
        A = mod.A0 + W * mod.A1
        for h, F in zip(u.orders, u.table[:, i], strict=True):
            if np.any(F != 0):
                X = np.linalg.solve(1j * h * W * np.eye(ns) - A, mod.B @ F)
                peak = np.maximum(peak, np.abs(X))
    out = np.empty(ns)
    for g in (slice(0, n), slice(n, 2 * n), slice(2 * n, ns)):
        out[g] = max(float(peak[g].max(initial=0.0)), 1e-300)
    return out


def clipped_run_up(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                   wheel: Wheel, disturbances: Sequence[Disturbance], profile: SpeedProfile,
                   limit: float, *, samples_per_period: int = 32, initial: str = "steady",
                   method: str = DEFAULT_METHOD, rtol: float = DEFAULT_RTOL,
                   atol: float | None = None, anti_windup: bool = True
                   ) -> ClippedSimulation:
    """The run-up of ``law`` on ``system`` with actuators clipped at ``limit`` [V].

    Parameters
    ----------
    system, loops : SecondOrderSystem, FeedbackLoops
        A reduced (dense) plant, e.g. the control study's Ritz basis.
    law : ControlLaw
        Any law whose closed loop is affine in the speed (fixed gains).
    wheel, disturbances, profile
        As :func:`wheeliso.analysis.run_up.run_up` (acting together).
    limit : float
        ``|Va| <= limit`` [V]; ``inf`` gives the linear run twice.
    samples_per_period : int
        Output samples per period of the highest excitation frequency.
    initial : {"steady", "rest"}
        The linear closed loop's steady state at the first speed, or rest.
    method, rtol, atol
        ``"LSODA"``: ODEPACK's through ``scipy.integrate.odeint``; any other
        ``scipy.integrate.solve_ivp`` method through it (module docstring);
        ``atol=None``: per state, :data:`ATOL_RELATIVE` times the largest steady
        amplitude of its group.
    anti_windup : bool
        Drive the law's own states with the applied voltage (its ``B_windup``); ``False``:
        with the commanded one.
    """
    lim = float(limit) if limit == float("inf") else check_positive("limit", limit)
    if initial not in ("steady", "rest"):
        raise InputError(f"initial must be 'steady' or 'rest', got {initial!r}")
    if not isinstance(anti_windup, bool):
        raise InputError(f"anti_windup must be true or false, got {anti_windup!r}")
    dists = tuple(disturbances)
    n = run_up_samples(profile, dists, wheel, samples_per_period)
    if n > MAX_CLIPPED_SAMPLES:
        raise InputError(f"the clipped run-up needs {n} samples; at most "
                         f"{MAX_CLIPPED_SAMPLES} (MAX_CLIPPED_SAMPLES): shorten the run or "
                         "lower its speed")
    t = np.linspace(profile.start, profile.times[-1], n)
    mod = clipped_model(system, loops, law, profile.max_abs_speed or 1.0, anti_windup)
    u = RunUpInputs.build(system, wheel, dists, profile)
    U = u.at(t)
    x0 = _start(law, system, loops, wheel, dists, float(profile.speeds[0]),
                mod.A0.shape[0], initial)
    tol = (_state_scale(mod, u, system.n_dofs) * ATOL_RELATIVE if atol is None
           else np.full(x0.size, check_positive("atol", atol)))
    Xl, _ = _integrate(mod, u, t, x0, float("inf"), method, rtol, tol)
    Xc, evals = _integrate(mod, u, t, x0, lim, method, rtol, tol)
    yl, val, _, wl = _signals(mod, profile, t, Xl, U, float("inf"))
    yc, vac, vaa, wc = _signals(mod, profile, t, Xc, U, lim)
    return ClippedSimulation(
        times=t, speeds=profile.speed(t), output_names=mod.outputs, linear=yl, clipped=yc,
        loop_names=loops.names, va_linear=val, va_commanded=vac, va_applied=vaa, limit=lim,
        work_linear=wl, work_clipped=wc, law=law.describe(),
        description=", ".join(d.description for d in dists), method=method,
        rtol=float(rtol), atol=tol, states_linear=Xl, states_clipped=Xc, evaluations=evals,
        anti_windup=anti_windup, windup_map=bool(np.any(mod.Bwin != 0)))
