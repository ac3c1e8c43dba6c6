"""The general-platform keys of ``[platform]``: ``[platform.fold]``, ``beam_angles_deg``,
``[[platform.beam]]``, ``hub_radius_mm`` and ``material`` (docs/input.md).

``parse_general_platform`` reads them into a :class:`~wheeliso.fe.fold.GeneralPlatform`
(parse only: the geometry checks of :mod:`wheeliso.fe.fold_checks` run in its
constructor); ``general_record`` writes one back as the same keys (the design as
resolved, :mod:`wheeliso.io.designfile.provenance`).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from wheeliso.errors import InputError, quoted
from wheeliso.fe.fold import DIRECTIONS, Beam, Fold, GeneralPlatform, Segment
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.material import MATERIALS, Material, material_preset
from wheeliso.fe.section import RectangularSection
from wheeliso.io.designfile.bounds import (
    MAX_DENSITY_KG_M3,
    MAX_FE_ELEMENTS,
    MAX_FOLD_SEGMENTS,
    MAX_LENGTH_M,
    MAX_MODULUS_PA,
    MAX_N_BEAMS,
    MAX_NAME_LENGTH,
    MIN_DENSITY_KG_M3,
    MIN_LENGTH_M,
    MIN_MODULUS_PA,
)
from wheeliso.io.designfile.schema import read
from wheeliso.io.designfile.schema_platform import GENERAL, GENERAL_KEYS, material_preset_name
from wheeliso.io.designfile.values import (
    build,
    check_keys,
    check_label,
    kind_of,
    read_number,
    read_positive,
)
from wheeliso.user_text import md_text

__all__ = ["GENERAL_KEYS", "parse_general_platform", "read_material", "general_record",
           "default_h_AO", "control_segments", "general_platform_summary",
           "general_platform_markdown"]

_FOLD = {"name", "segment"}
_SEGMENT = {"direction", "length_mm", "width_mm", "thickness_mm", "material"}
_BEAM = {"index", "root_height_mm", "fold"}
_MATERIAL = {"name", "youngs_modulus_Pa", "shear_modulus_Pa", "poisson_ratio", "density_kg_m3"}
_MM: dict[str, Any] = {"lo": MIN_LENGTH_M * 1e3, "hi": MAX_LENGTH_M * 1e3, "unit": "mm"}


def read_material(value: Any, where: str) -> Material:
    """A preset name (``"titanium"``) or a table of E, G or nu, density."""
    if isinstance(value, str):
        if value not in MATERIALS:  # quoted short: a design file's string may be 4 kB
            raise InputError(f"{where} = {quoted(value)} is not a material preset; allowed: "
                             f"{', '.join(MATERIALS)} (or a table with youngs_modulus_Pa, "
                             "shear_modulus_Pa or poisson_ratio, density_kg_m3)")
        return material_preset(value, where)
    if not isinstance(value, dict):
        raise InputError(f"{where} must be a preset name ({', '.join(MATERIALS)}) or a table, "
                         f"got {kind_of(value)}")
    check_keys(value, _MATERIAL, f"{where}.")
    modulus: dict[str, Any] = {"lo": MIN_MODULUS_PA, "hi": MAX_MODULUS_PA, "unit": "Pa"}
    e_mod = read_positive(value, "youngs_modulus_Pa", where, None, **modulus)
    if ("shear_modulus_Pa" in value) == ("poisson_ratio" in value):
        raise InputError(f"{where} needs exactly one of shear_modulus_Pa and poisson_ratio")
    if "poisson_ratio" in value:
        nu = read_number(value, "poisson_ratio", where, lo=-1.0, hi=0.5, lo_open=True,
                         why="an isotropic material")
        g_mod = e_mod / (2.0 * (1.0 + nu))
    else:
        g_mod = read_positive(value, "shear_modulus_Pa", where, None, **modulus)
    density = read_positive(value, "density_kg_m3", where, None, lo=MIN_DENSITY_KG_M3,
                            hi=MAX_DENSITY_KG_M3, unit="kg/m^3")
    name = check_label(value.get("name", "custom"), f"{where}.name", MAX_NAME_LENGTH)
    return build(where, Material, e_mod, g_mod, density, name=name)


def _segment(t: Any, where: str) -> Segment:
    if not isinstance(t, dict):
        raise InputError(f"{where} must be a table, got {kind_of(t)}")
    check_keys(t, _SEGMENT, f"{where}.")
    if "direction" not in t:
        raise InputError(f"missing key {where}.direction ({', '.join(DIRECTIONS)} or "
                         "[radial, vertical])")
    d = t["direction"]
    if isinstance(d, list):
        if len(d) != 2 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                  for v in d):
            raise InputError(f"{where}.direction must be two numbers [radial, vertical], got "
                             f"{quoted(d)}")
        d = (float(d[0]), float(d[1]))
    elif d not in DIRECTIONS:
        raise InputError(f"{where}.direction must be one of {', '.join(DIRECTIONS)} or "
                         f"[radial, vertical], got {kind_of(d)}")
    length = read_positive(t, "length_mm", where, None, **_MM) * 1e-3
    section = None
    if "width_mm" in t or "thickness_mm" in t:
        if not ("width_mm" in t and "thickness_mm" in t):
            raise InputError(f"{where} needs both width_mm and thickness_mm for its own section")
        section = RectangularSection(read_positive(t, "width_mm", where, None, **_MM) * 1e-3,
                                     read_positive(t, "thickness_mm", where, None, **_MM) * 1e-3)
    material = read_material(t["material"], f"{where}.material") if "material" in t else None
    return build(where, Segment, d, length, section, material)


def _fold(t: Any, where: str) -> Fold:
    if not isinstance(t, dict):
        raise InputError(f"{where} must be a table, got {kind_of(t)}")
    check_keys(t, _FOLD, f"{where}.")
    segs = t.get("segment")
    if not isinstance(segs, list) or not segs:
        raise InputError(f"{where} needs at least one [[{where}.segment]] table")
    if len(segs) > MAX_FOLD_SEGMENTS:
        raise InputError(f"{where} has {len(segs)} segments; at most {MAX_FOLD_SEGMENTS} (every "
                         "pair of segments is checked for clearance)")
    name = check_label(t.get("name", "custom"), f"{where}.name", MAX_NAME_LENGTH)
    return Fold(tuple(_segment(s, f"{where}.segment[{i + 1}]") for i, s in enumerate(segs)),
                name=name)


def _angles(p: dict[str, Any], n_default: int) -> list[float]:
    if "beam_angles_deg" not in p:
        return [360.0 * k / n_default for k in range(n_default)]
    a = p["beam_angles_deg"]
    if (not isinstance(a, list) or not 1 <= len(a) <= MAX_N_BEAMS
            or not all(isinstance(v, int | float) and not isinstance(v, bool)
                       and math.isfinite(v) and -360.0 <= v <= 360.0 for v in a)):
        raise InputError(f"platform.beam_angles_deg must be a list of 1 to {MAX_N_BEAMS} "
                         f"angles in [-360, 360] deg, got {quoted(a, 80)}")
    if "n_beams" in p and p["n_beams"] != len(a):
        raise InputError(f"platform.n_beams = {quoted(p['n_beams'])} but platform.beam_angles_deg "
                         f"lists {len(a)} angles; give one of them")
    return [float(v) for v in a]


def _overrides(p: dict[str, Any], n: int) -> dict[int, dict[str, Any]]:
    beams = p.get("beam", [])
    if not isinstance(beams, list):
        raise InputError(f"platform.beam must be [[platform.beam]] tables, got {kind_of(beams)}")
    out: dict[int, dict[str, Any]] = {}
    for i, b in enumerate(beams):
        where = f"platform.beam[{i + 1}]"
        if not isinstance(b, dict):
            raise InputError(f"{where} must be a table, got {kind_of(b)}")
        check_keys(b, _BEAM, f"{where}.")
        k = b.get("index")
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < n:
            raise InputError(f"{where}.index must be a beam index in [0, {n - 1}] (the order "
                             f"of platform.beam_angles_deg), got {kind_of(k)}")
        if k in out:
            raise InputError(f"{where}.index = {k}: beam {k} is overridden twice")
        out[k] = b
    return out


def parse_general_platform(p: dict[str, Any], template: FoldedBeamPlatform) -> GeneralPlatform:
    """The general platform of ``[platform]`` ``p``; ``template`` holds the section,
    material, mesh density and the preset fold (``layout``, ``lh*_m``) used where the
    general keys leave them out."""
    angles = _angles(p, template.n_beams)
    common = _fold(p["fold"], "platform.fold") if "fold" in p else template.general.beams[0].fold
    if "fold" in p and "layout" in p:
        raise InputError("platform.layout and [platform.fold] both give the fold; give one")
    hub_mm = read(p, GENERAL, "hub_radius_mm")  # the row's: None when absent
    hub = hub_mm * 1e-3 if hub_mm is not None else template.plate_radius
    over = _overrides(p, len(angles))
    beams = []
    for k, deg in enumerate(angles):
        b = over.get(k, {})
        where = f"platform.beam[index = {k}]"
        fold = _fold(b["fold"], f"{where}.fold") if "fold" in b else common
        root = read_number(b, "root_height_mm", where, 0.0, lo=-MAX_LENGTH_M * 1e3,
                           hi=MAX_LENGTH_M * 1e3, unit="mm") * 1e-3
        beams.append(Beam(math.radians(deg), fold, root))
    n_elem = sum(len(b.fold.segments) for b in beams) * template.elements_per_segment
    if n_elem > MAX_FE_ELEMENTS:
        raise InputError(
            f"platform: {len(beams)} beams with their segments x platform.elements_per_segment"
            f" = {template.elements_per_segment} give {n_elem} beam elements; at most "
            f"{MAX_FE_ELEMENTS} (the cost of the sparse FE model grows with its dofs)")
    return build("platform", GeneralPlatform, tuple(beams), hub, width=template.width,
                 thickness=template.thickness, material=template.material,
                 width_orientation=template.width_rule,
                 elements_per_segment=template.elements_per_segment,
                 shear_deformation=template.shear_deformation, layout=common.name)


def with_material(p: dict[str, Any], template: FoldedBeamPlatform) -> FoldedBeamPlatform:
    """``template`` with ``platform.material`` (a preset or a table) when given."""
    if "material" not in p:
        return template
    clash = {"youngs_modulus_Pa", "shear_modulus_Pa", "density_kg_m3"} & set(p)
    if clash:
        raise InputError(f"platform.material and platform.{sorted(clash)[0]} both give the "
                         "material; give one")
    return replace(template, material=read_material(p["material"], "platform.material"))


def default_h_AO(p: dict[str, Any], geometry: GeneralPlatform) -> float:
    """O from the geometry: on the axis in the plane of the platform's lowest point (the
    clamps of straight legs), unless ``h_AO_m`` is given."""
    depth = -geometry.lowest_z()
    if "h_AO_m" not in p and depth <= 0.0:
        raise InputError(
            f"platform: the lowest point of the folds is {-depth * 1e3:g} mm above A, so the "
            "mounting plane O cannot be found from the geometry; give platform.h_AO_m")
    return depth


def _u(x: float) -> float:
    return float(f"{float(x):.15g}")


def _material_record(m: Material) -> str | dict[str, Any]:
    name = material_preset_name(m)
    if name is not None:
        return name
    return {"name": m.name, "youngs_modulus_Pa": m.E, "shear_modulus_Pa": m.G,
            "density_kg_m3": m.density}


def _fold_record(f: Fold) -> dict[str, Any]:
    segs = []
    for s in f.segments:
        d = s.direction if isinstance(s.direction, str) else list(s.direction)
        row: dict[str, Any] = {"direction": d, "length_mm": _u(s.length * 1e3)}
        if s.section is not None:
            row["width_mm"] = _u(s.section.width * 1e3)
            row["thickness_mm"] = _u(s.section.thickness * 1e3)
        if s.material is not None:
            row["material"] = _material_record(s.material)
        segs.append(row)
    return {"name": f.name, "segment": segs}


def _preset_record(g: GeneralPlatform, fold: Fold) -> dict[str, Any] | None:
    """``layout`` and the ``lh*_m`` lengths when ``fold`` is a template layout's fold
    (its name, path and lengths; no segment of its own section or material), else None."""
    from wheeliso.fe.folded_beam import LAYOUTS

    lay = LAYOUTS.get(fold.name)
    if lay is None or len(lay.path) != len(fold.segments) or any(
            s.section is not None or s.material is not None or s.direction != d
            for s, (_, d) in zip(fold.segments, lay.path, strict=True)):
        return None
    lengths = {n: s.length for s, (n, _) in zip(fold.segments, lay.path, strict=True)}
    implied = lengths.setdefault(lay.plate_radius, g.hub_radius) == g.hub_radius
    return {"layout": fold.name, **{f"{n}_m": float(v) for n, v in sorted(lengths.items())},
            "hub_implied": implied}


def general_record(g: GeneralPlatform) -> dict[str, Any]:
    """The general keys of ``g`` (to merge into the ``[platform]`` record)."""
    common = g.beams[0].fold
    over = []
    for k, b in enumerate(g.beams):
        row: dict[str, Any] = {"index": k}
        if b.fold != common:
            row["fold"] = _fold_record(b.fold)
        if b.root_height != 0.0:
            row["root_height_mm"] = _u(b.root_height * 1e3)
        if len(row) > 1:
            over.append(row)
    out: dict[str, Any] = {
        "beam_angles_deg": [_u(math.degrees(b.angle)) for b in g.beams],
        "hub_radius_mm": _u(g.hub_radius * 1e3), "material": _material_record(g.material)}
    preset = _preset_record(g, common)
    if preset is None:
        out["fold"] = _fold_record(common)
    else:
        if preset.pop("hub_implied"):  # the layout's plate radius: no hub key
            del out["hub_radius_mm"]
        out.update(preset)
    if over:
        out["beam"] = over
    return out


def control_segments(c: dict[str, Any], platform: GeneralPlatform) -> tuple[int, ...]:
    """``control.laminated_segments`` of a general platform (segment numbers from 1 in
    each beam's fold; default: the segments vertical in every fold): the ``"general"``
    row's hook (io/designfile/isolators.py; the template's are read in sections.py)."""
    from wheeliso.io.designfile.values import read_ints

    hi = max(platform.segment_counts())
    if "laminated_segments" in c:
        return read_ints(c, "laminated_segments", "control", [], 1, hi,
                         "segment numbers, from 1 along each beam's fold")
    vertical = platform.vertical_segments()
    if not vertical:
        raise InputError(
            "control.laminated_segments: the platform's folds have no vertical segment in "
            f"common (the default to laminate); name segments 1..{hi} to laminate")
    return vertical


def general_platform_summary(geo: GeneralPlatform) -> dict[str, Any]:
    """``summary.json`` fields of a general platform (the ``"general"`` row's, after
    the template's): beam angles [deg], hub radius [m], segments per beam, materials."""
    return {"beam_angles_deg": [_u(math.degrees(b.angle)) for b in geo.beams],
            "hub_radius_m": geo.hub_radius, "segments_per_beam": list(geo.segment_counts()),
            "materials": [m.name for m in geo.materials()]}


def general_platform_markdown(p: dict[str, Any]) -> str:
    """The summary line's fragment of those fields ("" without them)."""
    if "beam_angles_deg" not in p:
        return ""
    angles = ", ".join(f"{a:g}" for a in p["beam_angles_deg"])
    return (f"; beams at {angles} deg ({'/'.join(map(str, p['segments_per_beam']))} "
            f"segments), hub radius {p['hub_radius_m'] * 1e3:.4g} mm, material "
            f"{' and '.join(md_text(str(m)) for m in p['materials'])}")
