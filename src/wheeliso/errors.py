"""Exceptions raised by wheeliso for invalid user input."""

from __future__ import annotations

__all__ = ["InputError", "check_positive", "check_finite"]


class InputError(ValueError):
    """Invalid input: the message names the parameter, its value and what is allowed.

    The CLI turns this exception into a one-line message and a non-zero exit code.
    """


def check_positive(name: str, value: float, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float if it is finite and > 0 (>= 0 if ``allow_zero``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    bad = not (v >= 0.0 if allow_zero else v > 0.0) or v != v or v in (float("inf"),)
    if bad:
        allowed = ">= 0" if allow_zero else "> 0"
        raise InputError(f"{name} must be finite and {allowed}, got {value!r}")
    return v


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as float if it is a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(f"{name} must be finite, got {value!r}")
    return v
