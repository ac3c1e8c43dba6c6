"""Actuator voltage limits: the voltage a control law needs against what the layers take.

A piezo actuator layer depolarises when the field across it approaches the material's
coercive field ``Ec``; :class:`~wheeliso.control.piezo.materials.PiezoMaterial` holds a
derated working field ``max_field`` (about a third of ``Ec``, with its source), and the
default voltage limit of a layer of thickness ``t_a`` is
:func:`~wheeliso.control.piezo.materials.default_voltage_limit`
``= max_field * t_a`` (125 V for the default material on the paper's 0.25 mm layers).

:func:`voltage_demand` is the steady actuator voltage a law needs for the design's
disturbances at every speed of the working range: for each speed ``W`` and each harmonic
``h`` of the disturbances, the closed loop's complex amplitude of ``Va_<loop>`` at
``omega = h W``, summed in magnitude over the harmonics (``sum_h |Va_h|``: the peak bound,
reached by a single harmonic such as the imbalance); with several disturbances (the
default static, dynamic and combined imbalance) the largest of them counts, each acting
alone. The margin is the limit over the
largest of them (``> 1``: the actuators never saturate in steady state).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.as_data import AsData
from wheeliso.control.laws.law import ControlLaw
from wheeliso.control.laws.speed_sweep import sweep_steady_state
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.disturbance import Disturbance
from wheeliso.errors import InputError, check_positive
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import to_rpm
from wheeliso.wheel import Wheel

FloatArray = NDArray[np.float64]

__all__ = ["VoltageDemand", "voltage_demand", "MAX_DEMAND_SPEEDS"]

#: Most speeds of a voltage-demand sweep (one closed loop and one complex solve per
#: speed and harmonic).
MAX_DEMAND_SPEEDS = 20000


@dataclass(frozen=True, eq=False, repr=False)
class VoltageDemand(AsData):
    """Steady actuator voltage over speed against the limit.

    Attributes
    ----------
    speeds : ndarray, shape (s,)
        Spin speeds [rad/s] (the working range).
    voltages : ndarray, shape (s, k)
        ``sum_h |Va_h|`` of each loop [V], the largest over the disturbances.
    loop_names : tuple of str
    limit : float
        The actuator voltage limit [V].
    law : str
        ``law.describe()``.
    disturbances : tuple of str
        What drives the loops.
    """

    speeds: FloatArray
    voltages: FloatArray
    loop_names: tuple[str, ...]
    limit: float
    law: str
    disturbances: tuple[str, ...]

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "speeds": ("speed",), "voltages": ("speed", "loop")}
    _units: ClassVar[Mapping[str, str]] = {"speeds": "rad/s", "voltages": "V", "limit": "V"}
    _coords: ClassVar[Mapping[str, str]] = {"speed": "speeds", "loop": "loop_names"}

    def _table(self) -> dict[str, Any]:
        """``speed_rpm`` and ``Va_<loop>_V``, the steady voltage of each loop."""
        return {"speed_rpm": to_rpm(self.speeds),
                **{f"Va_{n}_V": self.voltages[:, j] for j, n in enumerate(self.loop_names)}}

    @property
    def peak(self) -> float:
        """Largest voltage of any loop over the range [V]."""
        return float(self.voltages.max())

    @property
    def peak_speed(self) -> float:
        """Speed of :attr:`peak` [rad/s]."""
        return float(self.speeds[int(np.argmax(self.voltages.max(axis=1)))])

    @property
    def peak_loop(self) -> str:
        """Loop of :attr:`peak`."""
        return self.loop_names[int(np.argmax(self.voltages.max(axis=0)))]

    @property
    def margin(self) -> float:
        """``limit / peak`` [-] (inf when no voltage is needed)."""
        return float(self.limit / self.peak) if self.peak > 0 else float("inf")

    @property
    def within_limit(self) -> bool:
        """True when the steady demand stays at or below the limit at every speed."""
        return self.peak <= self.limit

    def plot(self, *, ax: Any = None) -> Any:
        """Peak voltage against speed with the limit marked; returns the axes."""
        from wheeliso.plot.limits import plot_voltage_demand

        return plot_voltage_demand(self, ax=ax)


def voltage_demand(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                   wheel: Wheel, disturbances: Sequence[Disturbance], speeds: ArrayLike,
                   limit: float) -> VoltageDemand:
    """The steady actuator voltages of ``law`` at ``speeds`` [rad/s] (module docstring)."""
    w = np.atleast_1d(np.asarray(speeds, dtype=float))
    if w.ndim != 1 or w.size < 1 or not np.all(np.isfinite(w)):
        raise InputError(f"speeds must be finite spin speeds [rad/s], got shape {w.shape}")
    if w.size > MAX_DEMAND_SPEEDS:
        raise InputError(f"voltage demand over {w.size} speeds; at most {MAX_DEMAND_SPEEDS} "
                         "(MAX_DEMAND_SPEEDS)")
    lim = check_positive("voltage_limit_V", limit)
    if not disturbances:
        raise InputError("voltage demand needs at least one disturbance")
    out = np.zeros((w.size, loops.n_pairs))
    for d in disturbances:  # all speeds at once per harmonic (control.laws.speed_sweep)
        one = np.zeros((w.size, loops.n_pairs))
        for h in d.harmonics(wheel, w):
            F = np.zeros((w.size, system.n_inputs), dtype=complex)
            for name, p in h.phasors.items():
                F[:, system.input_index(name)] = p
            Y, names = sweep_steady_state(system, loops, law, w, F, frequencies=h.order * w)
            one += np.abs(Y[:, [names.index(f"Va_{m}") for m in loops.names]])
        out = np.maximum(out, one)
    return VoltageDemand(speeds=w, voltages=out, loop_names=loops.names, limit=lim,
                         law=law.describe(), disturbances=tuple(d.name for d in disturbances))
