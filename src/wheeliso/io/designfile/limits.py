"""The actuator-limit, clipped-run and placement keys of ``[control]`` (parse only)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_CLIPPED_DURATION_S, MAX_VOLTAGE_V
from wheeliso.io.designfile.placement import PLACEMENT_KEYS, parse_placement
from wheeliso.io.designfile.values import check_speed_rpm, read_flag, read_positive, read_vector
from wheeliso.units import rpm
from wheeliso.wheel import Wheel

__all__ = ["LIMIT_KEYS", "parse_limits"]

#: The keys this module reads.
LIMIT_KEYS = {"voltage_limit_V", "clipped_simulation", "clipped_speeds_rpm",
              "clipped_duration_s", "placement", "anti_windup"} | PLACEMENT_KEYS


def parse_limits(c: dict[str, Any], wheel: Wheel, template: Any,
                 laminated: tuple[Sequence[int], Sequence[int] | None],
                 ) -> dict[str, Any]:
    """``ActiveControlSettings`` keyword arguments from ``[control]`` (SI); ``template``
    (the platform) and the ``laminated`` (segments, beams) let the placement keys be
    checked against its mesh and the built-in candidates."""
    where = "control"
    out: dict[str, Any] = {
        "clipped_simulation": read_flag(c, "clipped_simulation", where, False),
        "placement": read_flag(c, "placement", where, False),
        "anti_windup": read_flag(c, "anti_windup", where, True),
        "clipped_duration": read_positive(
            c, "clipped_duration_s", where, 2.0, hi=MAX_CLIPPED_DURATION_S, unit="s",
            why="the nonlinear integration costs seconds per second of run"),
    }
    if "voltage_limit_V" in c:
        out["voltage_limit"] = read_positive(c, "voltage_limit_V", where, None,
                                             hi=MAX_VOLTAGE_V, unit="V",
                                             why="above any piezo amplifier")
    if "clipped_speeds_rpm" in c:
        v = read_vector(c, "clipped_speeds_rpm", where, 2, unit="rpm")
        for x in v:
            check_speed_rpm(x, "control.clipped_speeds_rpm", wheel.kind)
        if v[0] == v[1] or 0.0 in v:
            raise InputError(f"control.clipped_speeds_rpm = {list(v)}: give two different "
                             "non-zero speeds [rpm] (the ramp's start and end)")
        out["clipped_speeds"] = (rpm(v[0]), rpm(v[1]))
    out.update(parse_placement(c, template, laminated))  # io.placement_section
    _check_placement_platform(out["placement"], template)
    return out


def _check_placement_platform(placement: bool, template: Any) -> None:
    """The ranking's candidates are the segments of the folded-beam template's folds
    (control/limits/placement.py): an isolator that cannot serve it
    (``Isolator.unsupported("placement")``) is refused on reading, not after the
    control study."""
    why = None if template is None else template.unsupported("placement")
    if placement and why is not None:
        raise InputError(why)
