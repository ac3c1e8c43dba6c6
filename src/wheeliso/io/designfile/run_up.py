"""The ``[run_up]`` section of a design file: a run-up or run-down transient.

A linear ramp::

    [run_up]
    from_rpm = 0.0
    to_rpm = 6000.0
    duration_s = 60.0

or a piecewise-linear profile, from a CSV file of ``time_s, speed_rpm`` (relative to the
design file's folder, like ``disturbance.harmonics_csv``) or inline::

    [run_up]
    profile_csv = "spin_up.csv"
    # or: profile_time_s = [0.0, 30.0, 60.0] and profile_speed_rpm = [0.0, 3000.0, 3000.0]

Optional: ``samples_per_period`` (samples = steps per period of the highest excitation
frequency, default 32) and ``initial_state`` (``"steady"``: the wheel ran at the first
speed before; ``"rest"``). The run is checked here, before anything is solved: at most
``MAX_RUN_UP_SAMPLES`` samples (:mod:`wheeliso.analysis.run_up`), at least one period of
the lowest harmonic.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from wheeliso.analysis.run_up import RunUpSettings, run_up_disturbances, run_up_samples
from wheeliso.disturbance import Disturbance, SpeedProfile, read_speed_profile
from wheeliso.disturbance.speed_profile import MAX_PROFILE_ROWS
from wheeliso.errors import InputError
from wheeliso.io.designfile.schema import check_table, read
from wheeliso.io.designfile.schema_run import RUN_UP
from wheeliso.io.designfile.values import (
    as_float,
    check_speed_rpm,
    design_relative_file,
    kind_of,
)
from wheeliso.units import rpm
from wheeliso.wheel import Wheel

__all__ = ["parse_run_up"]

_RAMP = ("from_rpm", "to_rpm", "duration_s")  # the three forms' keys (rows of RUN_UP)
_INLINE = ("profile_time_s", "profile_speed_rpm")


def _forms(table: dict[str, Any]) -> str:
    """Which of the three forms the table gives (one, complete)."""
    given = [name for name, keys in (("ramp", _RAMP), ("inline", _INLINE),
                                     ("csv", ("profile_csv",))) if set(keys) & set(table)]
    if len(given) != 1:
        raise InputError("[run_up] needs exactly one of: from_rpm, to_rpm and duration_s "
                         "(a linear ramp); profile_csv (a CSV file); profile_time_s and "
                         f"profile_speed_rpm (inline); got keys {', '.join(sorted(table))}")
    keys = {"ramp": _RAMP, "inline": _INLINE, "csv": ("profile_csv",)}[given[0]]
    missing = [k for k in keys if k not in table]
    if missing:
        raise InputError(f"[run_up] gives {', '.join(k for k in keys if k in table)} but not "
                         f"{', '.join(missing)}")
    return given[0]


def _ramp(table: dict[str, Any], kind: str) -> SpeedProfile:
    w0, w1 = (check_speed_rpm(read(table, RUN_UP, k), f"run_up.{k}", kind)
              for k in ("from_rpm", "to_rpm"))
    duration = read(table, RUN_UP, "duration_s")
    return SpeedProfile.ramp(rpm(w0), rpm(w1), duration)


def _inline(table: dict[str, Any], kind: str) -> SpeedProfile:
    lists = []
    for key in _INLINE:
        v = table[key]
        if not isinstance(v, list) or not 2 <= len(v) <= MAX_PROFILE_ROWS:
            got = f"a list of {len(v)}" if isinstance(v, list) else kind_of(v)
            raise InputError(f"run_up.{key} must be a list of 2 to {MAX_PROFILE_ROWS} numbers "
                             f"(MAX_PROFILE_ROWS), got {got}")
        lists.append([as_float(x, f"run_up.{key}[{i}]") for i, x in enumerate(v)])
    times, speeds = lists
    if len(times) != len(speeds):
        raise InputError(f"run_up.profile_time_s has {len(times)} values and "
                         f"run_up.profile_speed_rpm {len(speeds)}; give one speed per time")
    for i, r in enumerate(speeds):
        check_speed_rpm(r, f"run_up.profile_speed_rpm[{i}]", kind)
    try:
        return SpeedProfile(times=tuple(times), speeds=tuple(rpm(r) for r in speeds))
    except InputError as exc:
        raise InputError(f"run_up.profile_time_s: {exc}") from None


def _csv(table: dict[str, Any], folder: Path | None, kind: str) -> SpeedProfile:
    path = design_relative_file(table["profile_csv"], "run_up.profile_csv", folder)
    try:
        profile, speeds_rpm = read_speed_profile(path)
        for row, r in enumerate(speeds_rpm, start=1):
            check_speed_rpm(r, f"speed profile {path.name}: row {row}, speed_rpm", kind)
    except InputError as exc:
        raise InputError(f"run_up.profile_csv: {exc}") from None
    return profile


def parse_run_up(table: dict[str, Any], folder: Path | None, wheel: Wheel,
                 disturbances: tuple[Disturbance, ...]) -> RunUpSettings:
    """The run-up of the design file's ``[run_up]`` table ``table``.

    ``disturbances`` are the design's (the run uses
    :func:`~wheeliso.analysis.run_up.run_up_disturbances` of them); with ``wheel`` they
    give the highest excitation frequency, hence the number of samples, checked here.
    """
    check_table(table, RUN_UP)
    form = _forms(table)
    if form == "ramp":
        profile = _ramp(table, wheel.kind)
    elif form == "inline":
        profile = _inline(table, wheel.kind)
    else:
        profile = _csv(table, folder, wheel.kind)
    spp = read(table, RUN_UP, "samples_per_period")
    initial = read(table, RUN_UP, "initial_state")
    settings = RunUpSettings(profile, spp, "rest" if initial == "rest" else "steady")
    dists = run_up_disturbances(disturbances)
    try:
        run_up_samples(profile, dists, wheel, spp)
    except InputError as exc:
        hint = ("; shorten the run, lower run_up.samples_per_period or the top speed"
                if "MAX_RUN_UP_SAMPLES" in str(exc) else "")
        raise InputError(f"[run_up]: {exc}{hint}") from None
    return settings
