"""The values of one ``[[study.parameters]]`` entry beyond its key and range (parse only):
the grid's ``n``, explicit ``values``, a tolerance and the distribution of a tolerance
study (:mod:`wheeliso.study.study_file` reads the entry with them)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile.values import as_float, kind_of
from wheeliso.study.seam import DISTRIBUTIONS

__all__ = ["distribution", "grid_n", "sigmas", "tolerance", "values"]


def grid_n(r: Mapping[str, Any], where: str) -> int | None:
    from wheeliso.io.designfile.bounds import MAX_STUDY_DESIGNS

    if "n" not in r:
        return None
    n = r["n"]
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= MAX_STUDY_DESIGNS:
        raise InputError(f"{where}: n must be a whole number in [2, {MAX_STUDY_DESIGNS}] "
                         f"(MAX_STUDY_DESIGNS), got {kind_of(n)}")
    return n


def values(r: Mapping[str, Any], where: str) -> tuple[float, ...] | None:
    if "values" not in r:
        return None
    v = r["values"]
    if not isinstance(v, list) or not v:
        raise InputError(f"{where}: values must be a non-empty list of numbers, got "
                         f"{kind_of(v)}")
    out = tuple(as_float(x, f"{where}: values[{j}]") for j, x in enumerate(v))
    if len(set(out)) != len(out):
        raise InputError(f"{where}: values must not repeat a value, got {v!r}")
    return out


def tolerance(num: Mapping[str, float], nominal: float, where: str) -> float | None:
    if "tolerance" in num and "tolerance_percent" in num:
        raise InputError(f"{where}: give tolerance or tolerance_percent, not both")
    tol = num.get("tolerance")
    if "tolerance_percent" in num:
        tol = abs(nominal) * num["tolerance_percent"] / 100.0
    if tol is not None and not tol > 0.0:
        raise InputError(f"{where}: the tolerance must be > 0, got {tol:g}")
    return tol


def distribution(r: Mapping[str, Any], where: str) -> str:
    d = r.get("distribution", "normal")
    if d not in DISTRIBUTIONS:
        raise InputError(f"{where}: distribution must be one of "
                         f"{', '.join(map(repr, DISTRIBUTIONS))}, got {kind_of(d)}")
    return str(d)


def sigmas(num: Mapping[str, float], where: str) -> float:
    s = num.get("sigmas", 3.0)
    if not 0.5 <= s <= 10.0:
        raise InputError(f"{where}: sigmas (standard deviations in the tolerance) must be "
                         f"in [0.5, 10], got {s:g}")
    return s
