"""The actuator-limit and placement studies of a design with ``[control]`` (orchestration).

Run by the pipeline after :func:`~wheeliso.control.study.run.active_control_study`, on its
result: :func:`actuator_limits` (the steady voltage demand over the working range against
the limit, and with ``clipped_simulation`` the clipped run-up through the evaluation
speed) and, with ``placement``, :func:`placement_study`. Nothing here draws or writes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wheeliso.control.limits.clipped import ClippedSimulation, clipped_run_up
from wheeliso.control.limits.placement import PlacementRanking, rank_placements
from wheeliso.control.limits.voltage import VoltageDemand, voltage_demand
from wheeliso.control.study.results import ActiveControlResult
from wheeliso.disturbance import Disturbance, SpeedProfile
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

__all__ = ["ActuatorLimits", "actuator_limits", "placement_study", "DEMAND_SPEEDS"]

#: Speeds of the voltage-demand sweep over the working range (plus the evaluation speed).
DEMAND_SPEEDS = 401


@dataclass(frozen=True, eq=False)
class ActuatorLimits:
    """The voltage demand against the limit, and the clipped run-up (or ``None``).

    ``limit_source`` says where the limit comes from (the design file, or the
    material's working field times the layer thickness, with its derating of ``Ec``).
    """

    demand: VoltageDemand
    clipped: ClippedSimulation | None
    limit_source: str


def _demand_speeds(wheel: Wheel, speed: float) -> np.ndarray:
    lo, hi = wheel.speed_range
    grid = np.linspace(lo, hi, DEMAND_SPEEDS)
    return np.unique(np.concatenate([grid, [speed]]))


def _limit_source(result: ActiveControlResult) -> str:
    s = result.settings
    if s.voltage_limit is not None:
        return "control.voltage_limit_V"
    m = s.piezo_material
    der = "" if m.derating is None or m.coercive_field is None else (
        f", {m.derating:.2f} x the coercive field {m.coercive_field / 1e6:.3g} MV/m")
    field = m.max_field or 0.0  # default_voltage_limit has refused a material without one
    return (f"{m.name} working field {field / 1e6:.3g} MV/m{der} x actuator layer "
            f"{s.actuator_thickness * 1e3:.3g} mm")


def actuator_limits(result: ActiveControlResult, wheel: Wheel,
                    disturbances: Sequence[Disturbance]) -> ActuatorLimits:
    """The demand of ``result.law`` on its Ritz basis over the working range (and at the
    evaluation speed) and, when asked, the clipped run-up."""
    s, law = result.settings, result.law
    red, loops = result.modal_system, result.modal_loops
    limit = s.actuator_limit
    demand = voltage_demand(red, loops, law, wheel, disturbances,
                            _demand_speeds(wheel, result.speed), limit)
    clipped = None
    if s.clipped_simulation:
        from wheeliso.analysis.run_up import run_up_disturbances

        lo, hi = s.clipped_speeds or (0.9 * result.speed, 1.1 * result.speed)
        profile = SpeedProfile.ramp(lo, hi, s.clipped_duration)
        clipped = clipped_run_up(red, loops, law, wheel, run_up_disturbances(disturbances),
                                 profile, limit, anti_windup=s.anti_windup)
    return ActuatorLimits(demand=demand, clipped=clipped, limit_source=_limit_source(result))


def placement_study(bare: SecondOrderSystem, wheel: Wheel, result: ActiveControlResult,
                    disturbances: Sequence[Disturbance]) -> PlacementRanking:
    """:func:`~wheeliso.control.limits.placement.rank_placements` with the study's settings, law
    and evaluation speed on the bare platform ``bare``."""
    return rank_placements(bare, wheel, result.settings, result.law, disturbances,
                           result.speed)
