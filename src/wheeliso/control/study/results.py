"""Result types of the active-control study (:mod:`wheeliso.control.study.run`).

Frozen, typed dataclasses holding numbers and curves only; each ``.plot()`` delegates
to :mod:`wheeliso.plot.control` (imported there, lazily) and returns the figure or axes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.as_data import AsData
from wheeliso.control.laws.closed_loop import StabilityResult
from wheeliso.control.laws.law import ClosedLoop, ControlLaw
from wheeliso.control.piezo.layers import PiezoPlatform
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.controllability import ControllabilityReport
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:  # python-control (and scipy.signal) load only when used
    import control

FloatArray = NDArray[np.float64]

__all__ = [
    "DampingRow",
    "SteadyAmplitudes",
    "ControlledResponse",
    "GainStudy",
    "DetunedCase",
    "ActiveControlResult",
    "PLOT_KINDS",
]

#: What :meth:`ActiveControlResult.plot` draws besides the responses (by their names).
PLOT_KINDS = ("gain_study", "damping", "steady")


@dataclass(frozen=True, repr=False)
class DampingRow(AsData):
    """One mode of Table 4: eigenvalues ``s/2pi + i wd/2pi`` [Hz] and damping ratios."""

    label: str
    mode_type: str
    eigenvalue_before_hz: complex
    eigenvalue_after_hz: complex
    damping_before: float
    damping_after: float

    def plot(self, *, ax: Any = None) -> Any:
        """Damping ratio of this mode before and after control (bars); returns the axes."""
        from wheeliso.plot.control import plot_damping_table

        return plot_damping_table((self,), ax=ax)


@dataclass(frozen=True, eq=False, repr=False)
class SteadyAmplitudes(AsData):
    """Steady harmonic amplitudes ``|Y|`` of every output, without and with control.

    ``case``: ``"static"`` / ``"dynamic"`` imbalance at ``speed`` [rad/s]; amplitudes in
    the outputs' units (N, N m, V), keyed by output name.
    """

    case: str
    speed: float
    open_loop: dict[str, float]
    closed_loop: dict[str, float]

    def ratio(self, name: str) -> float:
        """Controlled over uncontrolled amplitude of output ``name``."""
        return self.closed_loop[name] / self.open_loop[name]

    def plot(self, *, names: tuple[str, ...] | None = None, ax: Any = None) -> Any:
        """Amplitudes without and with control (bars per output); returns the axes."""
        from wheeliso.plot.control import plot_steady_amplitudes

        return plot_steady_amplitudes(self, names=names, ax=ax)


@dataclass(frozen=True, eq=False, repr=False)
class ControlledResponse(AsData):
    """A time response without (``open_loop``) and with (``closed_loop``) control.

    Signals (arrays over ``t``) keyed by name: the wheel CoM (node 1) coordinates
    ``x, y, z`` [m], ``alpha, beta, gamma`` [rad]; the outputs at O ``Fx_out``.. [N, N m];
    sensor and actuator voltages ``Vs_<loop>``, ``Va_<loop>`` [V]. ``input`` is the
    disturbance: ``{input name: samples}``. For impulses ``frequencies_hz`` and the
    single-sided amplitude spectra ``2 |FFT| / N`` of the forces at O are filled.
    """

    name: str
    description: str
    t: FloatArray
    speed: float
    input: dict[str, FloatArray]
    open_loop: dict[str, FloatArray]
    closed_loop: dict[str, FloatArray]
    frequencies_hz: FloatArray | None = None
    spectra_open: dict[str, FloatArray] = field(default_factory=dict)
    spectra_closed: dict[str, FloatArray] = field(default_factory=dict)

    def signal(self, name: str, *, controlled: bool) -> FloatArray:
        """Samples of signal ``name`` with (``controlled=True``) or without control."""
        src = self.closed_loop if controlled else self.open_loop
        if name not in src:
            raise InputError(f"unknown signal {name!r}; available: {', '.join(src)}")
        return src[name]

    def steady_amplitude(self, name: str, *, controlled: bool) -> float:
        """The steady amplitude of signal ``name``: its largest ``|y|`` over the last
        tenth of the record (what the figures write beside a long record)."""
        tail = self.t >= self.t[0] + 0.9 * (self.t[-1] - self.t[0])
        return float(np.max(np.abs(self.signal(name, controlled=controlled)[tail])))

    def plot(self, *, signals: tuple[str, ...] | None = None, fig: Any = None) -> Any:
        """Without and with control over time (impulses: and their spectra); returns the
        figure (:func:`~wheeliso.plot.control.plot_response`)."""
        from wheeliso.plot.control import plot_response

        return plot_response(self, signals=signals, fig=fig)


@dataclass(frozen=True, eq=False, repr=False)
class GainStudy(AsData):
    """Fig. 16: steady amplitudes under static imbalance at ``speed`` versus gain.

    ``Fx_out`` [N] per gain; ``actuator_voltages`` [V], shape (n_gains, n_loops);
    ``chosen_gain`` the gain of the study's law, ``description`` a title line.
    """

    gains: FloatArray
    speed: float
    Fx_out: FloatArray
    actuator_voltages: FloatArray
    loop_names: tuple[str, ...]
    chosen_gain: float | None = None
    description: str = ""

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "gains": ("gain",), "Fx_out": ("gain",), "actuator_voltages": ("gain", "loop")}
    _units: ClassVar[Mapping[str, str]] = {"speed": "rad/s", "Fx_out": "N",
                                           "actuator_voltages": "V"}
    _coords: ClassVar[Mapping[str, str]] = {"gain": "gains", "loop": "loop_names"}

    def _table(self) -> dict[str, Any]:
        """The columns of ``control_gain_study.csv``: ``gain``, ``Fx_out_N`` and
        ``Va_<loop>_V``."""
        return {"gain": self.gains, "Fx_out_N": self.Fx_out,
                **{f"Va_{n}_V": self.actuator_voltages[:, j]
                   for j, n in enumerate(self.loop_names)}}

    @property
    def max_actuator_voltage(self) -> FloatArray:
        """Largest actuator voltage amplitude over the loops, per gain [V]."""
        return np.asarray(self.actuator_voltages.max(axis=1))

    def plot(self, *, fig: Any = None) -> Any:
        """Fx_out and actuator voltages versus gain; returns the figure."""
        from wheeliso.plot.control import plot_gain_curves

        return plot_gain_curves(self, fig=fig)


@dataclass(frozen=True, eq=False)
class DetunedCase:
    """The imbalance excited ``offset_hz`` above the forward whirl ``w2`` (not on it).

    ``speed`` [rad/s] solves ``speed / 2 pi = f_w2(speed) + offset_hz`` with ``f_w2`` the
    damped frequency [Hz] of the uncontrolled forward whirl at that speed (``w2_hz``);
    ``half_bandwidths`` is ``offset_hz / (zeta_w2 f_w2)``. ``steady``: the static
    imbalance there, without and with the study's law; ``gain_study``: ``Fx_out`` and the
    actuator voltages versus gain there.
    """

    offset_hz: float
    speed: float
    w2_hz: float
    w2_damping: float
    steady: SteadyAmplitudes
    gain_study: GainStudy

    @property
    def half_bandwidths(self) -> float:
        """The offset in half-power half-bandwidths ``zeta f`` of ``w2`` [-]."""
        return self.offset_hz / (self.w2_damping * self.w2_hz)


@dataclass(frozen=True, eq=False, repr=False)
class ActiveControlResult(AsData):
    """Everything of the active-control study (see :func:`active_control_study`).

    Attributes
    ----------
    settings : ActiveControlSettings
    law : ControlLaw
        The law that closed the loop (default ``VelocityFeedback(gain, groups=loops)``).
    platform : PiezoPlatform
        Laminated FE system (open loop) and its full-size loops.
    modal_system : SecondOrderSystem
        ``platform.system`` on ``settings.n_modes`` modes; ``modal_loops`` projected.
    critical_passive, critical_piezo : CriticalSpeed
        Forward-whirl imbalance-excited critical speed without / with the layers.
    speed : float
        Evaluation speed [rad/s].
    damping : tuple of DampingRow
        Table 4 at ``speed`` with ``settings.gain``.
    controllability : ControllabilityReport
        First six modes, actuators as inputs (Eq. 32).
    stability : StabilityResult
        The chosen gain at ``speed`` and ``impulse_speed`` (full system).
    steady : dict of SteadyAmplitudes
        ``"static"``, ``"dynamic"`` imbalance at ``speed``.
    responses : dict of ControlledResponse
        ``"static"`` (Fig. 11), ``"dynamic"`` (Fig. 12), ``"axial_harmonic"`` (Fig. 13),
        ``"impulse_x"`` (Fig. 14), ``"impulse_z"`` (Fig. 15).
    gain_study : GainStudy
        Fig. 16.
    closed_loop : ClosedLoop
        Closed loop at ``speed`` on the Ritz basis (:func:`control_basis`), named
        inputs ``Fx..Tz`` and outputs ``Fx_out..Mz_out, Vs_*, Va_*``; :attr:`state_space`
        is the same as a python-control system, made when first asked for (python-control
        and ``scipy.signal`` cost about a second to import, which a run that only reads
        the loop's matrices does not pay).
    axial_frequency_hz : float
        ``w5`` of Fig. 13 (axial translation, before control, at ``speed``).
    timings : dict of float
        Wall time per stage [s].
    detuned : DetunedCase or None
        The static imbalance ``settings.detuning_hz`` above ``w2``
        (:func:`~wheeliso.control.study.detuned.detuned_case`); ``None`` without detuning.
    """

    settings: ActiveControlSettings
    law: ControlLaw
    platform: PiezoPlatform
    modal_system: SecondOrderSystem
    modal_loops: FeedbackLoops
    critical_passive: CriticalSpeed
    critical_piezo: CriticalSpeed
    speed: float
    damping: tuple[DampingRow, ...]
    controllability: ControllabilityReport
    stability: StabilityResult
    steady: dict[str, SteadyAmplitudes]
    responses: dict[str, ControlledResponse]
    gain_study: GainStudy
    closed_loop: ClosedLoop
    axial_frequency_hz: float
    timings: dict[str, float]
    detuned: DetunedCase | None = None

    @property
    def state_space(self) -> control.StateSpace:
        """:attr:`closed_loop` as a named ``control.StateSpace`` (made at each call)."""
        return self.closed_loop.state_space()

    @property
    def loop_names(self) -> tuple[str, ...]:
        """Names of the sensor/actuator pairs."""
        return self.platform.loops.names

    def plot(self, kind: str = "gain_study", *, fig: Any = None, ax: Any = None) -> Any:
        """One figure of the study: a response by name (``"static"``, ``"impulse_x"``..)
        or ``"gain_study"`` on ``fig``; ``"damping"`` (Table 4) or ``"steady"`` (static
        imbalance) on ``ax``. Returns the figure or the axes."""
        if kind in self.responses:
            return self.responses[kind].plot(fig=fig)
        if kind == "gain_study":
            return self.gain_study.plot(fig=fig)
        if kind == "steady":
            return self.steady["static"].plot(ax=ax)
        if kind != "damping":
            raise InputError(f"kind must be one of {', '.join((*self.responses, *PLOT_KINDS))}"
                             f", got {kind!r}")
        from wheeliso.plot.control import plot_damping_table

        return plot_damping_table(self.damping, ax=ax)
