"""Summary records of the actuator limits and the layer placement (format only).

``summary.json`` gets ``actuator_limits`` and ``placement`` from
:meth:`LimitsSummary.of` and :meth:`PlacementSummary.of`; ``summary.md`` their sections
from their ``markdown``. Nothing here computes: the numbers come from
:mod:`wheeliso.control.limits.run`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from wheeliso.io.reports.record import Record, key
from wheeliso.units import to_rpm
from wheeliso.user_text import md_text

if TYPE_CHECKING:  # the control path's types; imported only when it runs
    from wheeliso.control.limits.clipped import ClippedSimulation
    from wheeliso.control.limits.placement import PlacementRanking, PlacementRow
    from wheeliso.control.limits.run import ActuatorLimits

__all__ = ["LimitsSummary", "PlacementSummary"]


@dataclass(frozen=True)
class ClippedRunUp(Record):
    """The run-up with the actuators clipped at their limit, against unlimited ones."""

    speeds_rpm: tuple[float, ...]
    duration_s: float
    integrator: str
    disturbances: str
    peak_Fx_out_linear_N: float
    peak_Fx_out_clipped_N: float
    saturated_fraction: float
    anti_windup: bool
    law_has_windup_map: bool
    actuator_work_linear_J: float
    actuator_work_clipped_J: float

    @classmethod
    def of(cls, c: ClippedSimulation) -> ClippedRunUp:
        return cls(
            (float(to_rpm(c.speeds[0])), float(to_rpm(c.speeds[-1]))),
            float(c.times[-1] - c.times[0]),
            f"scipy.integrate.solve_ivp {c.method}, rtol {c.rtol:g}, atol "
            f"{float(c.atol.min()):.3g} to {float(c.atol.max()):.3g} by state",
            c.description, c.peak("Fx_out", clipped=False), c.peak("Fx_out"),
            c.saturated_fraction, c.anti_windup, c.windup_map, float(c.work_linear.sum()),
            float(c.work_clipped.sum()))

    def words(self) -> str:
        """The run in a sentence (and its anti-windup, when the law has one)."""
        return (f"Clipped run-up {self.speeds_rpm[0]:.0f} to {self.speeds_rpm[1]:.0f} rpm in "
                f"{self.duration_s:g} s ({self.disturbances}; {self.integrator}): peak "
                f"Fx_out {self.peak_Fx_out_clipped_N:.4g} N clipped against "
                f"{self.peak_Fx_out_linear_N:.4g} N with unlimited actuators; saturated "
                f"{100 * self.saturated_fraction:.0f} % of the time; the actuators' work "
                f"{self.actuator_work_clipped_J:.3g} J (linear "
                f"{self.actuator_work_linear_J:.3g} J; negative: they dissipate)."
                + self._windup_words())

    def _windup_words(self) -> str:
        if not self.law_has_windup_map:
            return ""  # no state of the law responds to its voltage: nothing to wind up
        return (" Anti-windup: the law's observer sees the applied voltage."
                if self.anti_windup else
                " No anti-windup: the law's observer sees the commanded voltage.")


@dataclass(frozen=True)
class LimitsSummary(Record):
    """``summary.json["actuator_limits"]``: the steady voltage demand against the limit,
    and the clipped run-up when one ran."""

    voltage_limit_V: float
    limit_source: str
    law: str
    disturbances: tuple[str, ...]
    speed_range_rpm: tuple[float, ...]
    peak_voltage_V: float
    peak_speed_rpm: float
    peak_loop: str
    margin: float | None
    within_limit: bool
    clipped_run_up: ClippedRunUp | None

    @classmethod
    def of(cls, limits: ActuatorLimits) -> LimitsSummary:
        d = limits.demand
        return cls(d.limit, limits.limit_source, d.law, tuple(d.disturbances),
                   (float(to_rpm(d.speeds[0])), float(to_rpm(d.speeds[-1]))), d.peak,
                   float(to_rpm(d.peak_speed)), d.peak_loop,
                   d.margin if math.isfinite(d.margin) else None, d.within_limit,
                   None if limits.clipped is None else ClippedRunUp.of(limits.clipped))

    def markdown(self) -> list[str]:
        """The ``## Actuator limits`` section of ``summary.md``."""
        margin = "no voltage needed" if self.margin is None else f"margin {self.margin:.3g}"
        verdict = "within the limit" if self.within_limit else "**above the limit**"
        lines = ["## Actuator limits", "",
                 f"Limit {self.voltage_limit_V:.4g} V ({self.limit_source}). Steady demand of "
                 f"{self.law} for {', '.join(self.disturbances)} over "
                 f"{self.speed_range_rpm[0]:.0f} to {self.speed_range_rpm[1]:.0f} rpm and at "
                 f"the evaluation speed: peak {self.peak_voltage_V:.4g} V at "
                 f"{self.peak_speed_rpm:.1f} rpm (loop {self.peak_loop}), {margin}: {verdict}.",
                 ""]
        if self.clipped_run_up is not None:
            lines += [self.clipped_run_up.words(), ""]
        return lines


@dataclass(frozen=True)
class PlacementRowSummary(Record):
    """One candidate placement and its score; ``patches`` (beam, segment, start, end)
    only for a candidate made of patches."""

    rank: int
    placement: str
    pairs: tuple[tuple[int, ...], ...]
    score: float
    modes_that_matter: tuple[str, ...]
    missed: tuple[str, ...]
    uncontrollable: tuple[str, ...]
    unobservable: tuple[str, ...]
    min_damping_ratio: float | None
    damped_modes: tuple[str, ...]
    patches: tuple[tuple[float, ...], ...] | None = key(omit=True)

    @classmethod
    def of(cls, rank: int, r: PlacementRow) -> PlacementRowSummary:
        return cls(rank, r.name, tuple(tuple(p) for p in r.pairs), r.score, tuple(r.modes),
                   tuple(r.missed), tuple(r.uncontrollable), tuple(r.unobservable),
                   r.min_damping, tuple(r.damped_modes),
                   # spans of a patch candidate (whole segments: no key, as before)
                   tuple((p.beam, p.segment, p.start, p.end) for p in r.patches)
                   if r.patches else None)

    def spans(self) -> str:
        """The distinct spans of the patches, ``whole`` for whole segments."""
        if not self.patches:
            return "whole"
        out = dict.fromkeys("whole" if (a, b) == (0.0, 1.0) else f"{a:g}-{b:g}"
                            for _, _, a, b in self.patches)
        return ", ".join(out)


@dataclass(frozen=True)
class PlacementSummary(Record):
    """``summary.json["placement"]``: the candidates ranked."""

    criterion: str
    law: str
    evaluation_speed_rpm: float
    pbh_speeds_rpm: tuple[float, ...]
    n_modes: int
    rows: tuple[PlacementRowSummary, ...]

    @classmethod
    def of(cls, ranking: PlacementRanking) -> PlacementSummary:
        return cls(ranking.criterion, ranking.law, float(to_rpm(ranking.evaluation_speed)),
                   tuple(float(to_rpm(w)) for w in ranking.speeds), ranking.n_modes,
                   tuple(PlacementRowSummary.of(i + 1, r) for i, r in enumerate(ranking.rows)))

    def markdown(self) -> list[str]:
        """The ``## Layer placement`` section of ``summary.md`` (a ``spans`` column when a
        candidate is made of patches)."""
        spans = any(r.patches is not None for r in self.rows)
        lines = ["## Layer placement", "",
                 "Candidates ranked by the weakest modal Hankel singular value of the "
                 f"{self.criterion}; PBH at "
                 f"{', '.join(f'{w:.0f}' for w in self.pbh_speeds_rpm)} rpm; damping "
                 f"with {self.law} at {self.evaluation_speed_rpm:.1f} rpm.", ""]
        if spans:
            lines += ["| rank | placement | pairs | spans | score | min damping | missed modes |",
                      "|---:|---|---:|---|---:|---:|---|"]
        else:
            lines += ["| rank | placement | pairs | score | min damping | missed modes |",
                      "|---:|---|---:|---:|---:|---|"]
        for r in self.rows:
            z = "" if r.min_damping_ratio is None else f"{r.min_damping_ratio:.4f}"
            missed = ", ".join(r.missed) or "none"
            span = f" {r.spans()} |" if spans else ""
            lines.append(f"| {r.rank} | {md_text(r.placement)} | {len(r.pairs)} |{span} "
                         f"{r.score:.3e} | {z} | {missed} |")
        if spans:
            lines += ["", "Spans: fractions of each segment from its plate-side end "
                      "(docs/control.md); each patch is one electrode."]
        return [*lines, ""]
