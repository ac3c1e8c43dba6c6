"""The line of sight as study metrics: a design on a spacecraft structure in a batch.

A design with ``[structure]`` is evaluated on the structure as :func:`wheeliso.pipeline.
analyze_design` analyses it (:func:`wheeliso.pipeline.coupled.coupled_los_stage`, the same
stage, so a study row and ``wheeliso analyze`` agree), without the coupled Campbell diagram
and critical speeds (:func:`~wheeliso.pipeline.coupled.coupled_eigen_stage`), which no
column reads. The ``pointing`` metric's columns
(NaN for a design without a structure, or without ``[pointing]``):

* ``los_peak_urad``: the largest peak bound of the deterministic LOS lines over the LOS
  axes and the working speeds (the ``worst`` of :class:`~wheeliso.pipeline.coupled.
  PointingResult`) [µrad], the quantity an optimiser minimises to lower the jitter;
* ``los_rms_speed_averaged_urad``: the largest over the axes of the lines' RMS averaged
  over the working speeds [µrad];
* ``los_random_rms_urad``: the largest 1-sigma of the random (broadband) LOS [µrad];
  NaN without a broadband PSD;
* ``margin_pointing``: the smallest normalised margin of the pointing budget's
  requirements, ``(limit - value) / limit`` (the other criteria's normalisation,
  :mod:`wheeliso.study.metrics`); NaN without requirements.

With the ``criteria`` metric, a design's ``passes_all`` counts its pointing budget as the
pipeline's verdict does (:func:`pointing_model`): the budget is a model of the verdict,
its source the structure.
"""

from __future__ import annotations

import math

import numpy as np

from wheeliso.design.criteria import ModelCriteria
from wheeliso.disturbance import check_disturbances
from wheeliso.pipeline.coupled import CoupledLos, coupled_los_stage
from wheeliso.pipeline.stages import critical_orders
from wheeliso.progress import Stages
from wheeliso.spec import Design
from wheeliso.study.metrics import METRICS

__all__ = ["POINTING_COLUMNS", "coupled_of", "pointing_model", "pointing_values"]

#: The ``pointing`` metric's columns, in table order (its row of :data:`~wheeliso.study.
#: metrics.METRICS`).
POINTING_COLUMNS: tuple[str, ...] = METRICS["pointing"].columns


def coupled_of(design: Design, speeds: np.ndarray, requested: tuple[float, ...]
               ) -> CoupledLos | None:
    """The design on its structure, as the pipeline's first coupled stage gives it
    (``None`` without a ``[structure]``); ``requested``: the settings' harmonic orders."""
    if design.structure is None:
        return None
    disturbances = check_disturbances(design.disturbances)
    orders = critical_orders(requested, disturbances, design, speeds)
    return coupled_los_stage(design, speeds, Stages.of(None), disturbances, orders)


def pointing_values(coupled: CoupledLos | None) -> dict[str, float]:
    """The ``pointing`` metric's values of a coupled analysis (NaN where none applies)."""
    out = dict.fromkeys(POINTING_COLUMNS, math.nan)
    p = None if coupled is None else coupled.pointing
    if p is None:
        return out
    if p.speeds.size:
        out["los_peak_urad"] = float(np.max(p.worst()[0])) * 1e6
        out["los_rms_speed_averaged_urad"] = float(np.max(p.speed_averaged_rms())) * 1e6
    random = p.broadband_rms()
    if random is not None:
        out["los_random_rms_urad"] = float(np.max(random)) * 1e6
    margins = [c.margin / c.threshold if c.threshold else c.margin
               for c in coupled.criteria  # type: ignore[union-attr]
               if c.margin is not None and isinstance(c.threshold, float)]
    if margins:
        out["margin_pointing"] = float(min(margins))
    return out


def pointing_model(coupled: CoupledLos | None, head: ModelCriteria
                   ) -> ModelCriteria | None:
    """The pointing budget as one model of the verdict, beside ``head`` (the design's own
    model), as :func:`wheeliso.pipeline.run.analyze_design` counts it (``None`` without
    one)."""
    if coupled is None or not coupled.criteria:
        return None
    return ModelCriteria(head.platform_model, head.wheel_model, coupled.criteria,
                         source=f"on {coupled.mounting.source}")
