"""Spectra of the loads at O: speed-averaged harmonic spectra, broadband input, hard mount.

Three things a jitter budget asks of an isolator, each for the wheel on the isolator and
for the wheel **hard-mounted** (bolted to a rigid spacecraft at O), with the ratio:

- the **speed-averaged spectrum** of each harmonic disturbance of the design (the
  one-sided PSD of each output at O, its RMS and the cumulative RMS against frequency,
  for a wheel-speed distribution; derivation in :mod:`wheeliso.analysis.speed_average`);
- the **broadband spectrum**: a load PSD at the wheel CoM (components mutually
  uncorrelated, :mod:`wheeliso.disturbance.broadband`) at one spin speed ``W`` gives the
  output PSDs ``S_y(f) = sum_j |H_yj(f)|^2 S_j(f)`` with the transfer matrix of the spine
  at ``w = 2 pi f``::

      H(w) = (Cd(f) + i w Cv - w^2 Ca) (K(f) + i w (C + W G1) - w^2 M)^-1 B,

  and their RMS, ``integral S_y df`` by trapezoids over the table's band on a grid of
  ``n_frequencies`` log-spaced points, the table's own frequencies and
  :data:`RESONANCE_POINTS` points within ``+-RESONANCE_SPAN`` half-power half-widths
  ``zeta f_k`` of each damped natural frequency ``f_k`` at ``W`` in the band;
- the **isolation**: ``20 log10(RMS_isolator / RMS_hard)`` per output [dB], negative
  where the isolator helps.

Every spectrum is solved by :func:`~wheeliso.analysis.response.harmonic_response`, so a
viscoelastic system's ``K(f)`` and ``Cd(f)`` (its
:attr:`~wheeliso.models.system.SecondOrderSystem.moduli`) enter at each frequency of the
grid exactly; only the grid's resonance points use an estimate of where the resonances
of such a system lie (:func:`resonances`).

Hard mount
----------
A wheel bolted to a rigid base does not move, so the base reacts the disturbance loads
themselves: at O the force is the force at the wheel CoM and the moment is
``M_O = T + r x F`` with ``r = (0, 0, h)`` from O up to the CoM (``h = h_AF + h_AO``),
i.e. ``Mx = Tx - h Fy``, ``My = Ty + h Fx``, ``Mz = Tz``. This is the constant transfer
matrix :func:`hard_mount_transfer` (:func:`wheeliso.models.support.force_transfer`),
applied to the same input phasors or PSDs as the isolator's ``H``; it is also the
isolator's static limit ``H(0)`` at rest (tests/verification/test_spectra.py).

A system with outputs beyond the loads at O (the wheel coupled to a spacecraft
structure, :func:`wheeliso.structure.coupling.couple`: the payload nodes' motion) has
its spectra of every output on the isolator; the hard mount has the loads at O only
(:func:`hard_mount_outputs`: a payload on a rigid spacecraft does not move), so its
:class:`OutputSpectrum` holds those columns alone and :attr:`SpectrumComparison.ratio_db`
is NaN for the others.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.campbell import CampbellResult
from wheeliso.analysis.modal import modal
from wheeliso.analysis.response import harmonic_response
from wheeliso.analysis.spectrum_settings import SpectrumSettings, SpeedDistribution
from wheeliso.analysis.speed_average import (
    UndampedResonance,
    crossing_speeds,
    frequency_grid,
    harmonic_powers,
    speed_average,
)
from wheeliso.as_data import AsData
from wheeliso.disturbance import INPUT_NAMES, BroadbandPSD, Disturbance
from wheeliso.errors import InputError
from wheeliso.models.outputs import OUTPUT_NAMES
from wheeliso.models.support import force_transfer
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

__all__ = ["MOUNTS", "SOURCES", "OutputSpectrum", "Spectra", "SpectrumComparison",
           "broadband_grid", "broadband_output_psd", "broadband_spectra", "design_spectra",
           "hard_mount_outputs", "hard_mount_transfer", "resonances", "rigid_output_psd",
           "speed_averaged_spectra"]

FloatArray = NDArray[np.float64]

SOURCES = ("speed_averaged", "broadband")
MOUNTS = ("isolator", "hard_mounted")
#: Points around each resonance of the broadband grid, spanning this many half-widths.
RESONANCE_POINTS = 81
RESONANCE_SPAN = 10.0
#: Below this damping ratio a resonance in the band makes the broadband RMS infinite.
MIN_DAMPING_RATIO = 1e-9


@dataclass(frozen=True, repr=False)
class OutputSpectrum(AsData):
    """One-sided PSDs of outputs against frequency, with their mean squares.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (F,)
        Increasing frequencies [Hz].
    psd : ndarray, shape (F, p)
        ``S_y(f)`` per output [N^2/Hz, (N m)^2/Hz].
    cumulative : ndarray, shape (F, p)
        Mean square from 0 Hz up to each frequency [N^2, (N m)^2] (for the speed-averaged
        spectra it includes what lies below the grid).
    mean_square : ndarray, shape (p,)
        ``integral_0^inf S_y df``.
    output_names : tuple of str
    """

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "frequencies_hz": ("frequency",), "psd": ("frequency", "output"),
        "cumulative": ("frequency", "output"), "mean_square": ("output",)}
    _units: ClassVar[Mapping[str, str]] = {
        "frequencies_hz": "Hz", "psd": "N^2/Hz, N^2 m^2/Hz", "cumulative": "N^2, N^2 m^2",
        "mean_square": "N^2, N^2 m^2"}
    _coords: ClassVar[Mapping[str, str]] = {
        "frequency": "frequencies_hz", "output": "output_names"}

    frequencies_hz: FloatArray
    psd: FloatArray
    cumulative: FloatArray
    mean_square: FloatArray
    output_names: tuple[str, ...]

    @property
    def rms(self) -> FloatArray:
        """RMS per output, ``sqrt(mean_square)`` [N, N m]."""
        return np.sqrt(self.mean_square)

    @property
    def cumulative_rms(self) -> FloatArray:
        """Cumulative RMS ``sqrt(integral_0^f S df)`` (F, p) [N, N m]."""
        return np.sqrt(self.cumulative)

    def index(self, name: str) -> int:
        """Column of output ``name``."""
        if name not in self.output_names:
            raise InputError(f"unknown output {name!r}; available: "
                             f"{', '.join(self.output_names)}")
        return self.output_names.index(name)


@dataclass(frozen=True, repr=False)
class SpectrumComparison(AsData):
    """One source's spectra on the isolator and hard-mounted, on one frequency grid.

    Attributes
    ----------
    source : {"speed_averaged", "broadband"}
    name, description : str
        The disturbance's (``"combined"``, ``"harmonics"``) or the PSD's (``"broadband"``).
    isolator, hard_mounted : OutputSpectrum
        The hard mount's: the loads at O among the outputs (:func:`hard_mount_outputs`).
    speed : float, optional
        The spin speed of a broadband spectrum [rad/s]; ``None`` when speed-averaged.
    """

    source: str
    name: str
    description: str
    isolator: OutputSpectrum
    hard_mounted: OutputSpectrum
    speed: float | None = None

    @property
    def ratio_db(self) -> FloatArray:
        """``20 log10(RMS_isolator / RMS_hard)`` per output [dB]; NaN where either is 0
        or absent (a payload's motion has no hard mount)."""
        iso, hard = self.isolator.rms, self.hard_mounted.rms
        if self.hard_mounted.output_names != self.isolator.output_names:
            names = self.hard_mounted.output_names
            hard = np.array([hard[names.index(n)] if n in names else 0.0
                             for n in self.isolator.output_names])
        ok = (iso > 0) & (hard > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(ok, 20.0 * np.log10(np.where(ok, iso / np.where(ok, hard, 1.0),
                                                         1.0)), np.nan)

    def plot(self, axes: Any = None, **kwargs: Any) -> Any:
        """Draw with :func:`wheeliso.plot.spectra.plot_spectrum_comparison`."""
        from wheeliso.plot.spectra import plot_spectrum_comparison

        return plot_spectrum_comparison(self, axes, **kwargs)


@dataclass(frozen=True, repr=False)
class Spectra(AsData):
    """Every spectrum of a design: one :class:`SpectrumComparison` per source.

    Attributes
    ----------
    distribution : SpeedDistribution
        The wheel-speed distribution of the speed-averaged entries.
    com_height : float
        ``h`` of the hard mount [m]: the wheel CoM above O.
    entries : tuple of SpectrumComparison
        Speed-averaged, one per disturbance of the design (in its order), then the
        broadband one if the design has a PSD.
    """

    distribution: SpeedDistribution
    com_height: float
    entries: tuple[SpectrumComparison, ...]

    def entry(self, source: str, name: str) -> SpectrumComparison:
        """The entry of ``source`` and ``name`` (e.g. ``"speed_averaged", "combined"``)."""
        for e in self.entries:
            if e.source == source and e.name == name:
                return e
        known = ", ".join(f"{e.source}/{e.name}" for e in self.entries)
        raise InputError(f"no spectrum {source}/{name}; available: {known}")

    def plot(self, fig: Any = None) -> Any:
        """Draw with :func:`wheeliso.plot.spectra.plot_spectra`; returns the figure."""
        from wheeliso.plot.spectra import plot_spectra

        return plot_spectra(self, fig)


def hard_mount_outputs(system: SecondOrderSystem) -> tuple[str, ...]:
    """The outputs of ``system`` a hard mount has: its loads at O, in its order."""
    return tuple(o for o in system.outputs if o in OUTPUT_NAMES)


def hard_mount_transfer(system: SecondOrderSystem, com_height: float,
                        outputs: tuple[str, ...] | None = None) -> FloatArray:
    """Loads at O of the wheel bolted to a rigid base, per unit input: (p, m).

    Rows follow ``outputs`` (default ``system.outputs``; each a load at O:
    :func:`hard_mount_outputs`), columns ``system.inputs`` (inputs other than ``Fx..Tz``
    give nothing). ``com_height`` [m] is the wheel CoM above O (module docstring).
    """
    rows = system.outputs if outputs is None else outputs
    T6 = force_transfer(float(com_height))  # rows Fx_out..Mz_out, columns Fx..Tz
    T = np.zeros((len(rows), system.n_inputs))
    for i, out in enumerate(rows):
        if out not in OUTPUT_NAMES:
            raise InputError(f"the hard mount gives the loads at O ({', '.join(OUTPUT_NAMES)}"
                             f"); the system has the output {out!r}: take the rows of "
                             "hard_mount_outputs(system)")
        for j, inp in enumerate(system.inputs):
            if inp in INPUT_NAMES:
                T[i, j] = T6[OUTPUT_NAMES.index(out), INPUT_NAMES.index(inp)]
    return T


def _spectrum(f: FloatArray, psd: FloatArray, names: tuple[str, ...]) -> OutputSpectrum:
    from scipy.integrate import cumulative_trapezoid
    cum = cumulative_trapezoid(psd, f, axis=0, initial=0.0)
    return OutputSpectrum(frequencies_hz=f, psd=psd, cumulative=cum, mean_square=cum[-1],
                          output_names=names)


def speed_averaged_spectra(
    system: SecondOrderSystem, wheel: Wheel, disturbance: Disturbance,
    distribution: SpeedDistribution, *, transfer: FloatArray, n_frequencies: int,
    campbell: CampbellResult | None = None, hard_outputs: tuple[str, ...] | None = None,
) -> SpectrumComparison:
    """Speed-averaged spectra of ``disturbance``'s harmonics, isolator and hard mount.

    ``transfer`` is :func:`hard_mount_transfer` with rows ``hard_outputs`` (default
    ``system.outputs``); ``campbell`` (of ``system``) seeds the speed grid at the
    resonance crossings. Derivation, closed forms and numerics:
    :mod:`wheeliso.analysis.speed_average`.
    """
    hard = _hard_names(system, transfer, hard_outputs)
    orders, evaluate = harmonic_powers(system, wheel, disturbance, np.asarray(transfer))
    seeds = np.zeros(0) if campbell is None else np.concatenate(
        [crossing_speeds(campbell, h) for h in orders])
    f = frequency_grid(orders, distribution, n_frequencies)
    psd, cum, ms = speed_average(evaluate, orders, distribution, f, seeds=seeds,
                                 what=repr(disturbance.name))
    p = system.n_outputs
    names = system.outputs
    return SpectrumComparison(
        source="speed_averaged", name=disturbance.name, description=disturbance.description,
        isolator=OutputSpectrum(f, psd[:, :p], cum[:, :p], ms[:p], names),
        hard_mounted=OutputSpectrum(f, psd[:, p:], cum[:, p:], ms[p:], hard))


def _hard_names(system: SecondOrderSystem, transfer: FloatArray,
                hard_outputs: tuple[str, ...] | None) -> tuple[str, ...]:
    names = system.outputs if hard_outputs is None else tuple(hard_outputs)
    if np.shape(transfer) != (len(names), system.n_inputs):
        raise InputError(f"transfer must be ({len(names)}, {system.n_inputs}): a row per "
                         f"hard_outputs ({', '.join(names)}); got {np.shape(transfer)}")
    return names


def broadband_grid(system: SecondOrderSystem, psd: BroadbandPSD, speed: float,
                   n_frequencies: int) -> FloatArray:
    """Frequencies [Hz] of a broadband spectrum: log-spaced over the band, the table's
    points and :data:`RESONANCE_POINTS` around each damped natural frequency at ``speed``
    [rad/s]."""
    f1, f2 = psd.band_hz
    parts = [np.geomspace(f1, f2, n_frequencies), np.asarray(psd.frequencies_hz)]
    for fk, zk in zip(*resonances(system, speed), strict=True):
        if not f1 <= fk <= f2:
            continue
        if zk < MIN_DAMPING_RATIO:
            raise UndampedResonance(f"the mode at {fk:.4g} Hz (at {speed * 30 / math.pi:.6g} rpm) "
                             f"lies in the broadband PSD's band with damping ratio "
                             f"{zk:.2g}: its RMS response is infinite; add damping")
        pts = fk * (1.0 + zk * np.linspace(-RESONANCE_SPAN, RESONANCE_SPAN,
                                           RESONANCE_POINTS))
        parts.append(pts[(pts >= f1) & (pts <= f2)])
    return np.unique(np.concatenate(parts))


def resonances(system: SecondOrderSystem, speed: float) -> tuple[FloatArray, FloatArray]:
    """Damped natural frequencies [Hz] and damping ratios at ``speed`` [rad/s] that place
    the broadband grid's resonance points.

    An elastic system's modes (:func:`~wheeliso.analysis.modal.modal`). A viscoelastic
    system's resonances have no modes of one frequency; they are estimated from the modes
    of its reference ``K`` by modal strain energy: mode ``k`` (shape ``v``, frequency
    ``f_k``) keeps the share ``s_j = v^H K_j v / v^H K v`` of its strain energy in
    material ``j``, so its stiffness becomes ``1 + sum_j s_j (r_j(f_k) - 1)`` times the
    reference: the frequency scales with the square root of its real part and the loss
    adds half its imaginary part to the damping ratio. An estimate for the grid only: the
    spectrum itself is solved with ``K(f)`` exactly at every point.
    """
    if not system.moduli:
        modes = modal(system, speed)
        return modes.frequencies_hz, modes.damping_ratios
    modes = modal(replace(system, moduli=()), speed)  # the reference K's modes
    f, z, v = modes.frequencies_hz, modes.damping_ratios, modes.shapes
    energy = np.einsum("ik,ik->k", v.conj(), np.asarray(system.K @ v)).real
    scale = np.ones(f.size, dtype=complex)
    for t in system.moduli:
        share = np.einsum("ik,ik->k", v.conj(), np.asarray(t.K @ v)).real / energy
        scale = scale + share * (t.modulus.ratio(f) - 1.0)
    return (np.asarray(f * np.sqrt(np.maximum(scale.real, 0.0)), dtype=float),
            np.asarray(z + 0.5 * scale.imag / np.maximum(scale.real, 1e-300), dtype=float))


def broadband_output_psd(system: SecondOrderSystem, psd: BroadbandPSD, speed: float,
                         frequencies_hz: FloatArray) -> FloatArray:
    """``S_y(f) = sum_j |H_yj(f)|^2 S_j(f)`` at spin speed ``speed`` [rad/s]: (F, p)."""
    f = np.asarray(frequencies_hz, dtype=float)
    om = 2 * math.pi * f
    out = np.zeros((f.size, system.n_outputs))
    for comp, s in psd.at(f).items():
        unit = np.zeros((f.size, system.n_inputs), dtype=complex)
        unit[:, system.input_index(comp)] = 1.0  # column j of H
        H = harmonic_response(system, np.full(f.size, float(speed)), unit, frequencies=om)
        out += np.abs(H.outputs) ** 2 * s[:, None]
    return out


def rigid_output_psd(transfer: FloatArray, inputs: tuple[str, ...], psd: BroadbandPSD,
                     frequencies_hz: FloatArray) -> FloatArray:
    """``sum_j T_yj^2 S_j(f)`` of a constant transfer ``T`` (p, m) over ``inputs``: (F, p)."""
    T = np.asarray(transfer, dtype=float)
    out = np.zeros((np.size(frequencies_hz), T.shape[0]))
    for comp, s in psd.at(frequencies_hz).items():
        out += s[:, None] * T[:, inputs.index(comp)][None, :] ** 2
    return out


def broadband_spectra(system: SecondOrderSystem, psd: BroadbandPSD, speed: float, *,
                      transfer: FloatArray, n_frequencies: int,
                      hard_outputs: tuple[str, ...] | None = None) -> SpectrumComparison:
    """Output PSDs of a broadband load PSD at ``speed`` [rad/s], isolator and hard mount
    (``transfer``'s rows ``hard_outputs``, as :func:`speed_averaged_spectra`)."""
    names = _hard_names(system, transfer, hard_outputs)
    f = broadband_grid(system, psd, speed, n_frequencies)
    iso = broadband_output_psd(system, psd, speed, f)
    hard = rigid_output_psd(transfer, system.inputs, psd, f)
    return SpectrumComparison(
        source="broadband", name=psd.name, description=psd.description,
        isolator=_spectrum(f, iso, system.outputs),
        hard_mounted=_spectrum(f, hard, names), speed=float(speed))


def design_spectra(
    system: SecondOrderSystem, wheel: Wheel, disturbances: tuple[Disturbance, ...],
    settings: SpectrumSettings, *, com_height: float, campbell: CampbellResult | None = None,
) -> Spectra:
    """Every spectrum ``settings`` asks for: speed-averaged per disturbance, broadband.

    ``com_height`` [m] is the wheel CoM above O (the hard mount); the distribution
    defaults to uniform over ``wheel.speed_range`` and the broadband speed to the working
    speed of largest magnitude; the hard mount's spectra have the loads at O only.
    """
    dist = settings.distribution or SpeedDistribution.uniform(wheel.speed_range)
    hard = hard_mount_outputs(system)
    T = hard_mount_transfer(system, com_height, hard)
    entries = [speed_averaged_spectra(system, wheel, d, dist, transfer=T,
                                      n_frequencies=settings.n_frequencies, campbell=campbell,
                                      hard_outputs=hard)
               for d in disturbances]
    if settings.broadband is not None:
        speed = settings.broadband_speed
        if speed is None:
            speed = max(wheel.speed_range, key=abs)
        entries.append(broadband_spectra(system, settings.broadband, speed, transfer=T,
                                         n_frequencies=settings.n_frequencies,
                                         hard_outputs=hard))
    return Spectra(distribution=dist, com_height=float(com_height), entries=tuple(entries))
