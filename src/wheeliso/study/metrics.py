"""The metrics a batch evaluation can compute: names, columns (units in the names), meaning.

One row of :data:`METRICS` per metric; :func:`metric_columns` gives the table's metric
columns for a selection, always in the same order. The values themselves are computed by
:mod:`wheeliso.study.evaluate`.

Criterion margins are **normalised**, so that one constraint ``margin >= 0`` fits them
all: a frequency criterion's margin (in Hz, positive when met, as
:func:`wheeliso.design.criteria.check_criteria` gives it) is divided by its limit (a
relative margin: ``0.1`` is 10 % clear of the limit); the critical-speed criterion's
margin (rpm: the nearest imbalance-excited critical speed's distance to the working range,
negative inside it) is divided by the top of the working range ``R2``. A zero limit
leaves the margin in its unit. ``margin > 0`` passes, ``margin < 0`` fails; NaN where the
criterion does not apply (a 6-DOF model has no seventh mode).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from wheeliso.errors import InputError, quoted
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.spec import PLATFORM_MODELS, WHEEL_MODELS

__all__ = ["CRITERIA", "DEFAULT_METRICS", "METRICS", "MODEL_PASS_COLUMNS", "Metric",
           "N_FREQUENCIES", "metric_columns"]

#: How many natural frequencies at rest the ``frequencies`` metric reports.
N_FREQUENCIES = 7

#: The criteria of :func:`wheeliso.design.criteria.check_criteria`, in its order, with
#: the unit of their value and limit (a test checks the keys against it).
CRITERIA: tuple[tuple[str, str], ...] = (
    ("first_six_below_limit", "Hz"),
    ("seventh_above_max_speed", "Hz"),
    ("axial_rotation_above_limit", "Hz"),
    ("no_critical_speed_in_range", "rpm"),
)

#: ``passes_<platform model>_<wheel model>``: 1 when no criterion fails on that model, 0
#: when one does, NaN when the design's verdict has no such model
#: (:class:`wheeliso.design.criteria.ModelCriteria`), by (platform model, wheel model).
MODEL_PASS_COLUMNS: Mapping[tuple[str, str], str] = {
    (p, w): f"passes_{p}_{w}" for p in PLATFORM_MODELS for w in WHEEL_MODELS}

#: The resultants of the radial force and moment at O (the summary's ``F_radial_out``).
RADIAL_RESULTANTS: tuple[tuple[str, str, str, str], ...] = (
    ("F_radial_out", "Fx_out", "Fy_out", "N"),
    ("M_radial_out", "Mx_out", "My_out", "N_m"),
)


@dataclass(frozen=True)
class Metric:
    """One metric of a batch evaluation.

    Attributes
    ----------
    name : str
        Its name in ``evaluate(designs, metrics=[...])``.
    columns : tuple of str
        The table columns it fills, units in the names.
    description : str
        One line for the docs and the study report.
    """

    name: str
    columns: tuple[str, ...]
    description: str


def _criteria_columns() -> tuple[str, ...]:
    cols: list[str] = []
    for key, unit in CRITERIA:
        limits = ((f"limit_lo_{key}_{unit}", f"limit_hi_{key}_{unit}")
                  if key == "no_critical_speed_in_range" else (f"limit_{key}_{unit}",))
        cols += [f"{key}_{unit}", *limits, f"margin_{key}"]
    return (*cols, "passes_all", *MODEL_PASS_COLUMNS.values())


_METRICS = (
    Metric("critical_speed", ("critical_speed_rpm",),
           "lowest |speed| of an imbalance-excited critical speed (forward whirl, order 1) "
           "over the sweep [rpm]; NaN when none is crossed"),
    Metric("excited_critical_speed", ("excited_critical_speed_rpm",
                                      "excited_critical_speed_order"),
           "lowest |speed| of a critical speed that any of the design's disturbances "
           "excites, at any order k of omega = k |Omega| (a harmonic table's, the "
           "imbalance's 1), and its k, from the pipeline's Campbell sweep [rpm, -]; NaN "
           "when none is crossed; not among the default metrics (a sweep per design)"),
    Metric("frequencies", tuple(f"f{i}_Hz" for i in range(1, N_FREQUENCIES + 1)),
           f"the {N_FREQUENCIES} lowest damped natural frequencies at rest [Hz]; NaN "
           "beyond the model's modes"),
    Metric("peaks", (*(f"peak_{c.key}" for c in TRANSMITTED_OUTPUTS),
                     *(f"peak_{n}_{u}" for n, _, _, u in RADIAL_RESULTANTS)),
           "peak amplitude of each output at O (and of the radial resultants) over the "
           "working speed range under the combined imbalance [N, N m]"),
    Metric("criteria", _criteria_columns(),
           "every design criterion of section 3.1 on the design's model: value, limit, "
           "normalised margin (>= 0 passes); passes_all: the design's verdict, 1 when no "
           "criterion fails on any model it counts (the reduced model beside an FE "
           "platform, a paper's two-body wheel; criteria.apply_to), else 0; and "
           "passes_<platform model>_<wheel model> for each model (NaN: not evaluated)"),
    Metric("mass", ("wheel_mass_kg", "platform_beam_mass_kg"),
           "wheel mass; mass of the platform's beams (NaN without a platform) [kg]"),
    Metric("basis", ("basis_modes", "basis_rel_error"),
           "an FE design's modal basis size and the largest relative frequency error its "
           "check found (NaN for a reduced-model design)"),
)

#: Every metric by name, in table order.
METRICS: Mapping[str, Metric] = {m.name: m for m in _METRICS}

#: What :func:`wheeliso.study.evaluate.evaluate` computes when no metrics are named:
#: all but ``excited_critical_speed`` (a Campbell sweep per design).
DEFAULT_METRICS: tuple[str, ...] = tuple(m for m in METRICS if m != "excited_critical_speed")


def check_metrics(metrics: Sequence[str] | None) -> tuple[str, ...]:
    """The metric names, in table order; unknown or repeated names are refused."""
    if metrics is None:
        return DEFAULT_METRICS
    if isinstance(metrics, str):
        metrics = (metrics,)
    chosen = set()
    for m in metrics:
        if m not in METRICS:
            raise InputError(f"study.metrics: unknown metric {quoted(m)}; known: "
                             f"{', '.join(METRICS)}")
        chosen.add(m)
    return tuple(m for m in METRICS if m in chosen)


def metric_columns(metrics: Sequence[str]) -> tuple[str, ...]:
    """The table's metric columns for ``metrics``, in the fixed order of :data:`METRICS`."""
    return tuple(c for m in check_metrics(metrics) for c in METRICS[m].columns)
