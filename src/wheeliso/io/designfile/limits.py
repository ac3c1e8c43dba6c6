"""The actuator-limit, clipped-run and placement keys of ``[control]`` (parse only), by
the rows of :data:`wheeliso.io.designfile.schema_control.CONTROL`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile.placement import parse_placement
from wheeliso.io.designfile.schema import read
from wheeliso.io.designfile.values import check_speed_rpm
from wheeliso.units import rpm
from wheeliso.wheel import Wheel

__all__ = ["parse_limits"]



def parse_limits(c: dict[str, Any], wheel: Wheel, template: Any,
                 laminated: tuple[Sequence[int], Sequence[int] | None],
                 ) -> dict[str, Any]:
    """``ActiveControlSettings`` keyword arguments from ``[control]`` (SI); ``template``
    (the platform) and the ``laminated`` (segments, beams) let the placement keys be
    checked against its mesh and the built-in candidates."""
    from wheeliso.io.designfile.schema_control import CONTROL

    out: dict[str, Any] = {
        "clipped_simulation": read(c, CONTROL, "clipped_simulation"),
        "placement": read(c, CONTROL, "placement"),
        "anti_windup": read(c, CONTROL, "anti_windup"),
        "clipped_duration": read(c, CONTROL, "clipped_duration_s"),
    }
    if "voltage_limit_V" in c:
        out["voltage_limit"] = read(c, CONTROL, "voltage_limit_V")
    if "clipped_speeds_rpm" in c:
        v = read(c, CONTROL, "clipped_speeds_rpm")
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
