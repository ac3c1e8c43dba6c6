"""The rows of ``[platform]``, one :class:`~wheeliso.io.designfile.schema.Table` per
isolator (docs/input.md, "Keys").

* :data:`MOUNTING` and :data:`ISOLATOR`: the keys every isolator shares (the heights,
  Rayleigh damping, the modal basis, the beam mass, ``isolator``);
* :data:`FOLDED_BEAM`: the paper's template (``layout``, ``n_beams``, ``lh*_m`` ...);
* :data:`GENERAL`: a general platform, the template's keys and ``fold``,
  ``beam_angles_deg``, ``beam``, ``hub_radius_mm`` (:data:`GENERAL_KEYS`); the sub-tables
  ``[platform.fold]``, ``[[platform.beam]]`` and ``[platform.material]`` are read by
  :mod:`wheeliso.io.designfile.fold` (rows of ``kind = "other"`` here);
* :data:`MESH`: a platform read from a Nastran deck (``bdf``).

Each is the ``table`` of its isolator's row (:mod:`wheeliso.io.designfile.isolators`);
read by :mod:`~wheeliso.io.designfile.sections`, :mod:`~wheeliso.io.designfile.fold`
and :mod:`~wheeliso.io.designfile.bdf`; written back by :func:`record` of the rows (each
writer takes the :class:`~wheeliso.spec.PlatformDesign`); listed by docs/make_input.py.
The rows are in the order the resolved design writes the keys.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from wheeliso.fe.folded_beam import LAYOUTS, FoldedBeamPlatform
from wheeliso.fe.material import MATERIALS, STEEL
from wheeliso.io.designfile.bounds import MAX_LENGTH_M, MIN_LENGTH_M, MIN_MODAL_TOLERANCE
from wheeliso.io.designfile.schema import OMIT, Key, Table, default_of, limit
from wheeliso.spec import PlatformDesign

__all__ = ["MOUNTING", "ISOLATOR", "FOLDED_BEAM", "GENERAL", "MESH", "GENERAL_KEYS",
           "LENGTHS", "material_preset_name"]

#: The template's segment lengths (keys ``<name>_m``), in the order it writes them.
LENGTHS = ("lh1", "lv1", "lh2", "lv2", "lh3", "lh4")


def material_preset_name(m: Any) -> str | None:
    """The name of the preset (:data:`wheeliso.fe.material.MATERIALS`) ``m`` is, or None."""
    return next((name for name, preset in MATERIALS.items() if m == preset), None)


def _pd(field: str) -> Any:
    return default_of(PlatformDesign, field)


_TOL = _pd("modal_tolerance")
MOUNTING: tuple[Key, ...] = (
    Key("include_beam_mass", kind="flag", default=_pd("include_beam_mass"),
        doc="the beams' mass in the FE model (the effective-stiffness model has none)",
        write=lambda pd: pd.include_beam_mass),
    Key("h_AF_m", unit="m", default=_pd("h_AF"), lo=0.0, hi=limit("MAX_LENGTH_M"),
        reason="the wheel CoM sits on top of the plate centre A",
        doc="the wheel CoM above the plate centre A", write=lambda pd: float(pd.h_AF)),
    Key("h_AO_m", unit="m", default=_pd("h_AO"), lo=0.0, lo_open=True,
        hi=limit("MAX_LENGTH_M"), rule=">= the depth of the isolator's lowest point below "
        "A (else it passes through the mounting plane)",
        reason="the mounting plane O is below A", doc="A above the mounting-plane centre O",
        write=lambda pd: float(pd.h_AO)),
    Key("rayleigh_alpha_per_s", unit="1/s", default=_pd("rayleigh")[0], lo=0.0,
        hi=limit("MAX_RAYLEIGH_ALPHA_PER_S"), why="zeta = aa / (2 omega) is 1 at 80 Hz",
        rule="`rayleigh_alpha_per_s` x `rayleigh_beta_s` < 1 (every mode has zeta >= "
             "sqrt(aa bb): at 1 every mode is overdamped)",
        doc="mass-proportional damping aa of C = aa M + bb K",
        write=lambda pd: float(pd.rayleigh[0])),
    Key("rayleigh_beta_s", unit="s", default=_pd("rayleigh")[1], lo=0.0,
        hi=limit("MAX_DAMPING_BETA_S"), why="zeta = bb omega / 2 is 1 at 0.3 Hz",
        reason="zeta = beta omega / 2 is already 1 at 0.3 Hz",
        doc="stiffness-proportional damping bb", write=lambda pd: float(pd.rayleigh[1])),
    Key("modal_basis_tolerance", default=_TOL, lo=limit("MIN_MODAL_TOLERANCE"), hi=0.1,
        why="round-off limits the basis error from below",
        allowed=f"{MIN_MODAL_TOLERANCE:.0e}".replace("e-0", "e-") + " .. < 0.1",
        reason="round-off limits the basis error from below; at 0.1 the basis is no "
               "model of the platform",
        doc="the largest relative error of the seven lowest frequencies of the modal "
            "basis against the full FE model", write=lambda pd: float(pd.modal_tolerance)),
)

#: ``platform.isolator``: read by :func:`wheeliso.io.designfile.isolators.parse_isolator`
#: before the isolator's own parser sees the table.
ISOLATOR = Key(
    "isolator", kind="other", default=None, default_doc="from the keys (below)",
    allowed='`"folded_beam"`, `"general"`, `"mesh"` or the name of a registered isolator',
    rule="it must agree with the other keys",
    doc="the isolator the table describes", reason="a registered isolator is chosen by it",
    unwritten="written only by a registered isolator's own writer (the keys say which of "
              "the shipped three)")


def _preset(pd: PlatformDesign) -> str | None:
    iso: Any = pd.platform  # the template's or the general platform's
    return material_preset_name(iso.material)


def _modulus(attr: str) -> Any:
    def write(pd: PlatformDesign) -> Any:
        iso: Any = pd.platform
        return OMIT if _preset(pd) is not None else float(getattr(iso.material, attr))
    return write


_LENGTH: dict[str, Any] = {
    "unit": "m", "lo": limit("MIN_LENGTH_M"), "hi": limit("MAX_LENGTH_M"),
    "reason": "below 1 um a strip is no beam (t^3 underflows); 10 m catches millimetres "
              "typed into a metre key"}
_MODULUS: dict[str, Any] = {"unit": "Pa", "lo": limit("MIN_MODULUS_PA"),
                            "hi": limit("MAX_MODULUS_PA"),
                            "reason": "soft silicone to 10x diamond"}
_MATERIAL_RULE = "not with `material`"


def _length(n: str) -> Key:
    return Key(f"{n}_m", default=default_of(FoldedBeamPlatform, n),
               doc=f"segment length {n} (horizontal lh*, vertical lv*; the layout says which "
                   "is the plate radius)",
               write=lambda pd: float(getattr(pd.platform, n)), **_LENGTH)


_TEMPLATE: tuple[Key, ...] = (
    Key("layout", kind="choice", default=default_of(FoldedBeamPlatform, "layout"),
        choices=tuple(LAYOUTS), doc="the reading of the fold (docs/fe.md)",
        reason="the readings of the paper's fold wheeliso implements",
        write=lambda pd: pd.platform.layout),
    Key("n_beams", kind="whole", default=default_of(FoldedBeamPlatform, "n_beams"),
        lo=limit("MIN_N_BEAMS"), hi=limit("MAX_N_BEAMS"),
        why="Eq. 6 needs three or more equally spaced beams",
        rule="`n_beams` x 5 segments x `elements_per_segment` <= 16384 beam elements "
             "(`MAX_FE_ELEMENTS`)", also=(limit("MAX_FE_ELEMENTS"),),
        reason="Eq. 6 fits a diagonal Ks at one point on the axis: it needs the axisymmetric "
               "lateral stiffness (kx = ky) of three or more equally spaced beams; the "
               "clearance check is quadratic in the beams (clashing strips are refused by it "
               "anyway); the elements: the sparse FE path costs about linear in the dofs, "
               "~98 000 dofs at the bound: the build and K_A within 1 s, the modes 3-12 s "
               "(docs/fe.md)",
        doc="folded beams, equally spaced about z", write=lambda pd: pd.platform.n_beams),
    *(_length(n) for n in LENGTHS),
    Key("strip_width_m", default=default_of(FoldedBeamPlatform, "width"),
        doc="the strip's width b", write=lambda pd: float(pd.platform.width), **_LENGTH),
    Key("strip_thickness_m", default=default_of(FoldedBeamPlatform, "thickness"),
        rule="<= `strip_width_m` (a strip; turn it with layout `strip_turned`)",
        doc="the strip's thickness tb", write=lambda pd: float(pd.platform.thickness),
        **_LENGTH),
    Key("youngs_modulus_Pa", default=STEEL.E, doc="the beams' Young's modulus E",
        rule=_MATERIAL_RULE, write=_modulus("E"), **_MODULUS),
    Key("shear_modulus_Pa", default=STEEL.G, doc="the beams' shear modulus G",
        rule="nu = E/(2G) - 1 in (-1, 0.5], i.e. G >= E/3 (isotropic elasticity); "
             + _MATERIAL_RULE, write=_modulus("G"), **_MODULUS),
    Key("density_kg_m3", unit="kg/m^3", default=STEEL.density, lo=limit("MIN_DENSITY_KG_M3"),
        hi=limit("MAX_DENSITY_KG_M3"), reason="aerogel to 4x osmium", rule=_MATERIAL_RULE,
        doc="the beams' density", write=_modulus("density")),
    Key("elements_per_segment", kind="whole",
        default=default_of(FoldedBeamPlatform, "elements_per_segment"),
        hi=limit("MAX_ELEMENTS_PER_SEGMENT"),
        why="past 32 round-off outgrows the basis check's tolerance",
        reason="the frequencies converge to 1e-6 by 16; past 32 the stiffness's round-off "
               "(condition number ~ elements^4) outgrows the basis check's tolerance "
               "(the direct solves 4.8e-5 off at 32, 1.4e-4 at 48, 4.6e-4 at 64 elements "
               "per segment, every basis 2.1e-4 to 4.6e-4 off at 40 and 64: refused): a "
               "bound of accuracy, not of cost",
        doc="beam elements per segment",
        write=lambda pd: pd.platform.elements_per_segment),
    Key("shear_deformation", kind="flag",
        default=default_of(FoldedBeamPlatform, "shear_deformation"),
        doc="Timoshenko beams (kappa = 5/6); false: Euler-Bernoulli, as the paper",
        write=lambda pd: pd.platform.shear_deformation),
)

_AFTER_MOUNTING: tuple[Key, ...] = (
    Key("width_orientation", kind="choice", default=None, choices=("flat", "fold_plane"),
        default_doc="the layout's", doc="the strip's width across the fold plane "
        "(`\"flat\"`) or in it (`\"fold_plane\"`)",
        write=lambda pd: (OMIT if pd.platform.width_orientation is None
                          else pd.platform.width_orientation)),
    Key("material", kind="other", default=None, default_doc="steel (the modulus and "
        "density keys' defaults)", allowed=f"a preset name ({', '.join(MATERIALS)}) or a "
        "`[platform.material]` table (below)", rule="not with `youngs_modulus_Pa`, "
        "`shear_modulus_Pa`, `density_kg_m3`", doc="the beams' material (written back "
        "as the preset's name, else as the modulus and density keys)",
        write=lambda pd: _preset(pd) or OMIT),
)

FOLDED_BEAM = Table("platform", (*_TEMPLATE, *MOUNTING, *_AFTER_MOUNTING, ISOLATOR),
                    doc='the paper\'s folded-beam template (`isolator = "folded_beam"`): '
                        "the strips, their material and mesh, the heights and the damping")


def _general(name: str) -> Any:
    """The writer of a general key: its value in the general platform's record
    (:func:`wheeliso.io.designfile.fold.general_record`), or left out."""
    def write(pd: PlatformDesign) -> Any:
        from wheeliso.io.designfile.fold import general_record

        iso: Any = pd.platform  # a GeneralPlatform (this row's table is its isolator's)
        return general_record(iso).get(name, OMIT)
    return write


_MM: dict[str, Any] = {"unit": "mm", "lo": MIN_LENGTH_M * 1e3, "hi": MAX_LENGTH_M * 1e3,
                       "also": (limit("MIN_LENGTH_M"), limit("MAX_LENGTH_M"))}
_FOLD_DOC = ("a sub-table `[platform.fold]` (`name`, `[[platform.fold.segment]]` rows), read "
             "by its own parser (`io/designfile/fold.py`; its keys in \"A general platform\")")
_OWN: dict[str, Key] = {k.name: k for k in (
    Key("beam_angles_deg", kind="other", unit="deg", default=None, size=limit("MAX_N_BEAMS"),
        default_doc="`n_beams` equally spaced", allowed="1 .. 32 angles, each in [-360, "
        "360] deg, distinct modulo 360", rule="`n_beams`, if given, equal to its length",
        reason="beams at the same angle are one beam twice",
        doc="one beam per angle, beam 0 first", write=_general("beam_angles_deg")),
    Key("hub_radius_mm", default=None, default_doc="the layout's plate radius",
        reason="as the template's lengths", doc="the rigid hub's radius",
        write=_general("hub_radius_mm"), **_MM),
    Key("fold", kind="other", default=None, default_doc="the fold of `layout` with its "
        "`lh*_m` lengths", allowed=_FOLD_DOC, rule="not with `layout`",
        also=(limit("MAX_FOLD_SEGMENTS"),), reason="the clearance check compares every "
        "pair of segments (1 .. 20 segments per fold)", doc="the common fold of the beams",
        write=_general("fold")),
    Key("beam", kind="other", default=None, default_doc="none", allowed="`[[platform.beam]]` "
        "tables (`index`, `root_height_mm`, a `fold` of its own), read by its own parser "
        "(`io/designfile/fold.py`)", doc="overrides of single beams",
        write=_general("beam")),
)}


def _as_general(k: Key) -> Key:
    """A template row as the general platform writes it: from the general record, as the
    plain strip (section, mesh) or not at all (``n_beams``, the moduli)."""
    if k.name in ("youngs_modulus_Pa", "shear_modulus_Pa", "density_kg_m3"):
        return replace(k, write=None, unwritten="written as `material`")
    if k.name == "n_beams":
        return replace(k, write=None, unwritten="written as `beam_angles_deg`")
    if k.name in ("layout", "material", *(f"{n}_m" for n in LENGTHS)):
        return replace(k, write=_general(k.name))
    if k.name == "width_orientation":
        return replace(k, write=lambda pd: pd.platform.width_orientation)
    return k


def _general_rows() -> tuple[Key, ...]:
    """The general platform's rows in the order it writes them: the section and mesh,
    the mounting, the general keys (the fold, or the layout and its lengths), the rest."""
    t = {k.name: _as_general(k) for k in (*_TEMPLATE, *_AFTER_MOUNTING)}
    h_ao = replace(MOUNTING[2], default_doc="the depth of the lowest point below A "
                   "(required when nothing lies below A)")
    order = ("strip_width_m", "strip_thickness_m", "width_orientation",
             "elements_per_segment", "shear_deformation")
    lengths = tuple(sorted(f"{n}_m" for n in LENGTHS))
    return (*(t[n] for n in order), *MOUNTING[:2], h_ao, *MOUNTING[3:],
            _OWN["beam_angles_deg"], _OWN["hub_radius_mm"], t["material"], _OWN["fold"],
            t["layout"], *(t[n] for n in lengths), _OWN["beam"], t["n_beams"],
            t["youngs_modulus_Pa"], t["shear_modulus_Pa"], t["density_kg_m3"], ISOLATOR)


GENERAL = Table("platform", _general_rows(),
                doc='a general platform (`isolator = "general"`): any of `fold`, '
                    "`beam_angles_deg`, `beam`, `hub_radius_mm`; the template's keys fill "
                    "in what these leave out")

#: ``[platform]`` keys that make the platform a general one.
GENERAL_KEYS = frozenset(_OWN)

MESH = Table("platform", (
    Key("bdf", kind="other", allowed="the path of a Nastran deck, relative to the design "
        "file", doc="the deck that gives the mesh, sections, material, plate and clamps "
        "(and `h_AF_m`: its wheel node's height)", reason="the deck gives the geometry",
        write=lambda pd: pd.platform.path),
    MOUNTING[0], MOUNTING[2],
    # the deck's Rayleigh pair is not checked against overdamping on reading (the run
    # refuses a model whose every mode is overdamped)
    replace(MOUNTING[3], rule=""), *MOUNTING[4:], ISOLATOR,
), doc='a platform read from a Nastran deck (`isolator = "mesh"`, "A platform from a Nastran '
       'deck" below)')
