"""Geometry checks of a :class:`~wheeliso.fe.fold.GeneralPlatform`: one-line errors
naming the beam and the segment.

* every segment has a length > 0 and a strip section (thickness <= width);
* no two beams at the same angle (modulo 360 degrees);
* no clamp inside the hub (closer to the axis than ``hub_radius``);
* no segment folding straight back onto the one before it;
* no two segments that do not share an end closer than the strip: the thickness on the
  same beam, the width between beams (as :mod:`wheeliso.fe.folded_beam`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.errors import InputError
from wheeliso.fe.folded_beam import segment_distances

if TYPE_CHECKING:
    from wheeliso.fe.fold import GeneralPlatform

__all__ = ["check_geometry", "check_laminable"]

#: Two beam angles closer than this [rad] are the same angle.
ANGLE_TOLERANCE_RAD = 1e-9


def _where(p: GeneralPlatform, k: int, s: int | None = None) -> str:
    deg = math.degrees(p.beams[k].angle)
    beam = f"beam {k} (at {deg:.6g} deg)"
    return beam if s is None else f"segment {s + 1} of {beam}"


def check_geometry(p: GeneralPlatform) -> None:
    """Raise :class:`InputError` on the first fault of ``p``'s geometry."""
    _check_segments(p)
    _check_angles(p)
    _check_clamps(p)
    _check_clearance(p)


def _check_segments(p: GeneralPlatform) -> None:
    for k, beam in enumerate(p.beams):
        for s, seg in enumerate(beam.fold.segments):
            if not seg.length > 0.0 or not math.isfinite(seg.length):
                raise InputError(f"geometry: {_where(p, k, s)} has length {seg.length:g} m; "
                                 "every segment length must be > 0")
            sec = p.section_of(seg)
            if sec.thickness > sec.width:
                raise InputError(
                    f"geometry: {_where(p, k, s)} has thickness {sec.thickness * 1e3:g} mm > "
                    f"width {sec.width * 1e3:g} mm; a strip needs thickness <= width (turn "
                    "it with width_orientation = \"fold_plane\" instead)")
            if s and seg.unit(*beam.frame()) @ beam.fold.segments[s - 1].unit(
                    *beam.frame()) < -1.0 + 1e-12:
                raise InputError(f"geometry: {_where(p, k, s)} folds straight back onto "
                                 f"segment {s}; the strips would lie on each other")


def _check_angles(p: GeneralPlatform) -> None:
    angles = [b.angle % (2.0 * math.pi) for b in p.beams]
    for i, a in enumerate(angles):
        for j in range(i):
            d = abs(a - angles[j])
            if min(d, 2.0 * math.pi - d) < ANGLE_TOLERANCE_RAD:
                raise InputError(f"geometry: {_where(p, i)} and {_where(p, j)} are at the same "
                                 "angle; every beam needs its own angle")


def _check_clamps(p: GeneralPlatform) -> None:
    for k, c in enumerate(p.clamp_points()):
        r = float(np.hypot(c[0], c[1]))
        if r < p.hub_radius * (1.0 - 1e-9):
            raise InputError(
                f"geometry: the clamp of {_where(p, k)} is {r * 1e3:.4g} mm from the axis, "
                f"inside the hub (radius {p.hub_radius * 1e3:.4g} mm); clamps must lie at or "
                "outside the hub's radius")


def _check_clearance(p: GeneralPlatform) -> None:
    segs = []
    for k, beam in enumerate(p.beams):
        pts = p.beam_points(k)
        for s, seg in enumerate(beam.fold.segments):
            segs.append((k, s, pts[s], pts[s + 1], p.section_of(seg)))
    if len(segs) < 2:
        return
    owner = np.array([g[0] for g in segs])
    index = np.array([g[1] for g in segs])
    i, j = np.triu_indices(len(segs), 1)  # every pair once, in the order of the loops
    keep = (owner[i] != owner[j]) | (np.abs(index[i] - index[j]) > 1)  # no shared end
    i, j = i[keep], j[keep]
    ends = np.array([np.concatenate([g[2], g[3]]) for g in segs], dtype=float)
    gap = segment_distances(ends[i, :3], ends[i, 3:], ends[j, :3], ends[j, 3:])
    thick = np.array([g[4].thickness for g in segs])
    wide = np.array([g[4].width for g in segs])
    clearance = np.where(owner[i] == owner[j], np.maximum(thick[i], thick[j]),
                         np.maximum(wide[i], wide[j]))
    bad = np.flatnonzero(gap < clearance)
    if bad.size:  # the first pair the loops over segments met
        q = int(bad[0])
        (k1, s1), (k2, s2) = segs[i[q]][:2], segs[j[q]][:2]
        raise InputError(
            f"geometry: {_where(p, k1, s1)} and {_where(p, k2, s2)} come within "
            f"{gap[q] * 1e3:.3g} mm (< {clearance[q] * 1e3:.3g} mm): the strips intersect; "
            "change the lengths, directions or beam angles")


def check_laminable(p: GeneralPlatform, beam: int, segment: int) -> None:
    """Raise unless segment ``segment`` (1-based) of beam ``beam`` exists and has the
    platform's own section and material (the piezo laminate is built on those)."""
    segs = p.beams[beam].fold.segments
    if segment not in range(1, len(segs) + 1):
        raise InputError(f"segment {segment} does not exist on {_where(p, beam)}: its fold "
                         f"has segments 1..{len(segs)}")
    seg = segs[segment - 1]
    if seg.section is not None or seg.material is not None:
        raise InputError(f"piezo layers on {_where(p, beam, segment - 1)}: it has its own "
                         "section or material; layers need the platform's strip")
