"""The peak amplitude of each output at O and the speed it occurs at, per imbalance case,
over the working speed range and over the whole sweep (what ``summary.json`` reports as
``peak_transmission_in_speed_range`` and ``peak_transmission_over_sweep``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wheeliso.analysis.response import DisturbanceResponse
from wheeliso.as_data import AsData
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS

__all__ = ["RESULTANTS", "SweepPeak", "output_peaks"]

#: The planar resultants beside the six outputs: (name, (x output, y output)).
RESULTANTS = (("F_radial_out", ("Fx_out", "Fy_out")), ("M_radial_out", ("Mx_out", "My_out")))
#: Slack [rad/s] of the range's ends, so a sweep speed on an end counts as inside.
_EDGE = 1e-9


@dataclass(frozen=True, repr=False)
class SweepPeak(AsData):
    """The largest amplitude of an output (its unit: N or N m) and the signed speed
    [rad/s] of the sweep it occurs at (the first such speed)."""

    amplitude: float
    speed: float


def output_peaks(responses: Mapping[str, DisturbanceResponse],
                 speed_range: tuple[float, float] | None) -> dict[str, dict[str, SweepPeak]]:
    """Per response, per output (the six at O, then the two radial resultants): its peak
    over the sweep speeds whose ``|Omega|`` lies in ``speed_range`` [rad/s] (``None``: over
    the whole sweep); no output for a case with no speed in the range."""
    out: dict[str, dict[str, SweepPeak]] = {}
    for case, resp in responses.items():
        w = np.abs(resp.speeds)
        mask = (np.ones_like(w, bool) if speed_range is None else
                (w >= speed_range[0] - _EDGE) & (w <= speed_range[1] + _EDGE))
        row: dict[str, SweepPeak] = {}
        out[case] = row
        if not np.any(mask):
            continue
        amps = [(c.name, resp.amplitude(c.name)) for c in TRANSMITTED_OUTPUTS] + [
            (name, resp.resultant(xn, yn)) for name, (xn, yn) in RESULTANTS]
        for name, amp in amps:
            i = int(np.argmax(amp[mask]))
            row[name] = SweepPeak(float(amp[mask][i]), float(resp.speeds[mask][i]))
    return out
