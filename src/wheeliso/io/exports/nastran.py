"""Nastran bulk data out: a ``[platform]`` design as a free-field SOL 103 deck.

``wheeliso export DESIGN --bdf platform.bdf`` writes the FE model of the platform and
the rigid wheel on it as a deck that runs in a SOL 103 (real eigenvalue) analysis without
edits. wheeliso writes the few cards itself (no pyNastran in the main install; pyNastran
reads the deck back in a separate test environment, see ``docs/fe.md``, "Nastran").

Cards (SI units: m, kg, s, N, Pa; every id below is the deck's):

========  =================================================================================
GRID      every mesh node, id = wheeliso's node label (node 1 = the wheel CoM), basic frame
CBAR      every beam element (id 1..ne), orientation vector = the element's reference
          vector (the strip's width direction, local y: plane 1 is the width plane)
PBAR      one per distinct section: ``A``, ``I1 = I_z`` (bending in the width plane),
          ``I2 = I_y``, ``J``; ``K1 = K2 = 5/6`` with ``shear_deformation`` (Timoshenko),
          blank (no shear flexibility, Euler-Bernoulli) otherwise
MAT1      the platform material: ``E``, ``G``, ``nu = E/(2G) - 1``, ``RHO`` (0 when the
          design has massless beams)
RBE2      the rigid plate: independent grid = the wheel node, dependent = the plate nodes,
          all six dofs
CONM2     the wheel's mass and inertia (Ix, Iy, Iz about its CoM) at the wheel node
SPC1      the clamped base nodes, dofs 123456 (set 1)
EIGRL     the first 20 modes (set 10), Lanczos
PARAM     ``COUPMASS 1``: consistent (coupled) element mass, as wheeliso's
========  =================================================================================

What the deck does not carry (SOL 103 is undamped and at rest): the Rayleigh damping,
the gyroscopic coupling of the spinning flywheel and the output point O. wheeliso's beam
mass holds the torsional rotary inertia ``rho Ip L / 3``; a solver's CBAR mass may not
(check its element manual), so torsion-dominated beam modes can differ slightly.

Numbers are written with Python's ``repr`` (the shortest text that reads back to the same
float) where that fits the 16 characters of a large field, else with the most significant
digits that fit (at least 10). No line is longer than the 72 columns Nastran reads; a line
that would be has its reals shortened to the digits that fit (at least 6; the paper's
deck keeps every real at 10 or more, a test checks it).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from wheeliso._version import __version__
from wheeliso.errors import InputError

if TYPE_CHECKING:
    from wheeliso.fe.mesh import FrameMesh
    from wheeliso.spec import Design

__all__ = ["N_MODES", "bdf_text", "format_number"]

#: Modes requested by the EIGRL card.
N_MODES = 20
_SPC_SET = 1
_EIGRL_SET = 10
_FIELD_WIDTH = 16
_COLUMNS = 72


def format_number(x: float, digits: int | None = None) -> str:
    """A real for a free-field card: ``repr`` if it fits 16 characters, else the most
    significant digits that fit; with ``digits``, at most ``digits + 1`` significant
    digits (the shorter of that and the former)."""
    v = float(x)
    if not np.isfinite(v):
        raise InputError(f"bdf export: a card value is {v!r}; every value must be finite")
    text = repr(v)
    if len(text) <= _FIELD_WIDTH and digits is None:
        return text
    for d in range(16 if digits is None else digits, -1, -1):
        short = f"{v:.{d}e}".replace("e-0", "e-").replace("e+0", "e+")
        if len(short) <= _FIELD_WIDTH:
            return short if len(short) < len(text) else text
    raise AssertionError("unreachable: a real always fits 16 characters")


def _field(value: object, digits: int | None = None) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        raise TypeError("a card field cannot be a bool")
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return format_number(float(value), digits)
    return str(value)


def _line(head: str, fields: Sequence[object]) -> str:
    """One line of a card within 72 columns: reals lose digits only if it would not fit."""
    for digits in (None, *range(14, 5, -1)):
        text = ",".join([head, *(_field(f, digits) for f in fields)]).rstrip(",") or ","
        if len(text) <= _COLUMNS:
            return text
    raise InputError(f"bdf export: a {head} card line does not fit {_COLUMNS} columns")


def card(name: str, fields: Sequence[object]) -> list[str]:
    """One free-field card: the name and 8 fields a line, continuation lines start ``,``;
    no line longer than 72 columns."""
    lines = [_line(name, fields[:8])]
    for i in range(8, len(fields), 8):
        lines.append(_line("", fields[i:i + 8]))
    return lines


def _grids(mesh: FrameMesh) -> Iterable[list[str]]:
    for label, xyz in zip(mesh.node_ids, mesh.nodes, strict=True):
        yield card("GRID", [label, None, *map(float, xyz)])


def _sections(mesh: FrameMesh, E: float, G: float, rho: float) -> tuple[
        list[list[str]], list[int]]:
    """PBAR cards (one per distinct property row) and each element's PBAR id."""
    p = mesh.props
    shear = p.GAy is not None and p.GAz is not None
    cols = [p.EA, p.EIy, p.EIz, p.GJ, p.rhoA]
    if shear:
        assert p.GAy is not None and p.GAz is not None
        cols += [p.GAy, p.GAz]
    rows = np.stack(cols, axis=1)
    unique, inverse = np.unique(rows, axis=0, return_inverse=True)
    cards = []
    for pid, row in enumerate(unique, start=1):
        A = row[0] / E
        if rho > 0.0 and not np.isclose(row[4], rho * A, rtol=1e-12, atol=0.0):
            raise InputError(
                "bdf export: the beam mass per length does not match one material's density "
                "times the section area; the deck holds one MAT1 (one platform material)")
        pbar = [pid, 1, A, row[2] / E, row[1] / E, row[3] / G, 0.0]
        if shear:  # PBAR K1 (plane 1 = local y), K2 (local z): kappa = GA_s / (G A)
            pbar += [None] * 9 + [row[5] / (G * A), row[6] / (G * A)]
        cards.append(card("PBAR", pbar))
    return cards, [int(i) + 1 for i in np.ravel(inverse)]


def deck_cards(mesh: FrameMesh, *, E: float, G: float, rho: float, wheel_mass: float,
               wheel_inertia: Sequence[float], wheel_node: int,
               plate_nodes: Sequence[int]) -> list[str]:
    """The bulk data lines (``BEGIN BULK`` to ``ENDDATA`` exclusive) of ``mesh``."""
    kinds = {e.kind for e in mesh.discrete}
    if kinds:  # the deck writes beams only: refuse rather than drop an element
        raise InputError(f"bdf export: the mesh has {', '.join(sorted(kinds))} elements; "
                         "only beam elements can be exported (CBAR)")
    ids = mesh.node_ids
    lines = card("PARAM", ["COUPMASS", 1])
    for g in _grids(mesh):
        lines += g
    pbars, pid = _sections(mesh, E, G, rho)
    for eid, ((a, b), ref) in enumerate(zip(mesh.elements, mesh.reference, strict=True),
                                         start=1):
        lines += card("CBAR", [eid, pid[eid - 1], ids[a], ids[b], *map(float, ref)])
    for c in pbars:
        lines += c
    lines += card("MAT1", [1, float(E), float(G), float(E / (2.0 * G) - 1.0), float(rho)])
    ne = mesh.n_elements
    lines += card("RBE2", [ne + 1, ids[wheel_node], 123456, *(ids[s] for s in plate_nodes)])
    ix, iy, iz = (float(v) for v in wheel_inertia)
    lines += card("CONM2", [ne + 2, ids[wheel_node], 0, float(wheel_mass), 0.0, 0.0, 0.0,
                            None, ix, 0.0, iy, 0.0, 0.0, iz])
    lines += card("SPC1", [_SPC_SET, 123456, *(ids[c] for c in mesh.clamped)])
    lines += card("EIGRL", [_EIGRL_SET, None, None, N_MODES])
    return lines


def bdf_text(design: Design, *, design_sha256: str, source: str) -> str:
    """The deck of ``design``'s platform and wheel (cards in the module docstring).

    ``design_sha256`` and ``source`` (the design file's hash and name) go into the header
    comments with the wheeliso version.
    """
    pd = design.platform
    if pd is None:
        raise InputError("export: --bdf needs a [platform] design (the FE platform); this "
                         "design has only a [support] (Ks at S)")
    iso = pd.platform
    why, plat = iso.unsupported("bdf_export"), iso.strips()  # the deck: CBARs of strips
    if why is not None or plat is None:
        raise InputError(why or f"export: --bdf writes beam strips (CBAR, PBAR, MAT1); the "
                         f"{iso.describe()} ({iso.kind!r}) has none")
    materials = plat.materials()
    if len(materials) > 1:
        raise InputError(
            f"export: --bdf writes one MAT1, but the platform's segments use {len(materials)} "
            f"materials ({', '.join(m.name for m in materials)}); give every segment the "
            "platform's material to export it")
    mesh = iso.mesh(master_height=pd.h_AF)
    (master, plate), = mesh.rigid.items()
    mat = plat.material
    rho = mat.density if pd.include_beam_mass else 0.0
    header = [
        f"$ wheeliso {__version__}: Nastran bulk data deck (free field), SOL 103",
        f"$ design: {_ascii(design.name)}",
        f"$ design file: {_ascii(source)}",
        "$ design file sha256:",
        f"$ {design_sha256}",
        "$ units: SI (m, kg, s, N, Pa); node 1 = wheel CoM, h_AF above A (the origin)",
        f"$ {mesh.n_nodes} GRID, {mesh.n_elements} CBAR, wheel CONM2 at node "
        f"{mesh.node_ids[master]}, plate RBE2, clamps SPC1",
        "$ shear deformation: "
        + ("Timoshenko, PBAR K1 = K2 = kappa" if plat.shear_deformation
           else "none (Euler-Bernoulli, PBAR K1 K2 blank)"),
        "$ not in the deck: Rayleigh damping, gyroscopic coupling, output point O;",
        "$ wheeliso's beam mass has the torsional inertia rho Ip L/3; a CBAR's may not",
    ]
    if design.wheel.bearing is not None:
        header.append("$ the wheel is one rigid CONM2 (flywheel + base); its bearing "
                      "([wheel.bearing]) is not in the deck")
    control = ["SOL 103", "CEND", f"TITLE = {_ascii(design.name)}", "ECHO = NONE",
               f"METHOD = {_EIGRL_SET}", f"SPC = {_SPC_SET}", "DISPLACEMENT(PLOT) = ALL",
               "BEGIN BULK"]
    bulk = deck_cards(mesh, E=mat.E, G=mat.G, rho=rho, wheel_mass=design.wheel.mass,
                      wheel_inertia=tuple(design.wheel.inertia), wheel_node=master,
                      plate_nodes=plate)
    return "\n".join([*header, *control, *bulk, "ENDDATA", ""])


def _ascii(text: str) -> str:
    """Deck text: ASCII, at most 64 characters (Nastran reads 72 columns)."""
    return text.encode("ascii", "replace").decode("ascii")[:64]
