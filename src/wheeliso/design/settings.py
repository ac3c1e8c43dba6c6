"""Settings of the main job's sweeps, independent of how they were read."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["AnalysisSettings"]


@dataclass(frozen=True)
class AnalysisSettings:
    """Sweep settings of ``wheeliso analyze``.

    Parameters
    ----------
    campbell_max_rpm : float or None
        Top of the speed sweeps [rpm]; ``None``: 1.1 times the largest working ``|speed|``.
    n_speeds : int
        Number of speeds in each sweep (>= 10).
    harmonic_orders : tuple of float
        Orders ``k > 0`` (whole or fractional) of the lines ``omega = k Omega`` searched
        for critical speeds and drawn in the Campbell diagram, whether a disturbance
        excites them or not; the pipeline adds every ``|h|`` of the design's disturbances.
    """

    campbell_max_rpm: float | None = None
    n_speeds: int = 1201
    harmonic_orders: tuple[float, ...] = (1,)
