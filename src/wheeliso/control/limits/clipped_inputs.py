"""The disturbances of a clipped run-up as a function of time, cheap at one instant.

:class:`RunUpInputs` tabulates every harmonic's phasor over the speeds of a
:class:`~wheeliso.disturbance.SpeedProfile` once, so that the integrator of
:mod:`wheeliso.control.limits.clipped` gets ``W(t)``, ``W'(t)`` and ``u(t)`` at any time with a
few scalar operations (``u = Re(sum_h F_h(W) e^{i h theta(t)})`` plus the ``W'`` term of an
:class:`~wheeliso.disturbance.AcceleratingDisturbance`, as in
:mod:`wheeliso.analysis.run_up`).
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.disturbance import AcceleratingDisturbance, Disturbance, SpeedProfile
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

FloatArray = NDArray[np.float64]

__all__ = ["RunUpInputs", "PHASOR_GRID"]

#: Speeds of the grid on which the harmonics' phasors are tabulated (linear interpolation:
#: for the imbalance, ``~W^2``, the relative error is below ``(dW / W)^2 / 8 < 1e-8``).
PHASOR_GRID = 4097


@dataclass(frozen=True, eq=False)
class RunUpInputs:
    """``u(t)``: every harmonic on ``h theta(t)`` at ``W(t)``, plus its ``W'`` term, with
    the phasors tabulated over the profile's speeds (cheap to evaluate at one time)."""

    profile: SpeedProfile
    grid: FloatArray
    orders: FloatArray
    table: NDArray[np.complex128]  # (orders, grid, m): F(W)
    table_a: NDArray[np.complex128]  # (orders, grid, m): Fa(W) per unit W'
    theta0: tuple[float, ...]  # theta at the start of each segment of the profile

    def __post_init__(self) -> None:  # plain floats for the scalar path of one()
        object.__setattr__(self, "_g", (float(self.grid[0]), float(self.grid[1] - self.grid[0]),
                                        self.grid.size - 1.0))
        object.__setattr__(self, "_tv", (tuple(float(v) for v in self.profile.times),
                                         tuple(float(v) for v in self.profile.speeds)))
        # F and Fa of one grid speed side by side, (grid, 2, orders, m): one interpolation
        # gives both (element by element the same products and sums as on each table)
        object.__setattr__(self, "_both", np.ascontiguousarray(
            np.stack([self.table, self.table_a]).transpose(2, 0, 1, 3)))
        object.__setattr__(self, "_io", 1j * self.orders)

    @classmethod
    def build(cls, system: SecondOrderSystem, wheel: Wheel,
              disturbances: Sequence[Disturbance], profile: SpeedProfile) -> RunUpInputs:
        lo, hi = profile.speed_range
        grid = np.linspace(lo, hi if hi > lo else lo + 1.0, PHASOR_GRID)
        rows: dict[float, list[NDArray[np.complex128]]] = {}

        def add(order: float, phasors: Any, k: int) -> None:
            F = rows.setdefault(order, [np.zeros((grid.size, system.n_inputs), complex),
                                        np.zeros((grid.size, system.n_inputs), complex)])
            for name, p in phasors.items():
                F[k][:, system.input_index(name)] += p

        for d in disturbances:
            for h in d.harmonics(wheel, grid):
                add(h.order, h.phasors, 0)
            if isinstance(d, AcceleratingDisturbance):
                for h in d.acceleration_harmonics(wheel, grid):
                    add(h.order, h.phasors, 1)
        orders = np.array(sorted(rows), dtype=float)
        theta0 = tuple(float(v) for v in profile.angle(np.asarray(profile.times[:-1])))
        return cls(profile, grid, orders, np.array([rows[o][0] for o in orders]),
                   np.array([rows[o][1] for o in orders]), theta0)

    def one(self, tk: float) -> tuple[float, float, FloatArray]:
        """``W``, ``W'`` and ``u`` at one time (scalar arithmetic: the integrator's path)."""
        times, speeds = self._tv  # type: ignore[attr-defined]
        g0, dg, top = self._g  # type: ignore[attr-defined]
        j = min(max(bisect.bisect_right(times, tk) - 1, 0), len(times) - 2)
        a = (speeds[j + 1] - speeds[j]) / (times[j + 1] - times[j])
        s = tk - times[j]
        W = speeds[j] + a * s
        th = self.theta0[j] + speeds[j] * s + 0.5 * a * s * s
        k = min(max((W - g0) / dg, 0.0), top)
        i = min(int(k), int(top) - 1)
        f = k - i
        both = self._both  # type: ignore[attr-defined]
        Q = both[i] * (1 - f) + both[i + 1] * f
        P = Q[0] if a == 0.0 else Q[0] + a * Q[1]
        e = np.exp(self._io * th)  # type: ignore[attr-defined]
        return W, a, np.asarray((e @ P).real, dtype=float)

    def at(self, t: FloatArray) -> FloatArray:
        """Samples (len(t), m)."""
        W, a, th = self.profile.speed(t), self.profile.acceleration(t), self.profile.angle(t)
        k = np.clip((W - self.grid[0]) / (self.grid[1] - self.grid[0]), 0, self.grid.size - 1)
        i = np.minimum(k.astype(int), self.grid.size - 2)
        f = (k - i)[None, :, None]
        P = self.table[:, i] * (1 - f) + self.table[:, i + 1] * f
        Pa = self.table_a[:, i] * (1 - f) + self.table_a[:, i + 1] * f
        e = np.exp(1j * self.orders[:, None] * th[None, :])[:, :, None]
        return np.asarray(((P + a[None, :, None] * Pa) * e).real.sum(axis=0), dtype=float)
