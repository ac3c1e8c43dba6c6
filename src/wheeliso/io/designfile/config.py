"""Design files: versioned TOML with units in the keys, validated strictly.

Every key carries its unit (``static_imbalance_g_cm``, ``speed_range_rpm``,
``h_AS_m``); unknown keys are errors, with the nearest known key suggested, so a value
given in the wrong unit (``static_imbalance_kg_m``) is caught rather than misread.
Run ``wheeliso init-config`` for a commented template.
"""

from __future__ import annotations

import math
import tomllib
import warnings
from importlib import resources
from pathlib import Path
from typing import Any

from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import IMBALANCES, Disturbance
from wheeliso.errors import InputError
from wheeliso.io.designfile.bearing import parse_bearing
from wheeliso.io.designfile.bounds import MAX_NAME_LENGTH
from wheeliso.io.designfile.disturbance import parse_disturbance
from wheeliso.io.designfile.presets import apply_preset
from wheeliso.io.designfile.run_up import parse_run_up
from wheeliso.io.designfile.schema import check_table, read
from wheeliso.io.designfile.schema_run import ANALYSIS, CRITERIA
from wheeliso.io.designfile.schema_wheel import SUPPORT, WHEEL
from wheeliso.io.designfile.sections import parse_analysis, parse_control, parse_platform
from wheeliso.io.designfile.spectrum import parse_spectrum
from wheeliso.io.designfile.structure import parse_pointing, parse_structure
from wheeliso.io.designfile.values import (
    build,
    check_keys,
    check_label,
    check_speed_rpm,
    kind_of,
    read_table,
)
from wheeliso.models.support import ElasticSupport
from wheeliso.papers import LEGACY_REFERENCE, REFERENCES
from wheeliso.reading import DESIGN_FILE, read_toml
from wheeliso.spec import CRITERIA_MODELS, CriteriaSettings, Design
from wheeliso.units import deg, g_cm, g_cm2, rpm
from wheeliso.wheel import RigidBody, Wheel

__all__ = [  # AnalysisSettings: re-exported from wheeliso.design.settings (compatibility)
    "SCHEMA_VERSION", "AnalysisSettings", "load_default", "load_design", "parse_design",
    "template_text",
]

SCHEMA_VERSION = 1


_TOP = {"schema_version", "name", "reference", "compare_with_paper", "wheel", "support",
        "platform", "control", "criteria", "analysis", "disturbance", "spectrum", "run_up",
        "structure", "pointing"}


#: Shipped design-file templates: name -> (file in the package data, the example it equals,
#: what it shows). ``wheeliso init-config --template NAME`` writes one.
TEMPLATES: dict[str, tuple[str, str, str]] = {
    "passive": ("zhou_li_2012.toml", "zhou_li_2012.toml",
                "the paper's MWA on its support (reduced 6-DOF model; the default design)"),
    "platform": ("templates/platform.toml", "zhou_li_2012_platform.toml",
                 "the paper's MWA on the folded-beam platform (FE model)"),
    "intelligent": ("templates/intelligent.toml", "zhou_li_2012_intelligent.toml",
                    "the piezoelectric platform with velocity feedback (active control)"),
    "harmonics": ("templates/harmonics.toml", "ithaco_e_wheel.toml",
                  "a wheel preset with a harmonic table (Ithaco E-wheel) on the platform"),
    "study": ("templates/study.toml", "study_tolerance.toml",
              "a study file, not a design file: tolerance study of the platform template "
              "(run with wheeliso study; its base design is the platform template)"),
}


def _apply_to(table: dict[str, Any]) -> tuple[str, ...]:
    """``criteria.apply_to``: distinct names of the models whose criteria the verdict
    counts (default: every model the run evaluates them on)."""
    v = table.get("apply_to", [])
    if (not isinstance(v, list) or any(not isinstance(m, str) or m not in CRITERIA_MODELS
                                       for m in v) or len(set(v)) != len(v)):
        raise InputError(f"criteria.apply_to must be a list of distinct names out of "
                         f"{', '.join(CRITERIA_MODELS)}, got {kind_of(v)}")
    return tuple(v)


def template_text(name: str = "passive") -> str:
    """The commented design file of the template ``name`` (:data:`TEMPLATES`)."""
    if name not in TEMPLATES:
        raise InputError(f"init-config --template {name!r} is not a template; available: "
                         + ", ".join(f"{k} ({v[2]})" for k, v in TEMPLATES.items()))
    path = TEMPLATES[name][0].split("/")
    return resources.files("wheeliso").joinpath("data", *path).read_text("utf-8")


def load_default() -> tuple[Design, AnalysisSettings]:
    """The built-in default design (the paper's), from the shipped template."""
    return parse_design(tomllib.loads(template_text()))


def load_design(path: str | Path) -> tuple[Design, AnalysisSettings]:
    """Read and validate a design file; errors name the file and the key."""
    p = Path(path)
    data = _read_toml(p)
    try:
        return parse_design(data, folder=p.parent)
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def _read_toml(p: Path) -> dict[str, Any]:
    """The design file's TOML (wheeliso.reading: a regular file within its bounds), or an
    InputError saying plainly why it cannot be read."""
    return read_toml(p, DESIGN_FILE)[0]


def parse_design(data: dict[str, Any], *, folder: Path | None = None
                 ) -> tuple[Design, AnalysisSettings]:
    """Validate a parsed TOML mapping and build the design and sweep settings.

    ``folder`` is the design file's folder, against which file names in it
    (``disturbance.harmonics_csv``, ``disturbance.broadband_psd_csv``,
    ``run_up.profile_csv``) are read.

    Every value is checked at its key (finite, in range, of the right type) before any
    object is built, so messages name the design-file key and the value in its unit.
    """
    if "schema_version" not in data:
        raise InputError(f"missing key schema_version (this wheeliso reads version "
                         f"{SCHEMA_VERSION} design files: schema_version = {SCHEMA_VERSION})")
    version = data["schema_version"]
    if isinstance(version, bool) or not isinstance(version, int) or version != SCHEMA_VERSION:
        raise InputError(
            f"schema_version must be {SCHEMA_VERSION} (this wheeliso reads version "
            f"{SCHEMA_VERSION} design files), got {kind_of(version)}"
        )
    check_keys(data, _TOP, "")
    name = check_label(data.get("name", "user design"), "name", MAX_NAME_LENGTH)
    ref = _reference(data)

    # the file's keys over the preset's
    choice = apply_preset(read_table(data, "wheel", True), WHEEL.names)
    try:
        wheel = _wheel(choice.wheel)
    except InputError as exc:
        raise choice.explain(exc) from None

    platform = None
    if "platform" in data:
        if "support" in data:
            raise InputError(
                "give either [support] (Ks at S) or [platform] (geometry, FE model), not both"
            )
        platform = parse_platform(read_table(data, "platform", True), folder, wheel)
        support = None
    else:
        support = _support(read_table(data, "support", True))

    c_tab = read_table(data, "criteria", False)
    check_table(c_tab, CRITERIA)
    crit = CriteriaSettings(
        first_six_max_hz=read(c_tab, CRITERIA, "first_six_max_hz"),
        seventh_min_hz=read(c_tab, CRITERIA, "seventh_min_hz"),
        axial_rotation_min_hz=read(c_tab, CRITERIA, "axial_rotation_min_hz"),
        apply_to=_apply_to(c_tab),
    )

    a_tab = read_table(data, "analysis", False)
    check_table(a_tab, ANALYSIS)
    settings = parse_analysis(a_tab, wheel)
    control = None
    if "control" in data:
        if platform is None:
            raise InputError("[control] needs a [platform] section: the piezo layers sit on "
                             "the FE platform's beams")
        control = parse_control(read_table(data, "control", True), platform, wheel)
    table = choice.with_table(parse_disturbance(read_table(data, "disturbance", False), folder))
    disturbances: tuple[Disturbance, ...] = (
        IMBALANCES if table is None else (*IMBALANCES, table))
    spectrum = parse_spectrum(data, wheel, folder)
    run_up = (parse_run_up(read_table(data, "run_up", True), folder, wheel, disturbances)
              if "run_up" in data else None)
    structure = parse_structure(data, folder)
    pointing = parse_pointing(data, folder, structure)
    # data only: a platform's equivalent support is derived when the design is analysed
    return Design(name=name, wheel=wheel, support=support, criteria=crit, reference=ref,
                  platform=platform, control=control, disturbances=disturbances,
                  spectrum=spectrum, run_up=run_up, structure=structure,
                  pointing=pointing), settings


def _reference(data: dict[str, Any]) -> str | None:
    """``reference``: a paper of :data:`wheeliso.papers.REFERENCES`, or none.

    The old key ``compare_with_paper = true`` still means the paper of wheeliso's first
    releases, with a warning naming the new key.
    """
    known = ", ".join(repr(k) for k in REFERENCES)
    if "compare_with_paper" in data:
        compare = data["compare_with_paper"]
        if not isinstance(compare, bool):
            raise InputError(f"compare_with_paper must be true or false, got {kind_of(compare)} "
                             f"(the key is deprecated: use reference = one of {known})")
        if "reference" in data:
            raise InputError("give reference, not also the deprecated compare_with_paper")
        new = f"reference = {LEGACY_REFERENCE!r}" if compare else "no reference key"
        warnings.warn(f"design-file key compare_with_paper is deprecated: write {new} "
                      "instead", FutureWarning, stacklevel=2)
        return LEGACY_REFERENCE if compare else None
    ref = data.get("reference")
    if ref is not None and (not isinstance(ref, str) or ref not in REFERENCES):
        raise InputError(f"reference must be the name of a reproduced paper, one of {known}, "
                         f"got {kind_of(ref)}")
    return ref


def _wheel(w: dict[str, Any]) -> Wheel:
    check_table(w, WHEEL)
    kind = read(w, WHEEL, "kind")
    bodies = []
    for part in ("flywheel", "base"):
        m = read(w, WHEEL, f"{part}_mass_kg")
        inert = read(w, WHEEL, f"{part}_inertia_kg_m2")
        try:
            bodies.append(RigidBody(m, (inert[0], inert[1], inert[2]), name=part))
        except InputError as exc:  # the triangle inequality of the three moments
            raise InputError(f"wheel.{part}_inertia_kg_m2: {exc}") from None
    flywheel, base = bodies
    r1, r2 = read(w, WHEEL, "speed_range_rpm")
    if not r1 < r2:
        raise InputError(f"wheel.speed_range_rpm must be [R1, R2] with R1 < R2, got "
                         f"[{r1:g}, {r2:g}] rpm")
    for r in (r1, r2):
        check_speed_rpm(r, "wheel.speed_range_rpm", kind)
    # Us = mf e with e the flywheel CoM's distance from the spin axis, and mf e^2 <= Ifz
    # (its polar inertia about the axis), so Us <= sqrt(mf Ifz); Ud is a product of
    # inertia, and a positive semi-definite inertia tensor has Ixz^2 <= Ix Iz.
    us_max = math.sqrt(flywheel.mass * flywheel.inertia[2]) * 1e5  # kg m -> g cm
    ud_max = math.sqrt(max(flywheel.inertia[:2]) * flywheel.inertia[2]) * 1e7  # -> g cm^2
    us = read(w, WHEEL, "static_imbalance_g_cm", hi=float(f"{us_max:.4g}"))
    ud = read(w, WHEEL, "dynamic_imbalance_g_cm2", hi=float(f"{ud_max:.4g}"))
    return build(
        "wheel", Wheel, flywheel, base,
        static_imbalance=g_cm(us), dynamic_imbalance=g_cm2(ud),
        static_phase=deg(read(w, WHEEL, "static_imbalance_phase_deg")),
        dynamic_phase=deg(read(w, WHEEL, "dynamic_imbalance_phase_deg")),
        speed_range=(rpm(r1), rpm(r2)), kind=kind,
        bearing=parse_bearing(w["bearing"], flywheel) if "bearing" in w else None,
    )


def _support(s: dict[str, Any]) -> ElasticSupport:
    check_table(s, SUPPORT)
    k = read(s, SUPPORT, "stiffness_N_per_m") + read(s, SUPPORT,
                                                     "rotational_stiffness_N_m_per_rad")
    h_af, h_ao, h_as = (read(s, SUPPORT, f"h_{p}_m") for p in ("AF", "AO", "AS"))
    # S is where the platform's beams act: between the mounting plane O (nothing of the
    # platform lies below it) and the wheel CoM P1 (the wheel sits on the platform).
    if not -h_af <= h_as <= h_ao:
        side = "below the mounting plane O" if h_as > h_ao else "above the wheel CoM"
        raise InputError(
            f"support.h_AS_m = {h_as:g} m puts S {side}: the support point S must lie "
            f"between O and the wheel CoM, -h_AF_m <= h_AS_m <= h_AO_m, i.e. "
            f"{-h_af:g} <= h_AS_m <= {h_ao:g} m")
    heights = {"h_AS": h_as, "h_AF": h_af, "h_AO": h_ao}
    explicit = {"damping_N_s_per_m", "rotational_damping_N_m_s_per_rad"} & set(s)
    if explicit and "damping_beta_s" in s:
        raise InputError("give either support.damping_beta_s or explicit damping, not both")
    if explicit:
        c = read(s, SUPPORT, "damping_N_s_per_m") + read(s, SUPPORT,
                                                         "rotational_damping_N_m_s_per_rad")
        return build("support", ElasticSupport, k, c, **heights)
    beta = read(s, SUPPORT, "damping_beta_s")
    return build(
        "support", ElasticSupport.proportional, k, beta=beta, **heights)
