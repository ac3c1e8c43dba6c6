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
    struts = "rods"                # rods of beam elements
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
from wheeliso.fe.hexapod import Hexapod
from wheeliso.fe.strut_geometry import CircleLayout, CubicLayout
from wheeliso.io.designfile.bounds import MAX_LENGTH_M, MIN_LENGTH_M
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


def _iso(attr: str, scale: float = 1.0) -> Any:
    def write(pd: PlatformDesign) -> Any:
        v = getattr(pd.platform, attr)
        return float(v) * scale if isinstance(v, float) else v
    return write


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
    Key("struts", kind="choice", default="rods", choices=("rods",),
        doc="rods of beam elements (flexure joints, local modes); ideal axial struts "
            "(`Hexapod(struts=\"axial\")`, six dofs) are the Python API's, for K_A",
        write=_iso("struts")),
    Key("elements_per_strut", kind="whole", default=4, lo=1, hi=64,
        why="the rod's local modes converge long before", doc="rods: beam elements per "
        "strut", write=_iso("elements_per_strut")),
    Key("rod_radius_mm", default=0.5, doc="rods: the rod's radius (its bending adds "
        "k (r / L)^2 across the strut)", write=_iso("rod_radius_m", 1e3), **_MM),
)

#: ``isolator = "hexapod"``: written back, since no other key names a hexapod.
_NAMED = replace(ISOLATOR, write=lambda pd: Hexapod.kind, unwritten="")
#: The keys of a hexapod's ``[platform]`` (its name, its own, then the shared ones).
HEXAPOD = Table("platform", (_NAMED, *_ROWS, *MOUNTING),
                doc='a hexapod of six struts (`isolator = "hexapod"`, docs/isolators.md)')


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
    iso = Hexapod(geometry, read(p, HEXAPOD, "strut_stiffness_N_per_m"),
                  damping_N_s_per_m=read(p, HEXAPOD, "strut_damping_N_s_per_m"),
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
