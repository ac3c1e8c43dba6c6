"""Unit conversions at the edges. Everything inside wheeliso is SI (rad/s, kg m, kg m^2).

Each function takes a number or an array and returns the same kind.

Examples
--------
>>> round(rpm(60.0), 6)
6.283185
>>> round(to_rpm(rpm(3600.0)), 9)
3600.0
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "rpm", "to_rpm", "hz", "to_hz", "g_cm", "g_cm2", "to_g_cm", "to_g_cm2", "deg", "to_deg",
]

T = TypeVar("T", float, NDArray[np.float64])

_RPM = 2.0 * np.pi / 60.0


def _scale(value: Any, factor: float) -> Any:
    out = np.multiply(np.asarray(value, dtype=float), factor)
    return float(out) if out.ndim == 0 else out


def rpm(value: T) -> T:
    """Spin speed in rev/min -> rad/s."""
    return cast(T, _scale(value, _RPM))


def to_rpm(value: T) -> T:
    """Spin speed in rad/s -> rev/min."""
    return cast(T, _scale(value, 1.0 / _RPM))


def hz(value: T) -> T:
    """Frequency in Hz -> rad/s."""
    return cast(T, _scale(value, 2.0 * np.pi))


def to_hz(value: T) -> T:
    """Angular frequency in rad/s -> Hz."""
    return cast(T, _scale(value, 1.0 / (2.0 * np.pi)))


def g_cm(value: T) -> T:
    """Static imbalance in g cm -> kg m (1 g cm = 1e-5 kg m)."""
    return cast(T, _scale(value, 1e-5))


def to_g_cm(value: T) -> T:
    """Static imbalance in kg m -> g cm."""
    return cast(T, _scale(value, 1e5))


def g_cm2(value: T) -> T:
    """Dynamic imbalance in g cm^2 -> kg m^2 (1 g cm^2 = 1e-7 kg m^2)."""
    return cast(T, _scale(value, 1e-7))


def to_g_cm2(value: T) -> T:
    """Dynamic imbalance in kg m^2 -> g cm^2."""
    return cast(T, _scale(value, 1e7))


def deg(value: T) -> T:
    """Angle in degrees -> rad."""
    return cast(T, _scale(value, np.pi / 180.0))


def to_deg(value: T) -> T:
    """Angle in rad -> degrees."""
    return cast(T, _scale(value, 180.0 / np.pi))
