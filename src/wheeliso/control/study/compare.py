"""Control laws side by side on the same plant, over the whole speed range.

:func:`compare_laws` takes the active-control study's result (its Ritz-basis plant
``modal_system``/``modal_loops`` and its evaluation speed, the *design speed*), designs
every law of a list of :class:`LawDesign` there, and checks each at every speed of the
Campbell sweep -- the plant changes with spin speed through its gyroscopic term, so a
law designed at one speed must hold at all of them:

* the closed-loop eigenvalues at every speed (:func:`closed_loop_sweep`): the damped
  frequencies and damping ratios (a closed-loop Campbell diagram), their minimum, and
  whether every eigenvalue lies in the open left half-plane;
* the steady response to the wheel's imbalance at every speed (:func:`steady_sweep`):
  ``Fx_out`` and the actuator voltages; their peaks over the range
  (:func:`peak_actuator_voltage`, reusable) and ``Fx_out`` at the critical speed;
* margins (:mod:`wheeliso.control.laws.margins`): per loop at the design speed, and the
  multi-loop disk margin at the design speed and at the law's worst speed (the speed of
  its lowest damping ratio);
* for LQG / H2, the RMS force at O caused by the assumed sensor noise.

Everything runs on the Ritz basis (:func:`~wheeliso.control.study.basis.control_basis`, the
study's state space): the controlled steady ``Fx_out`` there agrees with the full FE
model to < 1e-5 (docs/control.md, "Why a Ritz basis"). Nothing here draws or writes.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from wheeliso.as_data import AsData
from wheeliso.control.laws.law import ControlLaw, VelocityFeedback
from wheeliso.control.laws.lqg import LQGDesign, noise_rms
from wheeliso.control.laws.margins import DiskMargin, LoopMargin, disk_margin, margins_at
from wheeliso.control.laws.output_feedback import OutputFeedback
from wheeliso.control.laws.speed_sweep import sweep_eigenvalues, sweep_steady_state
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.disturbance import ImbalanceCase, imbalance_phasor
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import oscillatory
from wheeliso.models.system import SecondOrderSystem
from wheeliso.progress import ProgressLike, Stages
from wheeliso.units import spin_speeds
from wheeliso.wheel import Wheel

if TYPE_CHECKING:
    from wheeliso.control.study.results import ActiveControlResult

FloatArray = NDArray[np.float64]
log = logging.getLogger("wheeliso.control")

__all__ = ["LawDesign", "VelocityDesign", "SpeedSweep", "LawResult", "LawComparison",
           "closed_loop_sweep", "steady_sweep", "peak_actuator_voltage", "compare_laws",
           "compare_size",
           "CSV_COLUMNS"]

#: Columns of ``control_laws.csv`` (one row per law).
CSV_COLUMNS = ("law", "peak_Fx_out_N", "Fx_out_at_critical_N", "max_Va_V",
               "min_damping_ratio", "gain_margin_dB", "phase_margin_deg",
               "stable_over_speed_range")


@runtime_checkable
class LawDesign(Protocol):
    """A law as a design file asks for it: ``design`` turns it into a
    :class:`~wheeliso.control.laws.law.ControlLaw` on a plant at the design speed."""

    @property
    def name(self) -> str:
        """The row label (unique within a comparison)."""
        ...

    def describe(self) -> str:
        """One line of its parameters."""
        ...

    def design(self, system: SecondOrderSystem, loops: FeedbackLoops,
               speed: float) -> ControlLaw:
        """The law designed on ``system``/``loops`` at ``speed`` [rad/s]."""
        ...


@dataclass(frozen=True)
class VelocityDesign:
    """The paper's direct velocity feedback ``V_a = Gc V_s`` (nothing to design)."""

    gain: float = 200.0
    loops: str = "independent"
    name: str = "velocity"

    def describe(self) -> str:
        """One line of its parameters."""
        return f"velocity feedback, {self.loops} loops, Gc = {self.gain:g}"

    def design(self, system: SecondOrderSystem, loops: FeedbackLoops,
               speed: float) -> ControlLaw:
        """:class:`~wheeliso.control.laws.law.VelocityFeedback` ``(gain, groups=loops)``."""
        return VelocityFeedback(self.gain, groups=self.loops)


@dataclass(frozen=True, eq=False)
class SpeedSweep:
    """Closed-loop eigenvalues over ``speeds`` [rad/s]: ``frequencies_hz`` and
    ``damping`` of the oscillatory ones, (n_speeds, n_max) sorted by frequency and padded
    with NaN; ``max_real`` the largest real part per speed [1/s]."""

    speeds: FloatArray
    frequencies_hz: FloatArray
    damping: FloatArray
    max_real: FloatArray

    @property
    def min_damping(self) -> FloatArray:
        """The lowest damping ratio per speed (of any oscillatory eigenvalue)."""
        return np.asarray(np.nanmin(self.damping, axis=1))

    @property
    def stable(self) -> bool:
        """Every eigenvalue at every speed in the open left half-plane."""
        return bool(np.all(self.max_real < 0))


def oscillatory_damping(lam: NDArray[np.complex128]) -> tuple[FloatArray, FloatArray]:
    """Damped frequencies [Hz] and damping ratios ``-Re / |lambda|`` of the oscillatory
    eigenvalues in ``lam`` (upper half of each pair), sorted by frequency."""
    keep = np.flatnonzero(oscillatory(lam))
    keep = keep[np.argsort(lam[keep].imag, kind="stable")]
    z = lam[keep]
    return np.asarray(z.imag / (2 * np.pi)), np.asarray(-z.real / np.abs(z))


def closed_loop_sweep(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                      speeds: Sequence[float] | FloatArray) -> SpeedSweep:
    """The closed-loop eigenvalues of ``law`` on ``system`` at every speed [rad/s]
    (batched on the line in speed, :mod:`wheeliso.control.laws.speed_sweep`)."""
    s = np.asarray(speeds, dtype=float)
    return _speed_sweep(s, sweep_eigenvalues(system, loops, law, s))


def _speed_sweep(s: FloatArray, lams: Sequence[NDArray[np.complex128]]) -> SpeedSweep:
    rows = [oscillatory_damping(lam) for lam in lams]
    max_real = np.array([lam.real.max() for lam in lams], dtype=float)
    n = max(r[0].size for r in rows)
    f, z = np.full((s.size, n), np.nan), np.full((s.size, n), np.nan)
    for i, (fi, zi) in enumerate(rows):
        f[i, :fi.size], z[i, :zi.size] = fi, zi
    return SpeedSweep(s, f, z, max_real)


def steady_sweep(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                 speeds: Sequence[float] | FloatArray, wheel: Wheel,
                 case: ImbalanceCase = "static") -> tuple[FloatArray, FloatArray]:
    """Steady ``|Fx_out|`` [N] (n_speeds,) and actuator voltage amplitudes [V]
    (n_speeds, n_loops) for the wheel's imbalance ``case`` at every speed [rad/s]."""
    s = np.asarray(speeds, dtype=float)
    Y, names = sweep_steady_state(system, loops, law, s, imbalance_phasor(wheel, s, case=case))
    va = [names.index(f"Va_{m}") for m in loops.names]
    return np.abs(Y[:, names.index("Fx_out")]), np.abs(Y[:, va]).reshape(s.size, len(va))


def peak_actuator_voltage(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                          speeds: Sequence[float] | FloatArray, wheel: Wheel,
                          case: ImbalanceCase = "static") -> float:
    """The largest steady actuator voltage amplitude [V] over loops and ``speeds`` for
    the wheel's imbalance ``case`` (the ``max_Va_V`` of ``control_laws.csv``)."""
    return float(steady_sweep(system, loops, law, speeds, wheel, case)[1].max())


@dataclass(frozen=True, eq=False)
class LawResult:
    """One law of a comparison (see :func:`compare_laws`).

    ``law`` as designed at the comparison's design speed; ``sweep`` its closed-loop
    eigenvalues over the speeds; ``Fx_out_N`` and ``Va_V`` (n_speeds, n_loops) its steady
    response to the imbalance; ``Fx_out_at_critical_N`` and ``Va_at_critical_V`` (the
    largest over the loops) at the critical speed, which the peaks include (a coarse
    sweep may step over the resonance);
    ``margins`` per loop and ``disk_design`` / ``disk_worst`` at the design speed and the
    worst speed; ``noise_rms_N`` the RMS forces at O from the sensor noise (LQG, H2).
    """

    name: str
    description: str
    law: ControlLaw
    sweep: SpeedSweep
    Fx_out_N: FloatArray
    Va_V: FloatArray
    Fx_out_at_critical_N: float
    Va_at_critical_V: float
    margins: tuple[LoopMargin, ...]
    disk_design: DiskMargin
    disk_worst: DiskMargin
    noise_rms_N: dict[str, float] | None = None

    @property
    def min_damping_ratio(self) -> float:
        """The lowest closed-loop damping ratio over the speed range."""
        return float(np.nanmin(self.sweep.damping))

    @property
    def worst_speed(self) -> float:
        """The speed [rad/s] of the lowest damping ratio."""
        return float(self.sweep.speeds[int(np.nanargmin(self.sweep.min_damping))])

    @property
    def stable_over_speed_range(self) -> bool:
        """Stable at every speed of the sweep."""
        return self.sweep.stable

    @property
    def peak_Fx_out_N(self) -> float:
        """The largest steady ``|Fx_out|`` over the sweep and the critical speed [N]."""
        return max(float(self.Fx_out_N.max()), self.Fx_out_at_critical_N)

    @property
    def max_Va_V(self) -> float:
        """The largest actuator voltage amplitude over loops, the sweep and the critical
        speed [V]."""
        return max(float(self.Va_V.max()), self.Va_at_critical_V)

    @property
    def gain_margin_dB(self) -> float:
        """The smallest per-loop gain margin at the design speed [dB]."""
        return min(m.gain_margin_dB for m in self.margins)

    @property
    def phase_margin_deg(self) -> float:
        """The smallest per-loop phase margin at the design speed [deg]."""
        return min(m.phase_margin_deg for m in self.margins)

    def row(self) -> dict[str, object]:
        """The law's row of ``control_laws.csv`` (:data:`CSV_COLUMNS`)."""
        return {"law": self.name, "peak_Fx_out_N": self.peak_Fx_out_N,
                "Fx_out_at_critical_N": self.Fx_out_at_critical_N,
                "max_Va_V": self.max_Va_V, "min_damping_ratio": self.min_damping_ratio,
                "gain_margin_dB": self.gain_margin_dB,
                "phase_margin_deg": self.phase_margin_deg,
                "stable_over_speed_range": self.stable_over_speed_range}


@dataclass(frozen=True, eq=False, repr=False)
class LawComparison(AsData):
    """Several laws on the same plant over the same speeds (see :func:`compare_laws`).

    ``speeds`` [rad/s]; ``design_speed`` where every law was designed, ``critical_speed``
    the controlled platform's; ``uncontrolled_Fx_out_N`` the laminated platform in open
    loop (``uncontrolled_at_critical_N`` at the critical speed), ``passive_Fx_out_N`` the
    platform without layers (``None`` if not given), both over ``speeds``;
    ``skipped`` the laws that did not run, with why (H2 without slycot).
    """

    speeds: FloatArray
    design_speed: float
    critical_speed: float
    imbalance: str
    laws: tuple[LawResult, ...]
    uncontrolled_Fx_out_N: FloatArray
    uncontrolled_at_critical_N: float
    passive_Fx_out_N: FloatArray | None = None
    skipped: tuple[tuple[str, str], ...] = ()

    def rows(self) -> list[dict[str, object]]:
        """``control_laws.csv``: one row per law (:data:`CSV_COLUMNS`)."""
        return [r.row() for r in self.laws]

    def law(self, name: str) -> LawResult:
        """The law called ``name``."""
        for r in self.laws:
            if r.name == name:
                return r
        raise InputError(f"unknown law {name!r}; compared: {', '.join(r.name for r in self.laws)}")

    def plot(self, kind: str = "force", *, fig: object = None) -> object:
        """``"force"``: Fx_out against speed per law; ``"campbell"``: the closed-loop
        Campbell diagrams with damping ratios. Returns the figure."""
        from wheeliso.plot.control_laws import plot_law_campbell, plot_law_forces

        if kind == "force":
            return plot_law_forces(self, fig=fig)
        if kind == "campbell":
            return plot_law_campbell(self, fig=fig)
        raise InputError(f"kind must be 'force' or 'campbell', got {kind!r}")


def _sweep_once(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                speeds: FloatArray, wheel: Wheel, case: ImbalanceCase
                ) -> tuple[SpeedSweep, FloatArray, FloatArray]:
    """:func:`closed_loop_sweep` and :func:`steady_sweep` over ``speeds``."""
    fx, va = steady_sweep(system, loops, law, speeds, wheel, case)
    return closed_loop_sweep(system, loops, law, speeds), fx, va


def evaluate_law(d: LawDesign, system: SecondOrderSystem, loops: FeedbackLoops,
                 speeds: FloatArray, design_speed: float, critical_speed: float,
                 wheel: Wheel, case: ImbalanceCase = "static") -> LawResult:
    """Design ``d`` at ``design_speed`` and evaluate it over ``speeds`` (module docstring)."""
    law = d.design(system, loops, design_speed)
    sweep, fx, va = _sweep_once(system, loops, law, np.asarray(speeds, dtype=float), wheel,
                                case)
    fx_crit, va_crit = steady_sweep(system, loops, law, [critical_speed], wheel, case)
    worst = float(speeds[int(np.nanargmin(sweep.min_damping))])
    noise = None
    margins, disk_design = margins_at(system, loops, law, design_speed)
    if isinstance(d, LQGDesign) and isinstance(law, OutputFeedback) and sweep.stable:
        noise = noise_rms(system, loops, law, design_speed, d.sensor_noise)
    return LawResult(
        name=d.name, description=law.describe(), law=law, sweep=sweep, Fx_out_N=fx,
        Va_V=va, Fx_out_at_critical_N=float(fx_crit[0]), Va_at_critical_V=float(va_crit.max()),
        margins=margins, disk_design=disk_design,
        disk_worst=disk_margin(system, loops, law, worst), noise_rms_N=noise)


def compare_size(designs: Sequence[LawDesign]) -> int:
    """Units :func:`compare_laws` reports to its ``progress``: one per law (a skipped
    law too) and one for the uncontrolled and passive curves."""
    return len(designs) + 1


def compare_laws(result: ActiveControlResult, designs: Sequence[LawDesign],
                 speeds: Sequence[float] | FloatArray | None = None,
                 wheel: Wheel | None = None, *,
                 speeds_rpm: Sequence[float] | FloatArray | None = None,
                 passive: SecondOrderSystem | None = None,
                 case: ImbalanceCase = "static", progress: ProgressLike = None
                 ) -> LawComparison:
    """Every law of ``designs`` on the study's Ritz-basis plant, designed at the study's
    evaluation speed and evaluated at ``speeds`` [rad/s] (the Campbell sweep), or at
    ``speeds_rpm`` [rpm] (exactly one of the two).

    ``wheel`` (required): its imbalances [kg m, kg m^2] load the plant, by ``case``.
    ``passive``: the platform without layers (a small modal model of it) for the
    passive curve. An H2 law without slycot is skipped with the reason, never an error.
    ``progress`` (:mod:`wheeliso.progress`: a tqdm bar, a callable or a ``Progress``)
    is told of each law as a stage and of :func:`compare_size` units in all; the stages
    also go to the ``wheeliso.control`` log.
    """
    from wheeliso.control.laws.h2 import H2Design, h2_available

    names = [d.name for d in designs]
    if len(set(names)) != len(names):
        raise InputError(f"control.compare: law names must be unique, got {names}")
    s = np.asarray(spin_speeds(speeds, speeds_rpm, where="compare_laws"), dtype=float)
    if wheel is None:
        raise InputError("compare_laws: wheel (whose imbalance loads the plant) is required")
    system, loops = result.modal_system, result.modal_loops
    W, Wc = float(result.speed), float(result.critical_piezo.speed)
    stages = Stages.of(progress, total=compare_size(designs), logger=log)
    laws, skipped = [], []
    for d in designs:
        reason = h2_available() if isinstance(d, H2Design) else None
        if reason is not None:
            skipped.append((d.name, reason))
            stages.advance(1)
            continue
        stages.stage(f"control law {d.name}: designed, {s.size} speeds")
        laws.append(evaluate_law(d, system, loops, s, W, Wc, wheel, case))
        stages.advance(1)
    stages.stage("control laws: uncontrolled and passive curves")
    open_fx, _ = steady_sweep(system, loops, VelocityFeedback(0.0), [*s, Wc], wheel, case)
    passive_fx = None
    if passive is not None:
        from wheeliso.analysis.response import harmonic_response

        resp = harmonic_response(passive, s, imbalance_phasor(wheel, s, case=case))
        passive_fx = np.abs(resp.outputs[:, passive.outputs.index("Fx_out")])
    stages.advance(1)
    stages.done()
    return LawComparison(s, W, Wc, case, tuple(laws), open_fx[:-1], float(open_fx[-1]),
                         passive_fx, tuple(skipped))
