"""Exceptions raised by wheeliso for invalid user input."""

from __future__ import annotations

__all__ = ["InputError", "MAX_QUOTED", "check_positive", "check_finite", "excerpt", "quoted"]

#: Most characters of a user's value, key or file text an error message quotes. Enough to
#: recognise a key or a cell, too few to carry a file's content into a log.
MAX_QUOTED = 40


class InputError(ValueError):
    """Invalid input: the message names the parameter, its value and what is allowed.

    The CLI turns this exception into a one-line message and a non-zero exit code.
    """


def check_positive(name: str, value: float, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float if it is finite and > 0 (>= 0 if ``allow_zero``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {quoted(value)}") from None
    bad = not (v >= 0.0 if allow_zero else v > 0.0) or v != v or v in (float("inf"),)
    if bad:
        allowed = ">= 0" if allow_zero else "> 0"
        raise InputError(f"{name} must be finite and {allowed}, got {quoted(value)}")
    return v


def check_finite(name: str, value: float) -> float:
    """Return ``value`` as float if it is a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {quoted(value)}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(f"{name} must be finite, got {quoted(value)}")
    return v


def _cut(text: str, limit: int, quote: str) -> tuple[str, str]:
    """At most ``limit`` characters of ``text`` escaped (see :func:`excerpt`) and the
    note that says it was cut (or ``""``)."""
    out: list[str] = []
    used = 0
    for ch in text:
        if ch == "\\" or ch == quote:
            piece = "\\" + ch
        elif ch.isprintable():
            piece = ch
        else:
            piece = ch.encode("unicode_escape").decode("ascii")
        if used + len(piece) > limit:
            return "".join(out), f"... ({len(text)} characters)"
        out.append(piece)
        used += len(piece)
    return "".join(out), ""


def excerpt(text: str, limit: int = MAX_QUOTED) -> str:
    """At most ``limit`` printable characters of ``text``: every character that is not
    printable (a newline, NUL, a bidirectional override, a zero-width space) escaped as
    Python writes it (``\\n``, ``\\x00``, ``\\u202e``), and ``...`` with the full
    length when cut."""
    return "".join(_cut(text, limit, ""))


def quoted(value: object, limit: int = MAX_QUOTED) -> str:
    """``value`` as an error message quotes it: a string in single quotes, any other
    value as its ``repr``, cut to ``limit`` characters by :func:`excerpt`. Every message
    that quotes a user's value or key goes through this."""
    if isinstance(value, str):
        body, more = _cut(value, limit, "'")
        return f"'{body}'{more}"
    try:
        text = repr(value)
    except ValueError:  # an int past Python's 4300-digit str() limit
        return "an integer of more than 4300 digits"
    return excerpt(text, limit)
