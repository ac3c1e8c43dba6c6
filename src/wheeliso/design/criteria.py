"""Design criteria of an isolation platform (Zhou & Li 2012, section 3.1).

For a working speed range ``[R1, R2]`` rpm:

1. the first six natural frequencies (wheel on platform, at rest) are below
   ``sqrt(2)/120 * R1`` Hz (the isolation band starts at ``sqrt(2)`` times the lowest
   excitation frequency ``R1/60``), or below a user-set design limit (paper: 25 Hz);
2. the seventh natural frequency is above ``R2/60`` Hz (only models with more than six
   dofs have one): every mode above the six system modes, the platform's local modes and
   a two-body wheel's own modes (docs/wheel.md), must lie above the highest excitation;
3. the axial rotation (torsional) frequency is above a lower limit (paper: 8 Hz) so the
   attitude-control torque passes;
4. no imbalance-excited critical speed lies inside the working range of ``|Omega|``.

Each criterion reports its threshold, the model's value, the margin (positive when
met) and a verdict.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from wheeliso.analysis.critical import CriticalSpeed, imbalance_critical_rpm
from wheeliso.analysis.modal import ModalResult, is_wheel_mode, mode_type_name
from wheeliso.spec import CriteriaSettings
from wheeliso.units import to_rpm
from wheeliso.wheel import Wheel

__all__ = ["Criterion", "check_criteria"]

Verdict = Literal["pass", "fail", "n/a"]


@dataclass(frozen=True)
class Criterion:
    """One design criterion's outcome.

    ``margin`` is in ``unit`` and positive when the criterion is met; ``verdict`` is
    ``"n/a"`` when the model cannot evaluate it (``value`` is then ``None``).
    """

    key: str
    description: str
    threshold: float | tuple[float, float]
    value: float | None
    margin: float | None
    unit: str
    verdict: Verdict
    note: str = ""


def _verdict(margin: float | None) -> Verdict:
    if margin is None:
        return "n/a"
    return "pass" if margin > 0 else "fail"


def check_criteria(
    wheel: Wheel,
    at_rest: ModalResult,
    criticals: Sequence[CriticalSpeed],
    settings: CriteriaSettings,
) -> list[Criterion]:
    """Evaluate the four criteria of section 3.1.

    Parameters
    ----------
    wheel : Wheel
        Supplies the working speed range.
    at_rest : ModalResult
        Modes of the wheel on its platform at zero speed.
    criticals : sequence of CriticalSpeed
        Crossings with ``omega = |Omega|`` from :func:`critical_speeds` (order 1 used).
    settings : CriteriaSettings
        Thresholds; ``None`` entries follow the paper's rules.
    """
    lo, hi = (round(float(to_rpm(v)), 9) for v in wheel.abs_speed_range)
    # the system modes are the wheel-on-platform modes: a two-body wheel's own modes
    # (docs/wheel.md) are set apart, so criterion 1 sees the same six as for a rigid wheel
    f = np.sort([fr for fr, t in zip(at_rest.frequencies_hz, at_rest.types, strict=True)
                 if not is_wheel_mode(t)])
    out: list[Criterion] = []

    limit6 = settings.first_six_max_hz
    rule6 = "design limit" if limit6 is not None else "sqrt(2)/120 * R1"
    if limit6 is None:
        limit6 = np.sqrt(2.0) / 120.0 * lo
    f6 = float(f[:6].max()) if f.size >= 6 else float(f.max())
    out.append(Criterion(
        key="first_six_below_limit",
        description=f"first six frequencies below isolation limit ({rule6})",
        threshold=float(limit6), value=f6, margin=float(limit6) - f6, unit="Hz",
        verdict=_verdict(float(limit6) - f6),
        note=(f"only {f.size} of the six lowest modes vibrate; the others are overdamped"
              if f.size < 6 else "") or ("" if lo > 0 else "the working range reaches 0 "
                                         "rpm: no passive isolation limit can hold at the "
                                         "lowest speeds"),
    ))

    limit7 = settings.seventh_min_hz if settings.seventh_min_hz is not None else hi / 60.0
    out.append(_seventh(at_rest, f, float(limit7)))

    torsional = [fr for fr, t in zip(at_rest.frequencies_hz, at_rest.types, strict=True)
                 if t == "torsional"]
    amin = settings.axial_rotation_min_hz
    if torsional:
        fa = float(min(torsional))
        out.append(Criterion(
            key="axial_rotation_above_limit",
            description="axial rotation frequency above attitude-control limit",
            threshold=amin, value=fa, margin=fa - amin, unit="Hz", verdict=_verdict(fa - amin),
        ))
    else:
        out.append(Criterion(
            key="axial_rotation_above_limit",
            description="axial rotation frequency above attitude-control limit",
            threshold=amin, value=None, margin=None, unit="Hz", verdict="n/a",
            note="no torsional mode identified",
        ))

    speeds = imbalance_critical_rpm(criticals)
    inside = speeds_in_range(speeds, (lo, hi))
    margin: float | None
    if inside:
        worst = min(inside, key=lambda s: -min(s - lo, hi - s))
        margin = -min(worst - lo, hi - worst)
        value: float | None = worst
    elif speeds:
        value = min(speeds, key=lambda s: min(abs(s - lo), abs(s - hi)))
        margin = min(abs(value - lo), abs(value - hi))
    else:
        value, margin = None, None
    out.append(Criterion(
        key="no_critical_speed_in_range",
        description=f"no imbalance-excited critical speed at speeds {lo:g} to {hi:g} rpm",
        threshold=(lo, hi), value=value, margin=margin, unit="rpm",
        verdict="pass" if not inside else "fail",
        note="value: nearest critical speed; margin: its distance to the range"
        if not inside else "value: critical speed inside the range; margin: minus its "
        "distance to the nearer range end",
    ))
    return out


def speeds_in_range(speeds_rpm: Sequence[float], speed_range: tuple[float, float]
                    ) -> list[float]:
    """The speeds [rpm] of ``speeds_rpm`` inside ``speed_range`` [rpm], ends included:
    the critical speeds the criterion ``no_critical_speed_in_range`` counts."""
    lo, hi = speed_range
    return [s for s in speeds_rpm if lo <= s <= hi]


_SEVENTH = "seventh frequency above highest excitation R2/60"


def _seventh(at_rest: ModalResult, f: np.ndarray, limit7: float) -> Criterion:
    """Criterion 2 on the modes above the six system modes ``f[6:]`` (sorted, without the
    wheel's own) and the wheel's own modes of ``at_rest``: the lowest of them."""
    wheel = sorted((float(fr), str(t)) for fr, t in zip(at_rest.frequencies_hz,
                                                         at_rest.types, strict=True)
                   if is_wheel_mode(t))
    if wheel:
        cands = [(float(v), "local") for v in f[6:7]] + wheel[:1]
        f7, kind = min(cands)
        return Criterion(
            key="seventh_above_max_speed",
            description=f"{_SEVENTH}, the wheel's own modes included",
            threshold=limit7, value=f7, margin=f7 - limit7, unit="Hz",
            verdict=_verdict(f7 - limit7),
            note=f"lowest mode above the six system modes: {mode_type_name(kind)}, at rest",
        )
    if f.size >= 7:
        f7 = float(f[6])
        return Criterion(
            key="seventh_above_max_speed", description=_SEVENTH,
            threshold=limit7, value=f7, margin=f7 - limit7, unit="Hz",
            verdict=_verdict(f7 - limit7),
        )
    if at_rest.shapes.shape[0] > f.size:
        return Criterion(
            key="seventh_above_max_speed", description=_SEVENTH,
            threshold=limit7, value=None, margin=None, unit="Hz", verdict="pass",
            note="the seventh and higher modes are overdamped: no resonance to excite",
        )
    return Criterion(
        key="seventh_above_max_speed", description=_SEVENTH,
        threshold=limit7, value=None, margin=None, unit="Hz", verdict="n/a",
        note=f"the model has only {f.size} modes; use the FE platform model",
    )
