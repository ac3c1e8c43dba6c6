"""The ``[spectrum]`` section and the broadband keys of ``[disturbance]`` (parse only).

A design asks for the spectra at O with a ``[spectrum]`` table (an empty one takes every
default) or by giving a broadband PSD::

    [spectrum]
    speed_distribution = "histogram"          # or "uniform" (default): the working range
    speed_bin_edges_rpm = [3600.0, 4500.0, 6000.0]
    speed_bin_weights = [3.0, 1.0]            # relative (hours, counts): normalised
    n_frequencies = 1000

    [disturbance]
    broadband_psd_csv = "wheel_psd.csv"       # relative to the design file's folder
    broadband_speed_rpm = 6000.0              # default: the working speed of largest |W|

or the PSD rows inline, ``[[disturbance.broadband_psd]]`` tables with the CSV's columns
(:data:`wheeliso.disturbance.broadband.BROADBAND_COLUMNS`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from wheeliso.analysis.spectrum_settings import SpectrumSettings, SpeedDistribution
from wheeliso.disturbance.broadband import BroadbandPSD, read_broadband_psd
from wheeliso.errors import InputError
from wheeliso.io.designfile.schema import check_table, read, value_of
from wheeliso.io.designfile.schema_run import DISTURBANCE, SPECTRUM
from wheeliso.io.designfile.values import (
    as_float,
    check_range,
    check_speed_rpm,
    kind_of,
    read_table,
    rows_or_csv,
)
from wheeliso.units import rpm, to_rpm
from wheeliso.wheel import Wheel

__all__ = ["parse_spectrum"]

_BROADBAND = tuple(k.name for k in DISTURBANCE.keys if k.name.startswith("broadband_"))


_MAX_BINS = value_of(SPECTRUM["speed_bin_edges_rpm"].size)
_MAX_WEIGHT = value_of(SPECTRUM["speed_bin_weights"].hi)


def _numbers(table: dict[str, Any], key: str, lo_len: int, hi_len: int) -> list[float]:
    name = f"spectrum.{key}"
    v = table.get(key)
    if not isinstance(v, list) or not lo_len <= len(v) <= hi_len:
        got = f"a list of {len(v)}" if isinstance(v, list) else kind_of(v)
        raise InputError(f"{name} must be a list of {lo_len} to {hi_len} numbers, got {got}")
    return [as_float(x, f"{name}[{i}]") for i, x in enumerate(v)]


def _histogram(s: dict[str, Any], wheel: Wheel) -> SpeedDistribution:
    for key in ("speed_bin_edges_rpm", "speed_bin_weights"):
        if key not in s:
            raise InputError(f"spectrum.speed_distribution = \"histogram\" needs "
                             f"spectrum.{key}")
    edges = _numbers(s, "speed_bin_edges_rpm", 2, _MAX_BINS + 1)
    r1, r2 = (float(to_rpm(v)) for v in wheel.speed_range)
    for i, (a, b) in enumerate(zip(edges, edges[1:], strict=False)):
        if b <= a:
            raise InputError(f"spectrum.speed_bin_edges_rpm must be strictly increasing, "
                             f"got {b:g} after {a:g} rpm (edge {i + 1})")
    if edges[0] < r1 - 1e-9 * abs(r1) or edges[-1] > r2 + 1e-9 * abs(r2):
        raise InputError(f"spectrum.speed_bin_edges_rpm = [{edges[0]:g} .. {edges[-1]:g}] rpm "
                         f"must lie within wheel.speed_range_rpm = [{r1:g}, {r2:g}] rpm")
    given = s["speed_bin_weights"]
    if not isinstance(given, list) or len(given) != len(edges) - 1:
        got = f"a list of {len(given)}" if isinstance(given, list) else kind_of(given)
        raise InputError(f"spectrum.speed_bin_weights must hold one weight per bin "
                         f"({len(edges) - 1} for {len(edges)} edges), got {got}")
    weights = [check_range(as_float(x, f"spectrum.speed_bin_weights[{i}]"),
                           f"spectrum.speed_bin_weights[{i}]", None, _MAX_WEIGHT,
                           lo_open=False, unit="", why="relative time; 1e15 s is 30 million "
                           "years")
               for i, x in enumerate(given)]
    if any(w < 0.0 for w in weights) or sum(weights) <= 0.0:
        raise InputError(f"spectrum.speed_bin_weights must be >= 0 and not all zero (relative "
                         f"time at each speed), got {weights}")
    return SpeedDistribution.histogram([rpm(e) for e in edges], weights)


def _broadband(d: dict[str, Any], folder: Path | None) -> BroadbandPSD | None:
    psd: BroadbandPSD | None = rows_or_csv(
        d, "disturbance", "broadband_psd", "broadband_psd_csv", folder, read_broadband_psd,
        what="broadband PSD", per="frequency")
    return psd


def _broadband_speed(d: dict[str, Any], wheel: Wheel, given: bool) -> float | None:
    if "broadband_speed_rpm" not in d:
        return None
    if not given:
        raise InputError("disturbance.broadband_speed_rpm needs a broadband PSD "
                         "(disturbance.broadband_psd_csv or [[disturbance.broadband_psd]])")
    r1, r2 = (float(to_rpm(v)) for v in wheel.speed_range)
    s = check_speed_rpm(read(d, DISTURBANCE, "broadband_speed_rpm"),
                        "disturbance.broadband_speed_rpm", wheel.kind)
    if not r1 - 1e-9 * abs(r1) <= s <= r2 + 1e-9 * abs(r2):
        raise InputError(f"disturbance.broadband_speed_rpm = {s:g} rpm must lie within "
                         f"wheel.speed_range_rpm = [{r1:g}, {r2:g}] rpm")
    return rpm(s)


def parse_spectrum(data: dict[str, Any], wheel: Wheel, folder: Path | None
                   ) -> SpectrumSettings | None:
    """The spectra ``data`` (the whole design file) asks for, or ``None``.

    ``[spectrum]`` (strict keys) and the ``broadband_*`` keys of ``[disturbance]``;
    ``folder`` is the design file's folder, against which ``broadband_psd_csv`` is read.
    """
    s = read_table(data, "spectrum", False)
    d = read_table(data, "disturbance", False)
    if "spectrum" not in data and not any(k in d for k in _BROADBAND):
        return None
    check_table(s, SPECTRUM)
    kind = read(s, SPECTRUM, "speed_distribution")
    if kind == "uniform":
        extra = sorted({"speed_bin_edges_rpm", "speed_bin_weights"} & set(s))
        if extra:
            raise InputError(f"spectrum.{extra[0]} needs spectrum.speed_distribution = "
                             "\"histogram\" (the default \"uniform\" is the working range)")
        dist = None  # SpectrumSettings' default: uniform over the working range
    else:
        dist = _histogram(s, wheel)
    n = read(s, SPECTRUM, "n_frequencies")
    psd = _broadband(d, folder)
    return SpectrumSettings(distribution=dist, n_frequencies=n, broadband=psd,
                            broadband_speed=_broadband_speed(d, wheel, psd is not None))
