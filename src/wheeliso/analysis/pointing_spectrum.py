"""LOS spectra: random (a PSD), deterministic (lines), and against wheel speed.

Two kinds of LOS motion, combined as the ECSS budgets combine them (docs/pointing.md):

- :class:`LosSpectrum`, a stationary random LOS: one-sided PSDs [rad^2/Hz]. Sources
  that are mutually **uncorrelated** (wheels at unrelated speeds, broadband noise) add
  their PSDs (:func:`add_spectra`); an index's variance is ``integral F S df``
  (:meth:`LosSpectrum.index_sigma`), its cumulative against frequency shows which modes
  and bands contribute (:meth:`LosSpectrum.cumulative_ms`, :meth:`LosSpectrum.band_ms`).
- :class:`LosLines`, deterministic sinusoids ``Re(A e^{i 2 pi f t})`` [rad] (the
  harmonics of wheels at given speeds). Lines are **superposed** (:func:`superpose`):
  phasors of one frequency add (coherently, phases as given, or in phase: the worst
  case when the relative phase of two wheels is unknown); an index's worst case over
  time is bounded by the sum over lines of ``|A| line_worst(f)``, exact for one line.
- :class:`LosSweep`: one random LOS spectrum per wheel speed: its speed average
  (the expected PSD over the life's speed distribution) and its worst speed.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.pointing_indices import PointingIndex
from wheeliso.as_data import AsData
from wheeliso.errors import InputError

__all__ = ["MAX_LINES", "MAX_SPECTRUM_POINTS", "LosLines", "LosSpectrum", "LosSweep",
           "add_spectra", "mode_band_edges", "superpose", "wheel_lines"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
#: Most frequencies of one LOS spectrum.
MAX_SPECTRUM_POINTS = 1_000_000
#: Most lines of one deterministic LOS motion.
MAX_LINES = 100_000
#: Lines closer than this (relative) are one frequency when superposed.
SAME_FREQUENCY_RTOL = 1e-9
_URAD = 1e6


def _psd_columns(f: FloatArray, psd: FloatArray, names: tuple[str, ...]) -> dict[str, Any]:
    from scipy.integrate import cumulative_trapezoid

    cum = np.sqrt(cumulative_trapezoid(psd, f, axis=0, initial=0.0)) * _URAD
    out: dict[str, Any] = {"frequency_Hz": f}
    for j, n in enumerate(names):
        out[f"{n}_psd_urad2_per_Hz"] = psd[:, j] * _URAD**2
        out[f"{n}_cumulative_rms_urad"] = cum[:, j]
    return out


@dataclass(frozen=True, eq=False, repr=False)
class LosSpectrum(AsData):
    """One-sided PSDs of lines of sight, SI: ``psd`` (F, n_los) [rad^2/Hz] at the
    increasing ``frequencies_hz`` (F,) [Hz]. Build with :meth:`of` (checks)."""

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "frequencies_hz": ("frequency",), "psd": ("frequency", "los")}
    _units: ClassVar[Mapping[str, str]] = {"frequencies_hz": "Hz", "psd": "rad^2/Hz"}
    _coords: ClassVar[Mapping[str, str]] = {"frequency": "frequencies_hz", "los": "los_names"}

    frequencies_hz: FloatArray
    psd: FloatArray
    los_names: tuple[str, ...]

    @classmethod
    def of(cls, frequencies_hz: ArrayLike, psd: ArrayLike, los_names: Sequence[str]
           ) -> LosSpectrum:
        """Checked: F >= 2 finite increasing frequencies >= 0, PSDs finite and >= 0 (a
        rounding negative of ``1e-12`` of the largest is set to 0), one column per name."""
        f = np.array(frequencies_hz, dtype=float)
        s = np.array(psd, dtype=float)
        names = tuple(los_names)
        if f.ndim != 1 or not 2 <= f.size <= MAX_SPECTRUM_POINTS or not np.all(np.isfinite(f)) \
                or f[0] < 0 or np.any(np.diff(f) <= 0):
            raise InputError(f"LOS spectrum: frequencies_hz must be 2 to {MAX_SPECTRUM_POINTS} "
                             "finite, increasing values >= 0 [Hz]")
        if s.shape != (f.size, len(names)) or not np.all(np.isfinite(s)):
            raise InputError(f"LOS spectrum: psd must be finite, shape ({f.size}, "
                             f"{len(names)}), got {s.shape}")
        floor = -1e-12 * max(float(np.max(np.abs(s))), 0.0)
        if np.any(s < floor):
            raise InputError("LOS spectrum: a PSD must be >= 0 [rad^2/Hz]")
        return cls(f, np.maximum(s, 0.0), names)

    def _table(self) -> dict[str, Any]:
        return _psd_columns(self.frequencies_hz, self.psd, self.los_names)

    def index(self, name: str) -> int:
        """Column of LOS ``name``."""
        if name not in self.los_names:
            raise InputError(f"unknown line of sight {name!r}; available: "
                             f"{', '.join(self.los_names)}")
        return self.los_names.index(name)

    def cumulative_ms(self, index: PointingIndex | None = None) -> FloatArray:
        """``integral_0^f F S df`` (F, n_los) [rad^2] (``F = 1``: the plain mean square;
        trapezoids on the grid)."""
        from scipy.integrate import cumulative_trapezoid

        g = self.psd if index is None else self.psd * index.weight(self.frequencies_hz)[:, None]
        return np.asarray(cumulative_trapezoid(g, self.frequencies_hz, axis=0, initial=0.0))

    def cumulative_rms(self, index: PointingIndex | None = None) -> FloatArray:
        """``sqrt`` of :meth:`cumulative_ms` (F, n_los) [rad]."""
        return np.sqrt(self.cumulative_ms(index))

    def index_sigma(self, index: PointingIndex | None = None) -> FloatArray:
        """The standard deviation of ``index`` per LOS (n_los,) [rad]: the last row of
        :meth:`cumulative_rms` (the APE's, i.e. the RMS, without an index)."""
        return np.asarray(self.cumulative_rms(index)[-1])

    def band_ms(self, edges_hz: ArrayLike, index: PointingIndex | None = None) -> FloatArray:
        """Mean square of ``index`` in each band ``[edges[k], edges[k+1]]`` (n_bands,
        n_los) [rad^2]; the integrand ``F S`` linear between grid points, so the bands
        add up to the whole where they cover the grid."""
        e = np.asarray(edges_hz, dtype=float)
        if e.ndim != 1 or e.size < 2 or not np.all(np.isfinite(e)) or np.any(np.diff(e) <= 0):
            raise InputError("band edges must be >= 2 finite, increasing frequencies [Hz]")
        from scipy.integrate import cumulative_trapezoid

        f = self.frequencies_hz
        g = self.psd if index is None else self.psd * index.weight(f)[:, None]
        c = cumulative_trapezoid(g, f, axis=0, initial=0.0)
        x = np.clip(e, f[0], f[-1])
        i = np.clip(np.searchsorted(f, x, side="right") - 1, 0, f.size - 2)
        h, d = (f[i + 1] - f[i])[:, None], (x - f[i])[:, None]
        at = c[i] + g[i] * d + (g[i + 1] - g[i]) * d * d / (2 * h)
        return np.asarray(np.diff(at, axis=0))


def mode_band_edges(mode_frequencies_hz: ArrayLike, f_max_hz: float) -> FloatArray:
    """Band edges ``0, sqrt(f1 f2), ..., f_max`` that give each mode (natural
    frequencies > 0 [Hz], any order) the band around it, split at the geometric means of
    neighbours: :meth:`LosSpectrum.band_ms` of them is each mode's contribution (that of
    the modes' flanks and of the lines in their bands included)."""
    fn = np.unique(np.asarray(mode_frequencies_hz, dtype=float).reshape(-1))
    if fn.size < 1 or not np.all(np.isfinite(fn)) or fn[0] <= 0 or not f_max_hz > fn[-1]:
        raise InputError("mode_band_edges: natural frequencies must be finite, > 0 [Hz] and "
                         f"below f_max_hz = {f_max_hz!r}")
    return np.concatenate([[0.0], np.sqrt(fn[1:] * fn[:-1]), [float(f_max_hz)]])


@dataclass(frozen=True, eq=False, repr=False)
class LosLines(AsData):
    """Deterministic LOS sinusoids ``Re(amplitudes[k, j] e^{i 2 pi f_k t})`` [rad]:
    ``frequencies_hz`` (L,) >= 0, ``amplitudes`` (L, n_los) complex phasors."""

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "frequencies_hz": ("line",), "amplitudes": ("line", "los")}
    _units: ClassVar[Mapping[str, str]] = {"frequencies_hz": "Hz", "amplitudes": "rad"}
    _coords: ClassVar[Mapping[str, str]] = {"los": "los_names"}

    frequencies_hz: FloatArray
    amplitudes: ComplexArray
    los_names: tuple[str, ...]

    @classmethod
    def of(cls, frequencies_hz: ArrayLike, amplitudes: ArrayLike, los_names: Sequence[str]
           ) -> LosLines:
        """Checked: finite frequencies >= 0 [Hz], finite phasors [rad], one column per name."""
        f = np.array(frequencies_hz, dtype=float).reshape(-1)
        a = np.array(amplitudes, dtype=complex)
        names = tuple(los_names)
        if f.size > MAX_LINES or not np.all(np.isfinite(f)) or np.any(f < 0):
            raise InputError(f"LOS lines: at most {MAX_LINES} finite frequencies >= 0 [Hz]")
        if a.shape != (f.size, len(names)) or not np.all(np.isfinite(a)):
            raise InputError(f"LOS lines: amplitudes must be finite, shape ({f.size}, "
                             f"{len(names)}), got {a.shape}")
        return cls(f, a, names)

    def _table(self) -> dict[str, Any]:
        out: dict[str, Any] = {"frequency_Hz": self.frequencies_hz}
        for j, n in enumerate(self.los_names):
            out[f"{n}_amplitude_urad"] = np.abs(self.amplitudes[:, j]) * _URAD
        return out

    @property
    def mean_square(self) -> FloatArray:
        """Time-averaged ``los^2`` (n_los,) [rad^2]: ``sum |A|^2 / 2`` over lines of
        distinct frequencies (superpose lines of one frequency first: :func:`superpose`)."""
        return np.asarray(np.sum(np.abs(self.amplitudes) ** 2, axis=0) / 2.0)

    def cumulative_ms(self) -> FloatArray:
        """The mean square of the lines up to each line's frequency (L, n_los) [rad^2]:
        row ``k`` is ``sum |A_m|^2 / 2`` over the lines ``m`` with ``f_m <= f_k``, in
        any order of the lines (the steps of a cumulative RMS against frequency; its
        largest row is :attr:`mean_square`)."""
        order = np.argsort(self.frequencies_hz, kind="stable")
        f = self.frequencies_hz[order]
        running = np.cumsum(np.abs(self.amplitudes[order]) ** 2 / 2.0, axis=0)
        last = np.searchsorted(f, self.frequencies_hz, side="right") - 1
        return np.asarray(running[last]).reshape(self.amplitudes.shape)

    def cumulative_rms(self) -> FloatArray:
        """``sqrt`` of :meth:`cumulative_ms` (L, n_los) [rad]."""
        return np.sqrt(self.cumulative_ms())

    def index_rms(self, index: PointingIndex) -> FloatArray:
        """The index's RMS over time (n_los,) [rad]: ``sqrt(sum |A|^2 F(f) / 2)``."""
        w = index.weight(self.frequencies_hz)[:, None]
        return np.asarray(np.sqrt(np.sum(np.abs(self.amplitudes) ** 2 * w, axis=0) / 2.0))

    def index_worst(self, index: PointingIndex) -> FloatArray:
        """The largest ``|index|`` over time (n_los,) [rad], bounded by
        ``sum |A| line_worst(f)`` (exact for one line; for several, reached as closely as
        the lines' phases come into line)."""
        w = index.line_worst(self.frequencies_hz)[:, None]
        return np.asarray(np.sum(np.abs(self.amplitudes) * w, axis=0))


def wheel_lines(speed_rad_s: float, orders: ArrayLike, amplitudes: ArrayLike,
                los_names: Sequence[str]) -> LosLines:
    """The lines of one wheel at ``speed_rad_s`` [rad/s]: harmonic ``orders[k]`` at
    ``|h| |W| / 2 pi`` Hz with the LOS phasors ``amplitudes[k]`` [rad]."""
    h = np.abs(np.asarray(orders, dtype=float).reshape(-1))
    return LosLines.of(h * abs(float(speed_rad_s)) / (2 * np.pi), amplitudes, los_names)


def superpose(lines: Sequence[LosLines], *, coherent: bool = True) -> LosLines:
    """Deterministic sources superposed: lines at one frequency (to
    :data:`SAME_FREQUENCY_RTOL`) become one, their phasors summed (``coherent``) or
    their magnitudes summed in phase (``coherent=False``: unknown relative phases, the
    worst case)."""
    if not lines:
        raise InputError("superpose: no lines given")
    names = lines[0].los_names
    if any(x.los_names != names for x in lines):
        raise InputError("superpose: every source must have the same lines of sight")
    f = np.concatenate([x.frequencies_hz for x in lines])
    a = np.concatenate([x.amplitudes for x in lines]).reshape(-1, len(names))
    if not coherent:
        a = np.abs(a).astype(complex)
    order = np.argsort(f, kind="stable")
    f, a = f[order], a[order]
    new = np.ones(f.size, dtype=bool)
    new[1:] = np.diff(f) > SAME_FREQUENCY_RTOL * np.maximum(f[1:], 1e-300)
    group = np.cumsum(new) - 1
    out = np.zeros((int(new.sum()), len(names)), dtype=complex)
    np.add.at(out, group, a)
    return LosLines.of(f[new], out, names)


def add_spectra(spectra: Sequence[LosSpectrum]) -> LosSpectrum:
    """Uncorrelated random sources: their PSDs add (one frequency grid and the same
    lines of sight required: interpolating a PSD would move its resonances' area)."""
    if not spectra:
        raise InputError("add_spectra: no spectra given")
    first = spectra[0]
    for s in spectra[1:]:
        if s.los_names != first.los_names or s.frequencies_hz.shape != \
                first.frequencies_hz.shape or not np.array_equal(s.frequencies_hz,
                                                                 first.frequencies_hz):
            raise InputError("add_spectra: every spectrum must have the same frequencies "
                             "and lines of sight")
    return LosSpectrum.of(first.frequencies_hz, sum(s.psd for s in spectra), first.los_names)


@dataclass(frozen=True, eq=False, repr=False)
class LosSweep(AsData):
    """One random LOS spectrum per wheel speed: ``psd`` (S, F, n_los) [rad^2/Hz] at
    ``speeds`` (S,) [rad/s], on one frequency grid."""

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "speeds": ("speed",), "frequencies_hz": ("frequency",),
        "psd": ("speed", "frequency", "los")}
    _units: ClassVar[Mapping[str, str]] = {"speeds": "rad/s", "frequencies_hz": "Hz",
                                           "psd": "rad^2/Hz"}
    _coords: ClassVar[Mapping[str, str]] = {"speed": "speeds", "frequency": "frequencies_hz",
                                            "los": "los_names"}

    speeds: FloatArray
    frequencies_hz: FloatArray
    psd: FloatArray
    los_names: tuple[str, ...]

    @classmethod
    def of(cls, speeds: ArrayLike, spectra: Sequence[LosSpectrum]) -> LosSweep:
        """From one :class:`LosSpectrum` per speed (finite, increasing [rad/s])."""
        w = np.array(speeds, dtype=float).reshape(-1)
        if w.size != len(spectra) or w.size < 1 or not np.all(np.isfinite(w)) \
                or np.any(np.diff(w) <= 0):
            raise InputError("LOS sweep: speeds must be finite, increasing [rad/s], one per "
                             "spectrum")
        total = add_spectra(list(spectra))  # checks one grid and one set of names
        return cls(w, total.frequencies_hz, np.stack([s.psd for s in spectra]),
                   total.los_names)

    def at(self, k: int) -> LosSpectrum:
        """The spectrum at ``speeds[k]``."""
        return LosSpectrum(self.frequencies_hz, self.psd[k], self.los_names)

    def average(self, weights: ArrayLike | None = None) -> LosSpectrum:
        """The speed-averaged PSD ``sum_k w_k S_k / sum_k w_k``: ``weights`` (S,) >= 0
        the probabilities of the speeds (default: a uniform density over the swept range,
        trapezoid weights). The mean square of the average is the average mean square."""
        n = self.speeds.size
        if weights is None:  # trapezoid weights of a uniform density
            w = np.ones(n)
            if n > 1:
                d = np.diff(self.speeds) / 2
                w = np.concatenate([d, [0.0]]) + np.concatenate([[0.0], d])
        else:
            w = np.asarray(weights, dtype=float).reshape(-1)
        if w.size != n or not np.all(np.isfinite(w)) or np.any(w < 0) or not w.sum() > 0:
            raise InputError(f"LOS sweep: weights must be {n} finite values >= 0, not all 0")
        return LosSpectrum.of(self.frequencies_hz, np.tensordot(w / w.sum(), self.psd, 1),
                              self.los_names)

    def index_sigma(self, index: PointingIndex | None = None) -> FloatArray:
        """The index's standard deviation at each speed (S, n_los) [rad]."""
        return np.stack([self.at(k).index_sigma(index) for k in range(self.speeds.size)])

    def worst(self, index: PointingIndex | None = None) -> tuple[FloatArray, FloatArray]:
        """Per LOS, the largest standard deviation of ``index`` over the speeds [rad] and
        the speed where it is [rad/s] (on the swept grid)."""
        sig = self.index_sigma(index)
        k = np.argmax(sig, axis=0)
        return sig[k, np.arange(sig.shape[1])], self.speeds[k]
