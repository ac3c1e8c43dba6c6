"""``[platform] isolator = "hexapod"``: a plate on six struts (docs/isolators.md).

.. code-block:: toml

    [platform]
    isolator = "hexapod"
    layout = "cubic"               # or "joint_circles"
    cube_edge_mm = 120.0           # cubic: the cube's edge, the struts' length,
    strut_length_mm = 100.0        #   the cube centre's depth below A
    cube_centre_depth_mm = 35.0
    strut_stiffness_N_per_m = 2.0e5
    strut_damping_N_s_per_m = 0.0  # axial viscous damping of each strut
    strut_mass_kg = 0.005
    struts = "rods"                # rods of beam elements, or "axial" (ideal struts)
    strut_damping = "none"         # or "viscous", "three_parameter" (with
                                   # strut_K_B_N_per_m, strut_C_A_N_s_per_m), "material"
                                   # (with a [platform.material], as a mount set's)
    joint_rotational_stiffness_N_m_per_rad = 0.0  # axial struts: flexure joints'
    joint_torsional_stiffness_N_m_per_rad = 0.0   #   bending, torsion (0: pinned)
    h_AO_m = 0.065                 # below the base joints

The keys are the rows of :data:`HEXAPOD` (the parser reads by them, the resolved design
writes by them, docs/input.md lists them); the row of the isolator registry is
:data:`HEXAPOD_FORMAT`. Reading never solves anything.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso.errors import InputError
from wheeliso.fe.hexapod import MAX_JOINT_STIFFNESS_N_M_PER_RAD, Hexapod
from wheeliso.fe.strut_geometry import CircleLayout, CubicLayout
from wheeliso.fe.three_parameter import ThreeParameterStrut
from wheeliso.io.designfile.bounds import MAX_LENGTH_M, MIN_LENGTH_M
from wheeliso.io.designfile.moduli import material_written, parse_material
from wheeliso.io.designfile.schema import OMIT, Key, Table, check_table, limit, read, record
from wheeliso.io.designfile.schema_platform import ISOLATOR, MOUNTING
from wheeliso.spec import PlatformDesign

if TYPE_CHECKING:
    from wheeliso.wheel import Wheel

__all__ = ["HEXAPOD", "parse_hexapod", "hexapod_record"]

_MM: dict[str, Any] = {"unit": "mm", "lo": MIN_LENGTH_M * 1e3, "hi": MAX_LENGTH_M * 1e3,
                       "also": (limit("MIN_LENGTH_M"), limit("MAX_LENGTH_M"))}
_CUBIC = ("cube_edge_mm", "strut_length_mm", "cube_centre_depth_mm")
_CIRCLES = ("base_radius_mm", "top_radius_mm", "base_depth_mm", "top_depth_mm",
            "base_pair_angle_deg", "top_pair_angle_deg")


def _layout(attr: str, which: type, scale: float = 1e3) -> Any:
    def write(pd: PlatformDesign) -> Any:
        g = pd.platform.geometry  # type: ignore[attr-defined]
        return float(getattr(g, attr)) * scale if isinstance(g, which) else OMIT
    return write


#: ``platform.strut_damping``: the damping models of a strut.
DAMPING = ("none", "viscous", "three_parameter", "material")


def _damping_model(pd: PlatformDesign) -> str:
    iso: Any = pd.platform
    if iso.three_parameter is not None:
        return "three_parameter"
    if iso.material is not None:
        return "material"
    return "viscous" if iso.damping_N_s_per_m > 0 else "none"


def _tp(attr: str) -> Any:
    def write(pd: PlatformDesign) -> Any:
        tp = pd.platform.three_parameter  # type: ignore[attr-defined]
        return OMIT if tp is None else float(getattr(tp, attr))
    return write


def _material(pd: PlatformDesign) -> Any:
    mat = pd.platform.material  # type: ignore[attr-defined]
    return OMIT if mat is None else material_written(mat)


def _iso(attr: str, scale: float = 1.0) -> Any:
    def write(pd: PlatformDesign) -> Any:
        v = getattr(pd.platform, attr)
        return float(v) * scale if isinstance(v, float) else v
    return write


def _rods(write: Any) -> Any:
    """A rod's key: written for rods, left out for axial struts (which refuse it)."""
    return lambda pd: OMIT if pd.platform.struts == "axial" else write(pd)


#: The keys only a rod of beam elements reads (refused beside ``struts = "axial"``).
_ROD_KEYS = ("elements_per_strut", "rod_radius_mm")


_ROWS: tuple[Key, ...] = (
    Key("layout", kind="choice", default="cubic", choices=("cubic", "joint_circles"),
        doc="the struts' layout: six edges of a cube, or joint pairs on two circles",
        write=lambda pd: "cubic" if isinstance(pd.platform.geometry, CubicLayout)
        else "joint_circles"),
    Key("cube_edge_mm", default=120.0, doc="cubic: the cube's edge (sets the rocking "
        "stiffness k L^2 / 2)", write=_layout("edge_m", CubicLayout), **_MM),
    Key("strut_length_mm", default=100.0, doc="cubic: each strut, the middle of an edge "
        "(shorter than the edge)", write=_layout("strut_length_m", CubicLayout), **_MM),
    Key("cube_centre_depth_mm", default=35.0, doc="cubic: the cube centre below A (where "
        "the stiffness decouples)", write=_layout("centre_depth_m", CubicLayout),
        **{**_MM, "lo": 0.0}),
    Key("base_radius_mm", default=100.0, doc="joint circles: the base joints' circle",
        write=_layout("base_radius_m", CircleLayout), **_MM),
    Key("top_radius_mm", default=70.0, doc="joint circles: the plate joints' circle",
        write=_layout("top_radius_m", CircleLayout), **_MM),
    Key("base_depth_mm", default=90.0, doc="joint circles: the base joints below A",
        write=_layout("base_depth_m", CircleLayout), **_MM),
    Key("top_depth_mm", default=0.0, doc="joint circles: the plate joints below A",
        write=_layout("top_depth_m", CircleLayout), **{**_MM, "lo": 0.0}),
    Key("base_pair_angle_deg", unit="deg", default=20.0, lo=0.0, hi=119.0,
        why="a pair within its third of the circle", doc="joint circles: the angle "
        "between the two joints of a base pair",
        write=_layout("base_pair_angle_deg", CircleLayout, 1.0)),
    Key("top_pair_angle_deg", unit="deg", default=40.0, lo=0.0, hi=119.0,
        why="a pair within its third of the circle", doc="joint circles: the angle "
        "between the two joints of a plate pair",
        write=_layout("top_pair_angle_deg", CircleLayout, 1.0)),
    Key("strut_stiffness_N_per_m", unit="N/m", default=2.0e5, lo=1.0, hi=1e12,
        why="as the support's stiffness", doc="each strut's axial stiffness k",
        write=_iso("stiffness_N_per_m")),
    Key("strut_damping_N_s_per_m", unit="N s/m", default=0.0, lo=0.0, hi=1e9,
        why="as the support's damping", doc="each strut's axial viscous damping",
        write=_iso("damping_N_s_per_m")),
    Key("strut_mass_kg", unit="kg", default=0.005, lo=0.0, hi=100.0,
        why="a strut, lighter than any wheel", doc="each strut's mass (along a rod, at "
        "the ends of an axial strut)", write=_iso("strut_mass_kg")),
    Key("struts", kind="choice", default="rods", choices=("rods", "axial"),
        doc="rods of beam elements (flexure joints, local modes), or ideal axial struts "
            "(six dofs; the damping models need them)", write=_iso("struts")),
    Key("strut_damping", kind="choice", default=None, choices=DAMPING,
        default_doc="from the keys: `material`, `strut_K_B_N_per_m`, "
                    "`strut_damping_N_s_per_m` > 0, else none",
        rule="three_parameter and material need `struts = \"axial\"`; none takes no "
             "viscous damping", doc="each strut's damping: none, a viscous damper, the "
             "three-parameter strut (K_A = `strut_stiffness_N_per_m` beside K_B in series "
             "with C_A), or a viscoelastic material", write=_damping_model),
    Key("strut_K_B_N_per_m", unit="N/m", default=None, lo=1.0, hi=1e12,
        default_doc="required by three_parameter", rule="three_parameter only",
        why="as the support's stiffness", doc="three_parameter: the spring K_B in series "
        "with the damper", write=_tp("K_B")),
    Key("strut_C_A_N_s_per_m", unit="N s/m", default=None, lo=0.0, lo_open=True, hi=1e9,
        default_doc="required by three_parameter", rule="three_parameter only",
        why="as the support's damping", doc="three_parameter: the damper C_A (optimal: "
        "docs/isolators.md)", write=_tp("C_A")),
    Key("material", kind="other", default=None, default_doc="none",
        allowed="a `[platform.material]` table (the rows below the mount set's)",
        rule="material only", doc="material: the modulus each strut's stiffness follows "
        "(`strut_stiffness_N_per_m` at its reference)", write=_material),
    Key("joint_rotational_stiffness_N_m_per_rad", unit="N m/rad", default=0.0, lo=0.0,
        hi=MAX_JOINT_STIFFNESS_N_M_PER_RAD, why="far above any flexure joint",
        rule="axial struts only (a rod's joints are welded)", doc="each strut's flexure "
        "joints: the bending stiffness k_r of each joint (base and plate) about both axes "
        "across the strut (0: pinned; docs/isolators.md, \"Flexure joints\")",
        write=_iso("joint_rotational_stiffness_N_m_per_rad")),
    Key("joint_torsional_stiffness_N_m_per_rad", unit="N m/rad", default=0.0, lo=0.0,
        hi=MAX_JOINT_STIFFNESS_N_M_PER_RAD, why="far above any flexure joint",
        rule="axial struts only", doc="each strut's flexure joints: the torsional "
        "stiffness k_t of each joint about the strut (the two in series: k_t / 2)",
        write=_iso("joint_torsional_stiffness_N_m_per_rad")),
    Key("elements_per_strut", kind="whole", default=4, lo=1, hi=64,
        why="the rod's local modes converge long before", rule="rods only (an axial "
        "strut has no mesh)", doc="rods: beam elements per strut",
        write=_rods(_iso("elements_per_strut"))),
    Key("rod_radius_mm", default=0.5, rule="rods only", doc="rods: the rod's radius (its "
        "bending adds k (r / L)^2 across the strut)",
        write=_rods(_iso("rod_radius_m", 1e3)), **_MM),
)

#: ``isolator = "hexapod"``: written back, since no other key names a hexapod.
_NAMED = replace(ISOLATOR, write=lambda pd: Hexapod.kind, unwritten="")
#: The keys of a hexapod's ``[platform]`` (its name, its own, then the shared ones).
HEXAPOD = Table("platform", (_NAMED, *_ROWS, *MOUNTING),
                doc='a hexapod of six struts (`isolator = "hexapod"`, docs/isolators.md)')


_MODEL_KEYS = {"three_parameter": ("strut_K_B_N_per_m", "strut_C_A_N_s_per_m"),
               "material": ("material",)}


def _damping(p: dict[str, Any], k_a: float, folder: Path | None) -> dict[str, Any]:
    """The Hexapod keywords of the struts' damping model (``platform.strut_damping``)."""
    given = {m for m, keys in _MODEL_KEYS.items() if any(k in p for k in keys)}
    c = read(p, HEXAPOD, "strut_damping_N_s_per_m")
    model = read(p, HEXAPOD, "strut_damping") or (
        next(iter(given)) if len(given) == 1 else "viscous" if c > 0 else "none")
    stray = [k for m, keys in _MODEL_KEYS.items() if m != model for k in keys if k in p]
    if stray:
        raise InputError(f"platform.{stray[0]} is a key of another damping model; with "
                         f"platform.strut_damping = {model!r} give "
                         f"{', '.join(_MODEL_KEYS.get(model, ('strut_damping_N_s_per_m',)))}")
    if model == "none" and c > 0:
        raise InputError(f"platform.strut_damping_N_s_per_m = {c:g} N s/m with "
                         "platform.strut_damping = 'none'; give 'viscous' or drop it")
    out: dict[str, Any] = {"damping_N_s_per_m": c}
    if model in _MODEL_KEYS:
        struts = read(p, HEXAPOD, "struts")
        if struts != "axial":
            raise InputError(f"platform.strut_damping = {model!r} needs platform.struts = "
                             f"\"axial\" (ideal struts), got {struts!r}: a rod of beam "
                             "elements carries no damper")
        missing = [k for k in _MODEL_KEYS[model] if k not in p]
        if missing:
            raise InputError(f"missing key platform.{missing[0]} (platform.strut_damping = "
                             f"{model!r} needs {', '.join(_MODEL_KEYS[model])})")
    if model == "three_parameter":
        out["three_parameter"] = ThreeParameterStrut(
            k_a, read(p, HEXAPOD, "strut_K_B_N_per_m"), read(p, HEXAPOD, "strut_C_A_N_s_per_m"))
    if model == "material":
        out["material"] = parse_material(p["material"], folder, "strut material")
    return out


_JOINT_KEYS = ("joint_rotational_stiffness_N_m_per_rad", "joint_torsional_stiffness_N_m_per_rad")


def _joints(p: dict[str, Any]) -> dict[str, Any]:
    """The Hexapod keywords of the struts' flexure joints; refused on rods (welded)."""
    out = {k: read(p, HEXAPOD, k) for k in _JOINT_KEYS}
    struts = read(p, HEXAPOD, "struts")
    for k, v in out.items():
        if v > 0.0 and struts != "axial":
            raise InputError(f"platform.{k} = {v:g} N m/rad needs platform.struts = "
                             f"\"axial\", got {struts!r}: a rod's joints are welded (its "
                             "bending is the rod's own)")
    return out


def _rod_keys(p: dict[str, Any]) -> None:
    """Refuse a rod's key beside axial struts: it would be read and have no effect."""
    struts = read(p, HEXAPOD, "struts")
    given = [k for k in _ROD_KEYS if k in p]
    if struts == "axial" and given:
        value = read(p, HEXAPOD, given[0])  # checked first: its kind and range
        unit = HEXAPOD[given[0]].unit
        raise InputError(f"platform.{given[0]} = {value:g}{' ' + unit if unit else ''} "
                         "needs platform.struts = "
                         "\"rods\", got 'axial': an ideal strut has no beam elements "
                         "(drop the key)")


def parse_hexapod(p: dict[str, Any], folder: Path | None = None,
                  wheel: Wheel | None = None) -> PlatformDesign:
    """The :class:`~wheeliso.spec.PlatformDesign` of a hexapod ``[platform]`` table."""
    check_table(p, HEXAPOD)
    layout = read(p, HEXAPOD, "layout")
    other = _CIRCLES if layout == "cubic" else _CUBIC
    stray = [k for k in other if k in p]
    if stray:
        raise InputError(f"platform.{stray[0]} is a key of the other layout; with layout = "
                         f"{layout!r} give {', '.join(_CUBIC if layout == 'cubic' else _CIRCLES)}")
    mm = {k: read(p, HEXAPOD, k) * 1e-3 for k in (*_CUBIC, *_CIRCLES) if k.endswith("_mm")}
    if layout == "cubic" and not mm["strut_length_mm"] < mm["cube_edge_mm"]:
        raise InputError(f"platform.strut_length_mm = {mm['strut_length_mm'] * 1e3:g} mm must "
                         f"be shorter than platform.cube_edge_mm = "
                         f"{mm['cube_edge_mm'] * 1e3:g} mm (the middle of each edge)")
    geometry: Any = (CubicLayout(mm["cube_edge_mm"], mm["strut_length_mm"],
                                 mm["cube_centre_depth_mm"]) if layout == "cubic" else
                     CircleLayout(mm["base_radius_mm"], mm["top_radius_mm"],
                                  mm["base_depth_mm"], mm["top_depth_mm"],
                                  read(p, HEXAPOD, "base_pair_angle_deg"),
                                  read(p, HEXAPOD, "top_pair_angle_deg")))
    k_a = read(p, HEXAPOD, "strut_stiffness_N_per_m")
    _rod_keys(p)
    iso = Hexapod(geometry, k_a, **_damping(p, k_a, folder), **_joints(p),
                  strut_mass_kg=read(p, HEXAPOD, "strut_mass_kg"),
                  struts=read(p, HEXAPOD, "struts"),
                  elements_per_strut=read(p, HEXAPOD, "elements_per_strut"),
                  rod_radius_m=read(p, HEXAPOD, "rod_radius_mm") * 1e-3)
    h_ao = read(p, HEXAPOD, "h_AO_m")
    if h_ao < -iso.lowest_z():
        raise InputError(f"platform.h_AO_m = {h_ao:g} m puts the mounting plane O above the "
                         f"struts' base joints ({-iso.lowest_z():.4g} m below A)")
    alpha, beta = read(p, HEXAPOD, "rayleigh_alpha_per_s"), read(p, HEXAPOD, "rayleigh_beta_s")
    return PlatformDesign(iso, h_AF=read(p, HEXAPOD, "h_AF_m"), h_AO=h_ao,
                          rayleigh=(alpha, beta),
                          include_beam_mass=read(p, HEXAPOD, "include_beam_mass"),
                          modal_tolerance=read(p, HEXAPOD, "modal_basis_tolerance"))


def hexapod_record(pd: PlatformDesign) -> dict[str, Any]:
    """The resolved ``[platform]`` of a hexapod: ``isolator = "hexapod"`` and its rows."""
    return record(HEXAPOD, pd)
