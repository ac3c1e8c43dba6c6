"""The layer-placement keys of ``[control]`` beyond ``placement = true`` (parse only).

.. code-block:: toml

    [control]
    placement = true
    placement_patches_per_segment = 2   # also rank candidates of 2 equal patches per segment
    placement_top = 3                   # how many of the best get their closed-loop damping

    [[control.placement_candidates]]    # a placement of your own (any number, bounded)
    name = "root halves of segment 2"
    patches = [[0, 2, 0.0, 0.5], [1, 2, 0.0, 0.5], [2, 2], [3, 2]]  # [beam, segment(, start, end)]

A patch ``[beam, segment, start, end]`` covers the fractions ``start..end`` of the
segment from its plate-side end (:mod:`wheeliso.control.piezo.patches`); ``[beam, segment]`` is
the whole segment. Each patch is one electrode. On the folded-beam template (equal
elements per segment) the ends are checked to fall on nodes here, before any solve; on
any other mesh when the platform is built; either error names the key.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.bounds import MAX_NAME_LENGTH
from wheeliso.io.designfile.schema import read
from wheeliso.io.designfile.values import check_keys, check_label, kind_of

if TYPE_CHECKING:
    from wheeliso.control.piezo.patches import Patch, Placement

__all__ = ["parse_placement", "placement_record"]

def _patch(v: Any, key: str) -> Patch:
    from wheeliso.control.piezo.patches import Patch

    ok = (isinstance(v, list) and len(v) in (2, 4)
          and all(not isinstance(x, bool) and isinstance(x, int) for x in v[:2])
          and all(not isinstance(x, bool) and isinstance(x, int | float) for x in v[2:]))
    if not ok:
        raise InputError(f"{key} = {quoted(v)}: give [beam, segment] or [beam, segment, start, "
                         "end] (whole numbers, then fractions 0 <= start < end <= 1 of the "
                         "segment from its plate-side end)")
    if len(v) == 2:
        return Patch(int(v[0]), int(v[1]), key=key)
    try:
        return Patch(int(v[0]), int(v[1]), float(v[2]), float(v[3]), key=key)
    except InputError as exc:
        raise InputError(f"{key}: {exc}") from None


def _candidate(e: Any, i: int) -> Placement:
    from wheeliso.control.piezo.patches import MAX_PLACEMENT_PATCHES, Placement
    from wheeliso.io.designfile.schema_control import CANDIDATE

    where = f"control.placement_candidates[{i}]"
    if not isinstance(e, dict):
        raise InputError(f"{where} must be a table ([[control.placement_candidates]]), got "
                         f"{kind_of(e)}")
    check_keys(e, CANDIDATE.names, f"{where}.")
    name = check_label(e.get("name", f"candidate {i}"), f"{where}.name", MAX_NAME_LENGTH)
    ps = e.get("patches")
    if not isinstance(ps, list) or not 1 <= len(ps) <= MAX_PLACEMENT_PATCHES:
        raise InputError(f"{where}.patches must be a list of 1..{MAX_PLACEMENT_PATCHES} "
                         f"patches (MAX_PLACEMENT_PATCHES), got "
                         f"{len(ps) if isinstance(ps, list) else kind_of(ps)}")
    return Placement(name, patches=tuple(_patch(v, f"{where}.patches[{j}]")
                                         for j, v in enumerate(ps)))


def parse_placement(c: dict[str, Any], template: Any,
                    laminated: tuple[Sequence[int], Sequence[int] | None],
                    ) -> dict[str, Any]:
    """``ActiveControlSettings`` keyword arguments of the placement keys; on the folded-beam
    template ``template`` (equal elements per segment) the patch ends are checked here, and
    the candidates counted with the built-in ones on the ``laminated`` (segments, beams)."""
    from wheeliso.control.limits.placement import MAX_PLACEMENTS
    from wheeliso.control.piezo.patches import (
        check_equal_mesh,
        check_patch_count,
    )
    from wheeliso.io.designfile.schema_control import CONTROL

    out: dict[str, Any] = {
        "placement_patches": read(c, CONTROL, "placement_patches_per_segment"),
        "placement_top": read(c, CONTROL, "placement_top"),
    }
    entries = c.get("placement_candidates", [])
    if not isinstance(entries, list):
        raise InputError("control.placement_candidates must be an array of tables "
                         f"([[control.placement_candidates]]), got {kind_of(entries)}")
    if len(entries) > MAX_PLACEMENTS:
        raise InputError(f"control.placement_candidates has {len(entries)} candidates; at "
                         f"most {MAX_PLACEMENTS} (MAX_PLACEMENTS)")
    cands = tuple(_candidate(e, i) for i, e in enumerate(entries))
    first: dict[str, int] = {}
    for i, p in enumerate(cands):
        if p.name in first:
            raise InputError(f"control.placement_candidates[{i}].name = {quoted(p.name)} "
                             "repeats the name of control.placement_candidates"
                             f"[{first[p.name]}]; allowed: a label no other candidate has")
        first[p.name] = i
    out["placement_candidates"] = cands
    _check_patches_exist(cands, template)  # placement on or off: a patch names a segment
    strips = None if template is None else template.strips()
    if strips is not None and template.unsupported("placement") is None:  # before solves
        check_patch_count(out["placement_patches"], strips.elements_per_segment)
        for p in cands:
            for q in p.patches:
                check_equal_mesh(q, strips.elements_per_segment)
        _check_count(strips.n_beams, laminated, out["placement_patches"], cands)
    return out


def _check_patches_exist(cands: tuple[Placement, ...], template: Any) -> None:
    """Every patch's beam and segment exist on the platform: beams 0..n_beams-1, segments
    1..5 on the template, 1..(segments of that beam's fold) on a general platform."""
    strips = None if template is None else template.strips()
    if strips is None:  # no strips: [control] is refused before
        return
    n_beams = strips.n_beams
    counts = strips.segment_counts()
    for i, p in enumerate(cands):
        for j, q in enumerate(p.patches):
            key = f"control.placement_candidates[{i}].patches[{j}]"
            if not 0 <= q.beam < n_beams:
                raise InputError(f"{key}: beam {q.beam} does not exist; the platform's beams "
                                 f"are 0..{n_beams - 1} (platform.n_beams = {n_beams})")
            if not 1 <= q.segment <= counts[q.beam]:
                raise InputError(f"{key}: segment {q.segment} of beam {q.beam} does not "
                                 f"exist; its segments are 1..{counts[q.beam]}")


def _check_count(n_beams: int, laminated: tuple[Sequence[int], Sequence[int] | None],
                 n: int, own: tuple[Placement, ...]) -> None:
    """All candidates together within ``MAX_PLACEMENTS``, the design's names not taken
    (the ranking checks both again)."""
    from wheeliso.control.limits.candidates import builtin_placements, check_own_names
    from wheeliso.control.limits.placement import MAX_PLACEMENTS

    built = builtin_placements(n_beams, *laminated, n)
    check_own_names(built, own)
    total = len(built) + len(own)
    if total > MAX_PLACEMENTS:
        raise InputError(f"{total} candidate placements (the defaults, "
                         f"control.placement_patches_per_segment = {n} and {len(own)} of "
                         f"control.placement_candidates); at most {MAX_PLACEMENTS} "
                         "(MAX_PLACEMENTS: each builds a laminated FE platform)")


def placement_record(c: Any) -> dict[str, Any]:
    """The placement keys as resolved (for the design as resolved, every default filled
    in; the candidates only when there are some)."""
    out: dict[str, Any] = {"placement_patches_per_segment": c.placement_patches,
                           "placement_top": c.placement_top}
    if c.placement_candidates:
        from wheeliso.io.designfile.schema import record
        from wheeliso.io.designfile.schema_control import CANDIDATE

        out["placement_candidates"] = [record(CANDIDATE, p) for p in c.placement_candidates]
    return out
