"""The reaction/momentum wheel assembly: mass properties, imbalance, speed range.

Only the flywheel spins: the gyroscopic matrix uses ``Omega * Ifz`` while the
transverse inertia of the assembly is ``Ifx + Ibx`` (Zhou & Li 2012, section 3.3.2).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_finite, check_positive

__all__ = ["RigidBody", "Wheel", "WheelKind"]

WheelKind = Literal["MWA", "RWA"]


@dataclass(frozen=True)
class RigidBody:
    """Mass and principal moments of inertia about the body's CoM (axis z = spin axis).

    Parameters
    ----------
    mass : float
        Mass [kg], > 0.
    inertia : tuple of float
        ``(Ix, Iy, Iz)`` [kg m^2], each > 0 and satisfying the triangle inequality
        ``Ii + Ij >= Ik`` that every physical rigid body obeys.
    name : str
        Used in error messages (``"flywheel"``, ``"base"``).
    """

    mass: float
    inertia: tuple[float, float, float]
    name: str = "body"

    def __post_init__(self) -> None:
        check_positive(f"{self.name} mass [kg]", self.mass)
        if len(self.inertia) != 3:
            raise InputError(
                f"{self.name} inertia must be 3 values (Ix, Iy, Iz) in kg m^2, "
                f"got {self.inertia!r}"
            )
        ix, iy, iz = (
            check_positive(f"{self.name} inertia {ax} [kg m^2]", v)
            for ax, v in zip(("Ix", "Iy", "Iz"), self.inertia, strict=True)
        )
        for a, b, c, label in ((ix, iy, iz, "Ix + Iy >= Iz"), (iy, iz, ix, "Iy + Iz >= Ix"),
                               (iz, ix, iy, "Iz + Ix >= Iy")):
            if a + b < c * (1.0 - 1e-12):
                raise InputError(
                    f"{self.name} inertia (Ix, Iy, Iz) = {self.inertia} violates the triangle "
                    f"inequality {label}: no rigid body has these principal moments"
                )
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "inertia", (ix, iy, iz))


@dataclass(frozen=True)
class Wheel:
    """A wheel assembly: a spinning flywheel on a non-spinning base, with imbalances.

    Both bodies are assumed to share one CoM on the spin axis (point P1, node 1).

    Parameters
    ----------
    flywheel, base : RigidBody
        Mass properties; only ``flywheel`` spins.
    static_imbalance : float
        ``Us = ms r`` [kg m] (1 g cm = 1e-5 kg m), >= 0.
    dynamic_imbalance : float
        ``Ud = md r d`` [kg m^2] (1 g cm^2 = 1e-7 kg m^2), >= 0.
    static_phase, dynamic_phase : float
        Phases ``phi_s``, ``phi_d`` of Eqs. (2) and (4) [rad].
    speed_range : tuple of float
        Working range ``(R1, R2)`` [rad/s], ``R1 < R2``. An RWA runs in both
        directions, so its range may include negative speeds.
    kind : {"MWA", "RWA"}
        Momentum wheel (one direction, high mean speed) or reaction wheel.
    """

    flywheel: RigidBody
    base: RigidBody
    static_imbalance: float = 0.0
    dynamic_imbalance: float = 0.0
    static_phase: float = 0.0
    dynamic_phase: float = 0.0
    speed_range: tuple[float, float] = (0.0, 1.0)
    kind: WheelKind = "MWA"

    def __post_init__(self) -> None:
        check_positive("static_imbalance [kg m]", self.static_imbalance, allow_zero=True)
        check_positive("dynamic_imbalance [kg m^2]", self.dynamic_imbalance, allow_zero=True)
        check_finite("static_phase [rad]", self.static_phase)
        check_finite("dynamic_phase [rad]", self.dynamic_phase)
        if self.kind not in ("MWA", "RWA"):
            raise InputError(f"wheel kind must be 'MWA' or 'RWA', got {self.kind!r}")
        if len(self.speed_range) != 2:
            raise InputError(f"speed_range must be (R1, R2), got {self.speed_range!r}")
        r1, r2 = (check_finite("speed_range", v) for v in self.speed_range)
        if not r1 < r2:
            raise InputError(
                f"speed_range must be increasing and non-empty (R1 < R2), got {self.speed_range}"
            )
        if self.kind == "MWA" and r1 < 0:
            raise InputError(
                f"an MWA runs in one direction: speed_range must be >= 0, got {self.speed_range}"
                " (use kind = 'RWA' for a wheel that reverses)"
            )
        object.__setattr__(self, "speed_range", (r1, r2))

    # -------------------------------------------------------------- derived properties
    @property
    def mass(self) -> float:
        """Total mass ``mf + mb`` [kg]."""
        return self.flywheel.mass + self.base.mass

    @property
    def inertia(self) -> NDArray[np.float64]:
        """Assembly inertia ``(Ifx + Ibx, Ify + Iby, Ifz + Ibz)`` about the CoM [kg m^2]."""
        return np.add(self.flywheel.inertia, self.base.inertia)

    @property
    def spin_inertia(self) -> float:
        """Polar inertia of the spinning flywheel ``Ifz`` [kg m^2] (enters G)."""
        return self.flywheel.inertia[2]

    @property
    def inertia_ratio(self) -> float:
        """``Ifz / (Ifx + Ibx)``: the slope of the forward tilt-whirl asymptote."""
        return self.spin_inertia / float(self.inertia[0])

    @property
    def max_abs_speed(self) -> float:
        """Largest spin speed magnitude in the working range [rad/s]."""
        return max(abs(self.speed_range[0]), abs(self.speed_range[1]))

    @property
    def abs_speed_range(self) -> tuple[float, float]:
        """Range of ``|Omega|`` covered by the working range [rad/s].

        For an RWA whose range contains zero this starts at 0.
        """
        r1, r2 = self.speed_range
        low = 0.0 if r1 <= 0.0 <= r2 else min(abs(r1), abs(r2))
        return low, self.max_abs_speed

    # -------------------------------------------------------------- builders
    def with_spin_inertia(self, ifz: float) -> Wheel:
        """A copy whose flywheel has polar inertia ``ifz`` [kg m^2] (other moments kept)."""
        ix, iy, _ = self.flywheel.inertia
        return replace(self, flywheel=replace(self.flywheel, inertia=(ix, iy, float(ifz))))

    def with_imbalance(
        self,
        *,
        static: float | None = None,
        dynamic: float | None = None,
    ) -> Wheel:
        """A copy with the static [kg m] and/or dynamic [kg m^2] imbalance replaced."""
        return replace(
            self,
            static_imbalance=self.static_imbalance if static is None else static,
            dynamic_imbalance=self.dynamic_imbalance if dynamic is None else dynamic,
        )
