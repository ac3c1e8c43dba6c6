"""Piezo layers on the segments of the FE folded-beam platform (Zhou & Li 2012, section 4).

Takes the :class:`~wheeliso.models.system.SecondOrderSystem` of
:func:`wheeliso.fe.model.wheel_on_platform` (with beam mass) and bonds an actuator layer
on the top face (+local z) and a sensor layer on the bottom face of every element of the
chosen segments (default the two vertical beams of every folded beam, segments 2 and 4:
the paper's elements I, J, 11, 12 and 17-20). Each segment carries one continuous
electrode pair (the voltage is uniform along each beam, section 4.2), so it is one
sensor/actuator pair of the feedback: loop names ``"b<k>_s<segment>"``.

The frame element bends easily with deflection along its local z (thickness) axis, the
``"xz"`` plane of :func:`~wheeliso.control.piezo.beam.embed_in_frame`. The layers add to
the host element:

* in-plane bending ``EI`` (laminate about its neutral axis), axial ``EA``, the other
  bending ``EIz`` (``cp tp b^3 / 12`` per layer), torsion ``GJ`` (the laminate's
  :attr:`~wheeliso.control.piezo.section.LaminatedSection.GJ`, the corrected rectangle
  formula of the host strip applied to every ply, minus the host's own), mass ``rho A``
  and polar inertia;
* with ``electrodes="open"`` the condensed term ``k k^T / K_ff`` of each segment
  electrode (Eq. 16; ``k`` = the electrode's coupling vector on ``q``).

The rebuilt Rayleigh damping is ``aa M + bb K`` of the new matrices. The base reactions
(outputs at O) are unchanged because no piezo element may touch a clamped node.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.piezo.materials import DEFAULT_MATERIAL, PiezoMaterial
from wheeliso.control.piezo.patches import (
    ElectrodeTerms,
    Patch,
    electrode_name,
    electrode_terms,
    patch_elements,
)
from wheeliso.control.piezo.section import LaminatedSection, intelligent_section
from wheeliso.errors import InputError, check_positive
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["PiezoPlatform", "piezo_platform", "VERTICAL_SEGMENTS"]

#: Segments 2 and 4 of every folded beam are the vertical beams lv1, lv2.
VERTICAL_SEGMENTS = (2, 4)


@dataclass(frozen=True, eq=False)
class PiezoPlatform:
    """The platform with piezo layers: ``system`` (passive, stiffened) and ``loops``.

    Attributes
    ----------
    system : SecondOrderSystem
        The wheel on the laminated platform, open loop (``Gc = 0``).
    loops : FeedbackLoops
        One sensor/actuator pair per laminated segment, names ``"b<k>_s<segment>"``.
    section : LaminatedSection
        The laminate of the laminated segments.
    """

    system: SecondOrderSystem
    loops: FeedbackLoops
    section: LaminatedSection


def _layer_increments(sec: LaminatedSection) -> dict[str, float]:
    """Section properties added by the layers (host excluded)."""
    b = sec.width
    zn = sec.neutral_axis
    d_EI = sec.EI - sec.EI_host
    d_GJ = sec.GJ - sec.GJ_host
    d_EA = d_EIz = d_rhoA = d_rhoIp = 0.0
    for lay, (lo, hi) in zip(sec.layers, sec.layer_bounds(), strict=True):
        m, t = lay.material, hi - lo
        d_EA += m.cp * b * t
        d_EIz += m.cp * t * b**3 / 12.0
        d_rhoA += m.density * b * t
        d_rhoIp += m.density * (b * ((hi - zn) ** 3 - (lo - zn) ** 3) / 3.0 + t * b**3 / 12.0)
    return dict(EA=d_EA, EIy=d_EI, EIz=d_EIz, GJ=d_GJ, rhoA=d_rhoA, rhoIp=d_rhoIp)


def _outer(k: FloatArray) -> sp.csr_array:
    """``k k^T`` as a sparse matrix (``k`` is nonzero on one segment's dofs only)."""
    v = sp.csr_array(k[None, :])
    return sp.csr_array(v.T @ v)


def _projected(X: sp.csr_array, dofs: list[NDArray[np.int64]],
               blocks: list[FloatArray]) -> sp.csr_array:
    """``X^T (sum of the 12 x 12 element blocks at their nodal dofs) X`` (sparse)."""
    nu = X.shape[0]
    if not dofs:
        return sp.csr_array((X.shape[1], X.shape[1]))
    d = np.array(dofs)
    r = np.repeat(d, 12, axis=1).ravel()
    c = np.tile(d, (1, 12)).ravel()
    A = sp.csr_array((np.array(blocks).ravel(), (r, c)), shape=(nu, nu))
    return sp.csr_array(X.T @ A @ X)


def _pairs(pairs: Sequence[tuple[int, int]], n_beams: int) -> list[tuple[int, int]]:
    """Checked, distinct (beam, segment) pairs in the order given."""
    out: list[tuple[int, int]] = []
    for p in pairs:
        b, s = (int(v) for v in p)
        if b not in range(n_beams) or s not in range(1, 6):
            raise InputError(f"pair (beam {b}, segment {s}) does not exist; allowed: beams "
                             f"0..{n_beams - 1}, segments 1..5")
        if (b, s) in out:
            raise InputError(f"pair (beam {b}, segment {s}) is given twice")
        out.append((b, s))
    if not out:
        raise InputError("pairs must name at least one (beam, segment)")
    return out


def _patch_groups(patches: Sequence[Patch | Sequence[Patch]],
                  n_beams: int) -> list[tuple[Patch, ...]]:
    """Checked electrodes (groups of patches) in the order given."""
    out = [(g,) if isinstance(g, Patch) else tuple(g) for g in patches]
    if not out or not all(out):
        raise InputError("patches must name at least one patch per electrode")
    for g in out:
        for p in g:
            _pairs([(p.beam, p.segment)], n_beams)
    return out


def _electrodes(mesh: Any, pair_list: list[tuple[int, int]],
                patch_list: list[tuple[Patch, ...]] | None,
                ) -> list[tuple[str, str, NDArray[np.int64]]]:
    """(loop name, description, elements) of every electrode; no element twice."""
    seg_tag = np.asarray(mesh.tags["segment"])
    beam_tag = np.asarray(mesh.tags["beam"])
    if patch_list is None:
        return [(Patch(b, s).label, f"segment {s} of beam {b}",
                 np.flatnonzero((beam_tag == b) & (seg_tag == s))) for b, s in pair_list]
    out, used = [], np.zeros(mesh.n_elements, dtype=bool)
    for g in patch_list:
        elems = np.concatenate([patch_elements(mesh, p) for p in g])
        name = electrode_name(g)
        if used[elems].any():
            raise InputError(f"patch {name} overlaps another patch of the placement")
        used[elems] = True
        out.append((name, f"patch {name}", elems))
    return out


def piezo_platform(
    system: SecondOrderSystem,
    *,
    segments: Sequence[int] = VERTICAL_SEGMENTS,
    beams: Sequence[int] | None = None,
    sensor_thickness: float = 0.00025,
    actuator_thickness: float = 0.00025,
    material: PiezoMaterial = DEFAULT_MATERIAL,
    Rf: float = 1.0e5,
    electrodes: str = "open",
    rayleigh: tuple[float, float] = (1e-4, 1e-4),
    pairs: Sequence[tuple[int, int]] | None = None,
    patches: Sequence[Patch | Sequence[Patch]] | None = None,
) -> PiezoPlatform:
    """Bond sensor/actuator layers on platform segments and build the feedback pairs.

    Parameters
    ----------
    system : SecondOrderSystem
        From :func:`wheeliso.fe.model.wheel_on_platform` with ``include_beam_mass=True``
        (its ``fe`` data holds the platform, h_AF and the expansion).
    segments : sequence of int
        Segment numbers 1..5 of each folded beam to laminate (default 2, 4: vertical).
    beams : sequence of int, optional
        Folded beams 0..n_beams-1 to laminate (default all).
    sensor_thickness, actuator_thickness : float
        ``ts``, ``ta`` [m] (paper Table 1: 0.25 mm each).
    material : PiezoMaterial
        Default :data:`~wheeliso.control.piezo.materials.DEFAULT_MATERIAL`.
    Rf : float
        Current-amplifier constant [V/A = Ohm]; not given in the paper. Default 1e5, a
        typical transimpedance resistor; ``C_c`` scales with ``Gc Rf``, so ``Rf`` only
        rescales the gain axis (with 1e5 the knee of Fx_out vs Gc lies near the paper's
        Gc ~ 200, Fig. 16).
    electrodes : {"open", "short"}
        Stiffness of the layers with open (``K*``, the paper's Eq. 16) or short electrodes.
    rayleigh : (aa, bb)
        Must equal the ``rayleigh`` the FE system was built with (paper 1e-4, 1e-4).
    pairs : sequence of (beam, segment), optional
        Laminate exactly these segments (any set, e.g. a candidate placement of
        :mod:`wheeliso.control.limits.placement`) instead of every ``segments`` x ``beams``.
    patches : sequence of Patch or of groups of Patch, optional
        Laminate only these spans of segments (:mod:`wheeliso.control.piezo.patches`): each
        entry is one electrode, a :class:`~wheeliso.control.piezo.patches.Patch` or a group of
        patches wired together; loop names are the patches' labels (``"b0_s2[0-0.5]"``,
        ``+``-joined for a group). Not together with ``pairs``.
    """
    fe, aa, bb = _checked_fe(system, electrodes, Rf, rayleigh)
    strips = fe.platform.strips()  # the isolator's beam strips with numbered segments
    if strips is None:
        raise InputError(f"piezo layers need beam strips with segments; the isolator "
                         f"{fe.platform.describe()!r} ({fe.platform.kind!r}) has none")
    h_AF = fe.h_AF
    mesh = fe.platform.mesh(master_height=h_AF)  # for the element reference vectors
    if mesh.n_nodes != fe.mesh.n_nodes or not np.allclose(mesh.nodes, fe.mesh.nodes):
        raise InputError(f"system.fe.mesh does not match the mesh of {fe.platform!r}")
    platform = strips
    n_beams = platform.n_beams
    beam_list = list(range(n_beams)) if beams is None else [int(b) for b in beams]
    for b in beam_list:
        if b not in range(n_beams):
            raise InputError(f"beam {b} does not exist; allowed: 0..{n_beams - 1}")
    for s in segments:  # segments by number, per beam's fold
        for b in beam_list:
            platform.check_laminable(b, int(s))
    if not segments or not beam_list:
        raise InputError("segments and beams must each name at least one")
    pair_list, patch_list = _where(beam_list, segments, pairs, patches, n_beams)
    sec = _section(platform, sensor_thickness, actuator_thickness, material)
    return _laminate(system, mesh, sp.csr_array(fe.expansion), sec,
                     _electrodes(mesh, pair_list, patch_list), electrodes=electrodes, Rf=Rf,
                     damping=(aa, bb), material=material)


def _where(beam_list: list[int], segments: Sequence[int],
           pairs: Sequence[tuple[int, int]] | None,
           patches: Sequence[Patch | Sequence[Patch]] | None,
           n_beams: int) -> tuple[list[tuple[int, int]], list[tuple[Patch, ...]] | None]:
    """The (beam, segment) pairs to laminate and the checked patch groups (or ``None``)."""
    if pairs is not None and patches is not None:
        raise InputError("give pairs or patches, not both")
    pair_list = ([(b, int(s)) for b in beam_list for s in segments] if pairs is None
                 else _pairs(pairs, n_beams))
    patch_list = None if patches is None else _patch_groups(patches, n_beams)
    return pair_list, patch_list


def _section(platform: Any, sensor_thickness: float, actuator_thickness: float,
             material: PiezoMaterial) -> LaminatedSection:
    """The paper's laminate (actuator on top, sensor below) on the platform's strip."""
    return intelligent_section(
        width=platform.width, host_thickness=platform.thickness,
        host_modulus=platform.material.E, host_density=platform.material.density,
        host_shear_modulus=platform.material.G, sensor_thickness=sensor_thickness,
        actuator_thickness=actuator_thickness, material=material,
    )


def _checked_fe(system: SecondOrderSystem, electrodes: str, Rf: float,
                rayleigh: tuple[float, float]) -> tuple[Any, float, float]:
    """The system's FE data (with beam mass) and the Rayleigh ``aa``, ``bb``, checked; the
    electrode condition and ``Rf`` checked too."""
    fe = system.fe
    if fe is None:
        raise InputError(
            f"system {system.name!r} has no fe data: pass the system of "
            "wheeliso.fe.model.wheel_on_platform(..., include_beam_mass=True)"
        )
    if not fe.include_beam_mass:
        raise InputError("piezo_platform needs wheel_on_platform(..., include_beam_mass=True)")
    if electrodes not in ("open", "short"):
        raise InputError(f"electrodes must be 'open' or 'short', got {electrodes!r}")
    check_positive("Rf", Rf)
    aa = check_positive("rayleigh aa", rayleigh[0], allow_zero=True)
    bb = check_positive("rayleigh bb", rayleigh[1], allow_zero=True)
    return fe, aa, bb


#: Each electrode's terms by its elements and laminate, per FE data still alive: the
#: placement ranking laminates many candidates on one platform, and most electrodes
#: (whole segments, halves) recur in several: in ``zhou_li_2012_actuator_limits`` the
#: 15 candidates laminate 83 electrodes, of which 24 are not the study's or an earlier
#: candidate's (32 distinct with the study's 8). The terms depend on the FE data's mesh and
#: expansion only (``piezo_platform`` builds both from it), which are never changed in place.
_TERMS: weakref.WeakKeyDictionary[Any, dict[tuple[bytes, LaminatedSection], list[Any]]]
_TERMS = weakref.WeakKeyDictionary()

#: Electrode terms kept per FE data at most (a sweep of layer thickness or material on one
#: platform would otherwise keep every laminate's): kept again from empty past it.
KEEP_TERMS = 256


def _terms(system: SecondOrderSystem, mesh: Any, X: sp.csr_array, elems: NDArray[np.int64],
           sec: LaminatedSection, inc: dict[str, float], *, opened: bool
           ) -> tuple[ElectrodeTerms, tuple[sp.csr_array, sp.csr_array] | None]:
    """:func:`electrode_terms` of ``elems`` and, when ``opened``, the two stiffness terms
    of the open electrode, ``k_a k_a^T / kff_a`` and ``k_s k_s^T / kff_s``, each computed
    once per FE data and laminate (the same arrays each time: :func:`_laminate` only
    reads them)."""
    known = _TERMS.setdefault(system.fe, {})
    key = (np.asarray(elems, dtype=np.int64).tobytes(), sec)
    if key not in known:
        if len(known) >= KEEP_TERMS:
            known.clear()
        known[key] = [electrode_terms(mesh, X, elems, sec, inc), None]
    entry = known[key]
    t = entry[0]
    if opened and entry[1] is None:
        entry[1] = (_outer(t.k_a) / t.kff_a, _outer(t.k_s) / t.kff_s)
    return t, entry[1] if opened else None


def _laminate(system: SecondOrderSystem, mesh: Any, X: sp.csr_array, sec: LaminatedSection,
              electrode_list: list[tuple[str, str, NDArray[np.int64]]], *, electrodes: str,
              Rf: float, damping: tuple[float, float],
              material: PiezoMaterial) -> PiezoPlatform:
    """The layers of ``sec`` on every electrode's elements added to ``system`` through its
    expansion ``u = X q`` (sparse on a full FE system), the Rayleigh damping ``aa M + bb K``
    rebuilt, and one loop per electrode."""
    aa, bb = damping
    inc = _layer_increments(sec)
    n = system.n_dofs
    clamped = set(mesh.clamped)
    # element increments in nodal dofs u (COO triplets), projected once: X^T dK_u X
    rows: list[NDArray[np.int64]] = []
    vals_k: list[FloatArray] = []
    vals_m: list[FloatArray] = []
    dK_open = sp.csr_array((n, n))
    S_rows, B_cols, names = [], [], []
    for name, where, elems in electrode_list:
        if set(mesh.elements[elems].ravel()) & clamped:
            raise InputError(
                f"{where} touches the clamped base; piezo layers there "
                "would change the base reactions (not supported)"
            )
        t, open_terms = _terms(system, mesh, X, elems, sec, inc, opened=electrodes == "open")
        rows += t.rows
        vals_k += t.dk
        vals_m += t.dm
        if open_terms is not None:  # added in this order, as each electrode's were
            dK_open = dK_open + open_terms[0] + open_terms[1]
        S_rows.append(Rf * t.k_s)
        B_cols.append(t.k_a)
        names.append(name)
    dK = _projected(X, rows, vals_k) + dK_open
    dM = _projected(X, rows, vals_m)
    K = system.K + 0.5 * (dK + dK.T)
    M = system.M + 0.5 * (dM + dM.T)
    if not system.is_sparse:  # dense + sparse may give either kind: dense arrays out
        K, M = (np.asarray(A.toarray() if sp.issparse(A) else A) for A in (K, M))
    lam = replace(system, K=K, M=M, C=aa * M + bb * K,
                  name=f"{system.name} + piezo ({material.name})")
    loops = FeedbackLoops(np.array(S_rows), np.array(B_cols).T, tuple(names))
    return PiezoPlatform(lam, loops, sec)
