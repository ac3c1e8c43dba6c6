"""The metrics a batch evaluation can compute: names, columns (units in the names), meaning.

One row of :data:`METRICS` per metric; :func:`metric_columns` gives the table's metric
columns for a selection, always in the same order. The values themselves are computed by
:mod:`wheeliso.study.evaluate`; :func:`criteria_values` and :func:`model_pass_values` turn
its criteria and verdict into their columns; :func:`mass_values` is the ``mass`` metric.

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

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from wheeliso.design.criteria import Criterion, DesignVerdict
from wheeliso.errors import InputError, quoted
from wheeliso.fe.model import isolator_mesh
from wheeliso.models.dof_words import AXIAL_ROTATION
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.spec import PLATFORM_MODELS, WHEEL_MODELS
from wheeliso.study.seam import key_stem, key_unit

if TYPE_CHECKING:
    from wheeliso.fe.mesh import FrameMesh
    from wheeliso.spec import Design

__all__ = ["COLUMN_WORDS", "CRITERIA", "DEFAULT_METRICS", "DISPLAY_UNITS", "KEY_WORDS",
           "METRICS", "MODEL_PASS_COLUMNS", "Metric", "N_FREQUENCIES", "column_label",
           "criteria_values", "key_display", "metric_columns", "model_pass_values"]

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
    Metric("mass", ("wheel_mass_kg", "platform_beam_mass_kg", "isolator_mass_kg"),
           "wheel mass; mass of the platform's beams; the isolator's mass, its beams' and "
           "its discrete elements' (struts, mounts; the rigid plate has none) (NaN without "
           "a platform) [kg]"),
    Metric("pointing", ("los_peak_urad", "los_rms_speed_averaged_urad", "los_random_rms_urad",
                        "margin_pointing"),
           "a design on a [structure] with [pointing]: the largest peak of the line of "
           "sight's deterministic lines over its axes and the working speeds, the largest "
           "speed-averaged RMS of the lines, the largest 1-sigma of its random part, and "
           "the smallest normalised margin of the pointing budget [µrad, µrad, µrad, -] "
           "(wheeliso.study.pointing_metric); NaN without them"),
    Metric("basis", ("basis_modes", "basis_rel_error"),
           "an FE design's modal basis size and the largest relative frequency error its "
           "check found (NaN for a reduced-model design)"),
)

#: Every metric by name, in table order.
METRICS: Mapping[str, Metric] = {m.name: m for m in _METRICS}

#: What :func:`wheeliso.study.evaluate.evaluate` computes when no metrics are named:
#: all but ``excited_critical_speed`` (a Campbell sweep per design).
DEFAULT_METRICS: tuple[str, ...] = tuple(m for m in METRICS if m != "excited_critical_speed")


#: Each criterion's value in words, for figures (its unit is :data:`CRITERIA`'s).
_CRITERION_WORDS = {
    "first_six_below_limit": "sixth natural frequency",
    "seventh_above_max_speed": "seventh natural frequency",
    "axial_rotation_above_limit": f"{AXIAL_ROTATION} frequency",
    "no_critical_speed_in_range": "imbalance-excited critical speed nearest the range",
}


def _column_words() -> dict[str, tuple[str, str]]:
    words: dict[str, tuple[str, str]] = {
        "critical_speed_rpm": ("lowest imbalance-excited critical speed", "rpm"),
        "excited_critical_speed_rpm": ("lowest excited critical speed", "rpm"),
        "excited_critical_speed_order": ("order of the lowest excited critical speed", "-"),
        **{f"f{i}_Hz": (f"natural frequency {i} at rest", "Hz")
           for i in range(1, N_FREQUENCIES + 1)},
        **{f"peak_{c.key}": (f"peak {c.words}", c.unit) for c in TRANSMITTED_OUTPUTS},
        "peak_F_radial_out_N": ("peak radial force at O", "N"),
        "peak_M_radial_out_N_m": ("peak radial moment at O", "N m"),
        "passes_all": ("meets every criterion (1) or not (0)", "-"),
        "wheel_mass_kg": ("wheel mass", "kg"),
        "platform_beam_mass_kg": ("mass of the platform's beams", "kg"),
        "isolator_mass_kg": ("mass of the isolator", "kg"),
        "basis_modes": ("modes in the FE design's modal basis", "-"),
        "basis_rel_error": ("largest relative frequency error of the modal basis", "-"),
        "los_peak_urad": ("largest peak of the line of sight's lines", "µrad"),
        "los_rms_speed_averaged_urad": ("largest speed-averaged RMS of the line of sight",
                                        "µrad"),
        "los_random_rms_urad": ("largest 1-sigma of the line of sight's random part", "µrad"),
        "margin_pointing": ("smallest margin of the pointing budget, relative to its limit",
                            "-"),
    }
    for key, unit in CRITERIA:
        what = _CRITERION_WORDS[key]
        words[f"{key}_{unit}"] = (what, unit)
        words[f"limit_{key}_{unit}"] = (f"limit of the {what}", unit)
        words[f"limit_lo_{key}_{unit}"] = (f"lower limit of the {what}", unit)
        words[f"limit_hi_{key}_{unit}"] = (f"upper limit of the {what}", unit)
        words[f"margin_{key}"] = (f"margin of the {what}, relative to its limit", "-")
    for (platform, wheel), col in MODEL_PASS_COLUMNS.items():
        words[col] = (f"meets every criterion on the {platform.replace('_', ' ')} with the "
                      f"{wheel.replace('_', ' ')}", "-")
    return words


#: The words and unit of each metric column, for the axes and titles of study figures
#: (the columns carry their unit in their names: ``peak_Fx_out_N`` is "peak force Fx at
#: O" in N).
COLUMN_WORDS: Mapping[str, tuple[str, str]] = _column_words()


def column_label(column: str) -> str:
    """``"words [unit]"`` of a metric column (``peak_Fx_out_N`` -> ``"peak force Fx at O
    [N]"``); a column of no metric (a test's fake) is returned unchanged."""
    if column not in COLUMN_WORDS:
        return column
    words, unit = COLUMN_WORDS[column]
    return f"{words} [{unit}]"


#: The words of the design-file keys a study most often varies, for figures (a key not
#: here is named by its last part, its unit suffix dropped).
KEY_WORDS: Mapping[str, str] = {
    "platform.strip_thickness_m": "strip thickness",
    "platform.strip_width_m": "strip width",
    "platform.lh1_m": "first radial length lh1",
    "platform.lh2_m": "second radial length lh2",
    "platform.lh3_m": "third radial length lh3",
    "platform.lh4_m": "plate radius lh4",
    "platform.lv1_m": "first vertical length lv1",
    "platform.lv2_m": "second vertical length lv2",
    "platform.h_AF_m": "wheel CoM above the plate centre h_AF",
    "platform.h_AO_m": "plate centre above O h_AO",
    "platform.youngs_modulus_Pa": "Young's modulus of the strips",
    "platform.shear_modulus_Pa": "shear modulus of the strips",
    "platform.density_kg_m3": "density of the strips",
    "support.rotational_stiffness_N_m_per_rad[0]": "support's rocking stiffness ka",
    "support.rotational_stiffness_N_m_per_rad[1]": "support's rocking stiffness kb",
    "wheel.static_imbalance_g_cm": "static imbalance",
    "wheel.dynamic_imbalance_g_cm2": "dynamic imbalance",
    "wheel.speed_range_rpm[0]": "bottom of the working speed range",
    "wheel.speed_range_rpm[1]": "top of the working speed range",
}

#: The unit a figure shows a key's values in, by the key's unit: (unit shown, factor from
#: the key's unit). A platform's lengths are millimetres, its moduli gigapascals.
DISPLAY_UNITS: Mapping[str, tuple[str, float]] = {"m": ("mm", 1e3), "Pa": ("GPa", 1e-9)}


def key_display(key: str, unit: str | None = None) -> tuple[str, str, float]:
    """``(words, unit shown, factor)`` of a design-file key for figures: the value in the
    key's unit (``unit``, default from its suffix) times ``factor`` is in the unit shown
    (``platform.strip_thickness_m`` -> ``("strip thickness", "mm", 1000.0)``)."""
    unit = unit or key_unit(key)
    shown, factor = DISPLAY_UNITS.get(unit, (unit, 1.0))
    if key in KEY_WORDS:
        return KEY_WORDS[key], shown, factor
    words = key_stem(key).replace("_", " ")
    index = key.partition("[")[2]
    if index:
        words += f", entry {int(index.rstrip(']')) + 1}"
    return words, shown, factor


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


def model_pass_values(verdict: DesignVerdict) -> dict[str, float]:
    """:data:`~wheeliso.study.metrics.MODEL_PASS_COLUMNS`: whether the criteria pass on
    each model of ``verdict`` (counted by ``criteria.apply_to`` or not), NaN for a model
    it does not have; two of one kind (e.g. two two-body wheels) pass when both do."""
    out = dict.fromkeys(MODEL_PASS_COLUMNS.values(), math.nan)
    for m in verdict.models:
        column = MODEL_PASS_COLUMNS[(m.platform_model, m.wheel_model)]
        ok = all(c.verdict != "fail" for c in m.criteria)
        out[column] = float(ok and out[column] != 0.0)
    return out


def _normalised(margin: float | None, scale: float) -> float:
    if margin is None:
        return math.nan
    return margin / scale if scale > 0 else margin


def criteria_values(criteria: Sequence[Criterion], top_rpm: float, *,
                    passes: bool | None = None) -> dict[str, float]:
    """Value, limit and normalised margin of each criterion, and ``passes_all``: the
    design's verdict ``passes`` over every model evaluated, or (None) no criterion of
    ``criteria`` fails."""
    out: dict[str, float] = {}
    by_key = {c.key: c for c in criteria}
    for key, unit in CRITERIA:
        c = by_key[key]
        out[f"{key}_{unit}"] = math.nan if c.value is None else float(c.value)
        if isinstance(c.threshold, tuple):
            out[f"limit_lo_{key}_{unit}"], out[f"limit_hi_{key}_{unit}"] = (
                float(t) for t in c.threshold)
            scale = top_rpm
        else:
            out[f"limit_{key}_{unit}"] = scale = float(c.threshold)
        out[f"margin_{key}"] = _normalised(c.margin, scale)
    if passes is None:
        passes = all(c.verdict != "fail" for c in criteria)
    out["passes_all"] = float(passes)
    return out


def mass_values(design: Design) -> dict[str, float]:
    """The wheel's mass, the platform's beam mass and the isolator's mass [kg] (NaN
    without a platform)."""
    if design.platform is None:
        return {"wheel_mass_kg": float(design.wheel.mass),
                "platform_beam_mass_kg": math.nan, "isolator_mass_kg": math.nan}
    # the mesh the design's model is built on (one mesh per design: the masses do not
    # depend on the height of the rigid master, the wheel's CoM)
    pd = design.platform
    mesh = isolator_mesh(pd.platform, pd.h_AF)
    beams = float(mesh.total_beam_mass())
    return {"wheel_mass_kg": float(design.wheel.mass), "platform_beam_mass_kg": beams,
            "isolator_mass_kg": beams + discrete_mass(mesh)}


def discrete_mass(mesh: FrameMesh) -> float:
    """The mass of a mesh's discrete elements [kg] (:meth:`FrameMesh.discrete_mass`)."""
    return mesh.discrete_mass()
