"""Unit conversions at the edges. Everything inside wheeliso is SI (rad/s, Hz only in reports).

Examples
--------
>>> round(rpm(60.0), 6)
6.283185
>>> round(to_rpm(rpm(3600.0)), 9)
3600.0
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "rpm", "to_rpm", "hz", "to_hz", "g_cm", "g_cm2", "to_g_cm", "to_g_cm2", "deg", "to_deg",
]

_RPM = 2.0 * np.pi / 60.0


def rpm(value: ArrayLike) -> NDArray[np.float64] | float:
    """Spin speed in rev/min -> rad/s."""
    return np.asarray(value, dtype=float) * _RPM if np.ndim(value) else float(value) * _RPM


def to_rpm(value: ArrayLike) -> NDArray[np.float64] | float:
    """Spin speed in rad/s -> rev/min."""
    return np.asarray(value, dtype=float) / _RPM if np.ndim(value) else float(value) / _RPM


def hz(value: ArrayLike) -> NDArray[np.float64] | float:
    """Frequency in Hz -> rad/s."""
    return np.asarray(value, dtype=float) * 2 * np.pi if np.ndim(value) else float(value) * 2 * np.pi


def to_hz(value: ArrayLike) -> NDArray[np.float64] | float:
    """Angular frequency in rad/s -> Hz."""
    return np.asarray(value, dtype=float) / (2 * np.pi) if np.ndim(value) else float(value) / (2 * np.pi)


def g_cm(value: float) -> float:
    """Static imbalance in g cm -> kg m (1 g cm = 1e-5 kg m)."""
    return float(value) * 1e-5


def to_g_cm(value: float) -> float:
    """Static imbalance in kg m -> g cm."""
    return float(value) * 1e5


def g_cm2(value: float) -> float:
    """Dynamic imbalance in g cm^2 -> kg m^2 (1 g cm^2 = 1e-7 kg m^2)."""
    return float(value) * 1e-7


def to_g_cm2(value: float) -> float:
    """Dynamic imbalance in kg m^2 -> g cm^2."""
    return float(value) * 1e7


def deg(value: float) -> float:
    """Angle in degrees -> rad."""
    return float(np.deg2rad(value))


def to_deg(value: float) -> float:
    """Angle in rad -> degrees."""
    return float(np.rad2deg(value))
