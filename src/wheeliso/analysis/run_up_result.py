"""The result of a run-up (:func:`wheeliso.analysis.run_up.run_up`): record, envelope,
steady amplitude and peaks, by channel name."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.response import column_name
from wheeliso.as_data import AsData
from wheeliso.disturbance import SpeedProfile
from wheeliso.errors import InputError
from wheeliso.units import to_rpm

__all__ = ["InitialState", "RunUpPeak", "RunUpResult"]

FloatArray = NDArray[np.float64]
InitialState = Literal["steady", "rest"]


@dataclass(frozen=True)
class RunUpPeak:
    """The largest value of a channel over a run (or of its steady amplitude).

    Attributes
    ----------
    value : float
        [N or N m].
    speed : float
        Spin speed where it occurs [rad/s].
    time : float or None
        When it occurs [s] (``None`` for a steady amplitude).
    """

    value: float
    speed: float
    time: float | None = None


@dataclass(frozen=True, eq=False, repr=False)
class RunUpResult(AsData):
    """A run-up (or run-down): the record, its envelope and the steady amplitude beside it.

    Attributes
    ----------
    times, speeds : ndarray, shape (n,)
        Sample times [s] and spin speeds [rad/s].
    outputs : ndarray, shape (n, p)
        Instantaneous outputs, named ``output_names`` [N, N m].
    output_names : tuple of str
    channels : tuple of str
        The outputs, then the radial resultants the system has
        (:data:`wheeliso.analysis.run_up.RADIAL_CHANNELS`).
    envelope_times, envelope_speeds : ndarray, shape (w,)
        Middle sample of each window (module docstring) [s, rad/s].
    envelope : ndarray, shape (c, w)
        Peak ``|y|`` of each channel per window.
    steady_speeds : ndarray, shape (s,)
        Ascending: the envelope's speeds and the critical speeds in the profile's range.
    steady : ndarray, shape (c, s)
        Steady amplitude of each channel there (``sum_h |Y_h|``; resultants
        ``sum_h (|a+| + |a-|)``).
    peak_values, peak_speeds, peak_times : ndarray, shape (c,)
        Largest refined ``|y|`` per channel over the complete windows, and where.
    critical : tuple of CriticalSpeed
        Critical speeds excited by the run-up's disturbances with ``|speed|`` in the
        profile's range.
    disturbances : tuple of str
        Names of the disturbances driving the run.
    description : str
        Theirs, joined.
    profile : SpeedProfile
    time_step : float
        [s].
    samples_per_period : int
    initial : {"steady", "rest"}
    window_revolutions : float
        Length of the envelope's windows in revolutions (``1 / min|h|``).
    """

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "times": ("time",), "speeds": ("time",), "outputs": ("time", "output"),
        "envelope_times": ("window",), "envelope_speeds": ("window",),
        "envelope": ("channel", "window"), "steady_speeds": ("steady_speed",),
        "steady": ("channel", "steady_speed"), "peak_values": ("channel",),
        "peak_speeds": ("channel",), "peak_times": ("channel",)}
    _units: ClassVar[Mapping[str, str]] = {
        "times": "s", "speeds": "rad/s", "outputs": "N, N m", "envelope_times": "s",
        "envelope_speeds": "rad/s", "envelope": "N, N m", "steady_speeds": "rad/s",
        "steady": "N, N m", "peak_values": "N, N m", "peak_speeds": "rad/s",
        "peak_times": "s"}
    _coords: ClassVar[Mapping[str, str]] = {
        "time": "times", "output": "output_names", "channel": "channels",
        "window": "envelope_times", "steady_speed": "steady_speeds"}

    def _table(self) -> dict[str, Any]:
        """The columns of ``run_up.csv``: ``time_s, speed_rpm`` and each output at O,
        instantaneous (``Fx_out_N`` ...)."""
        return {"time_s": self.times, "speed_rpm": to_rpm(self.speeds),
                **{column_name(n, is_input=False): self.outputs[:, j]
                   for j, n in enumerate(self.output_names)}}

    times: FloatArray
    speeds: FloatArray
    outputs: FloatArray
    output_names: tuple[str, ...]
    channels: tuple[str, ...]
    envelope_times: FloatArray
    envelope_speeds: FloatArray
    envelope: FloatArray
    steady_speeds: FloatArray
    steady: FloatArray
    peak_values: FloatArray
    peak_speeds: FloatArray
    peak_times: FloatArray
    critical: tuple[CriticalSpeed, ...]
    disturbances: tuple[str, ...]
    description: str
    profile: SpeedProfile
    time_step: float
    samples_per_period: int
    initial: InitialState
    window_revolutions: float = 1.0

    def _channel(self, name: str) -> int:
        if name not in self.channels:
            raise InputError(f"unknown run-up channel {name!r}; available: "
                             f"{', '.join(self.channels)}")
        return self.channels.index(name)

    def output(self, name: str) -> FloatArray:
        """Instantaneous output ``name`` over time, shape (n,)."""
        if name not in self.output_names:
            raise InputError(f"unknown output {name!r}; available: "
                             f"{', '.join(self.output_names)}")
        return self.outputs[:, self.output_names.index(name)]

    def envelope_of(self, name: str) -> FloatArray:
        """Envelope of channel ``name`` at :attr:`envelope_speeds`, shape (w,)."""
        return self.envelope[self._channel(name)]

    def steady_of(self, name: str) -> FloatArray:
        """Steady amplitude of channel ``name`` at :attr:`steady_speeds`, shape (s,)."""
        return self.steady[self._channel(name)]

    def steady_at_envelope(self, name: str) -> FloatArray:
        """Steady amplitude of channel ``name`` at :attr:`envelope_speeds`, shape (w,)."""
        idx = np.searchsorted(self.steady_speeds, self.envelope_speeds)
        return self.steady_of(name)[idx]

    def peak(self, name: str) -> RunUpPeak:
        """The run's largest ``|y|`` of channel ``name``, its speed and time."""
        i = self._channel(name)
        return RunUpPeak(float(self.peak_values[i]), float(self.peak_speeds[i]),
                         float(self.peak_times[i]))

    def steady_peak(self, name: str) -> RunUpPeak:
        """The largest steady amplitude of channel ``name`` over :attr:`steady_speeds`."""
        s = self.steady_of(name)
        j = int(np.argmax(s))
        return RunUpPeak(float(s[j]), float(self.steady_speeds[j]))

    def nearest_critical(self, name: str) -> CriticalSpeed | None:
        """Of :attr:`critical`, the one nearest the steady peak of channel ``name``."""
        at = abs(self.steady_peak(name).speed)
        return min(self.critical, key=lambda c: abs(abs(c.speed) - at), default=None)

    def plot(self, fig: Any = None, **kwargs: Any) -> Any:
        """Draw with :func:`wheeliso.plot.run_up.plot_run_up`; returns the figure."""
        from wheeliso.plot.run_up import plot_run_up

        return plot_run_up(self, fig=fig, **kwargs)
