"""Unit conversions at the edges. Everything inside wheeliso is SI (rad/s, kg m, kg m^2).

Each conversion takes a number or an array and returns the same kind.
:func:`spin_speeds` reads the speeds a public function takes in either unit: ``speeds=``
[rad/s] or ``speeds_rpm=`` [rpm], exactly one of the two.

Examples
--------
>>> round(rpm(60.0), 6)
6.283185
>>> round(to_rpm(rpm(3600.0)), 9)
3600.0
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from contextvars import ContextVar
from typing import Any, ParamSpec, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError

__all__ = [
    "rpm", "to_rpm", "hz", "to_hz", "g_cm", "g_cm2", "to_g_cm", "to_g_cm2", "deg", "to_deg",
    "spin_speeds", "SUSPECT_RAD_S",
]

log = logging.getLogger("wheeliso.units")

#: A spin speed given in rad/s above this (19,099 rpm, twice the fastest spacecraft
#: reaction wheels' ~10,000 rpm) is most likely a speed in rpm passed as rad/s: warned.
SUSPECT_RAD_S = 2000.0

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


def spin_speeds(si: Any, in_rpm: Any, *, where: str, name: str = "speeds",
                default: Any = None) -> Any:
    """The spin speeds [rad/s] a function was given as exactly one of ``name=`` [rad/s] and
    ``name_rpm=`` [rpm] (``where``: the function, for the messages).

    Neither: ``default`` when there is one, else an :class:`InputError`; both: an
    InputError. Speeds in rpm come back converted (a number stays a number, anything else
    becomes an array); speeds in rad/s come back as given, with a logged warning naming
    ``name_rpm=`` when one exceeds :data:`SUSPECT_RAD_S`.
    """
    rpm_name = f"{name}_rpm"
    if si is not None and in_rpm is not None:
        raise InputError(f"{where}: give {name}= [rad/s] or {rpm_name}= [rpm], not both")
    if si is None and in_rpm is None:
        if default is None:
            raise InputError(f"{where}: give {name}= [rad/s] or {rpm_name}= [rpm], got "
                             "neither")
        return default
    given, unit = (in_rpm, rpm_name) if in_rpm is not None else (si, name)
    try:
        values = np.asarray(given, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{where}: {unit} must be numbers, got "
                         f"{type(given).__name__}") from None
    if in_rpm is not None:
        return rpm(float(values)) if np.ndim(given) == 0 else rpm(values)
    top = float(np.max(np.abs(values))) if values.size else 0.0
    if top > SUSPECT_RAD_S and not _FROM_DESIGN.get():
        log.warning("%s: %s reach %.6g rad/s (%s rpm), far above a reaction wheel's "
                    "~10,000 rpm; %s= takes rad/s: for speeds in rpm pass %s= instead",
                    where, name, top, f"{to_rpm(top):,.0f}", name, rpm_name)
    return si


#: True inside a call whose speeds come from a design file's rpm keys (the pipeline, a
#: study's batch): those are in rad/s by construction, so a fast flywheel's design warns
#: nobody that its speeds look like rpm.
_FROM_DESIGN: ContextVar[bool] = ContextVar("wheeliso_speeds_from_design", default=False)

_P = ParamSpec("_P")
_R = TypeVar("_R")


def speeds_from_design(func: Callable[_P, _R]) -> Callable[_P, _R]:
    """Decorate an entry point whose spin speeds come from a design (its rpm keys,
    converted once): inside it :func:`spin_speeds` does not warn of rpm-sized rad/s."""

    @functools.wraps(func)
    def wrapper(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        token = _FROM_DESIGN.set(True)
        try:
            return func(*args, **kwargs)
        finally:
            _FROM_DESIGN.reset(token)

    return wrapper
