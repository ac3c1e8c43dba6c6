"""The candidate layer placements a design ranks (:mod:`~wheeliso.control.limits.placement`).

wheeliso's own candidates (:func:`default_placements`: the paper's and its variants; with
patches, :func:`patch_placements`) and the design's ``control.placement_candidates``.
"""

from __future__ import annotations

from collections.abc import Sequence

from wheeliso.control.piezo.patches import Placement, check_patch_count, split_segment
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.errors import InputError

__all__ = ["default_placements", "patch_placements", "builtin_placements",
           "placement_candidates", "check_own_names"]


def default_placements(n_beams: int) -> tuple[Placement, ...]:
    """The candidates ranked by default: the paper's (both vertical beams, segments 2 and
    4, of every folded beam), one vertical beam of each, the horizontal segments 1 and 3,
    segments 1-4, the vertical beams of half the folded beams (adjacent, opposite) and of
    one folded beam, and a single segment."""
    every = range(n_beams)
    half_adj = range((n_beams + 1) // 2)
    half_opp = range(0, n_beams, 2)

    def on(beams: Sequence[int], segs: Sequence[int]) -> tuple[tuple[int, int], ...]:
        return tuple((b, s) for b in beams for s in segs)

    cands = [
        Placement("paper: segments 2+4, all beams", on(every, (2, 4))),
        Placement("segment 2, all beams", on(every, (2,))),
        Placement("segment 4, all beams", on(every, (4,))),
        Placement("segments 1+3, all beams", on(every, (1, 3))),
        Placement("segments 1-4, all beams", on(every, (1, 2, 3, 4))),
        Placement(f"segments 2+4, beams {','.join(map(str, half_adj))}", on(half_adj, (2, 4))),
        Placement(f"segments 2+4, beams {','.join(map(str, half_opp))}", on(half_opp, (2, 4))),
        Placement("segments 2+4, beam 0", on((0,), (2, 4))),
        Placement("segment 2, beam 0", on((0,), (2,))),
    ]
    seen: set[tuple[tuple[int, int], ...]] = set()
    out = []
    for c in cands:  # half_adj == half_opp for 3 beams... keep each set once
        if c.pairs not in seen:
            seen.add(c.pairs)
            out.append(c)
    return tuple(out)


def patch_placements(n_beams: int, segments: Sequence[int], beams: Sequence[int] | None,
                     n: int) -> tuple[Placement, ...]:
    """Candidates made of ``n`` equal patches per segment (``n >= 2``): for each patch
    position ``k`` (plate side first), the ``k``-th patch of every ``segments`` x
    ``beams`` segment, then of each segment alone (on every beam), each patch its own
    electrode."""
    every = tuple(range(n_beams)) if beams is None else tuple(beams)
    on = "all beams" if beams is None else f"beams {','.join(map(str, every))}"
    segs = tuple(int(v) for v in segments)
    groups = [segs] + ([(v,) for v in segs] if len(segs) > 1 else [])
    out = []
    for g in groups:
        what = f"segment{'s' if len(g) > 1 else ''} {'+'.join(map(str, g))}"
        for k in range(n):
            ps = tuple(split_segment(b, v, n)[k] for b in every for v in g)
            out.append(Placement(f"{what} [{k / n:g}-{(k + 1) / n:g}], {on}", patches=ps))
    return tuple(out)


def builtin_placements(n_beams: int, segments: Sequence[int], beams: Sequence[int] | None,
                       n: int) -> tuple[Placement, ...]:
    """The candidates wheeliso makes itself: :func:`default_placements`, and with ``n > 1``
    patches per segment also :func:`patch_placements` of the laminated ``segments`` x
    ``beams``."""
    out = default_placements(n_beams)
    return out + patch_placements(n_beams, segments, beams, n) if n > 1 else out


def placement_candidates(n_beams: int, elements_per_segment: int,
                         settings: ActiveControlSettings) -> tuple[Placement, ...]:
    """The candidates a design ranks: :func:`default_placements`, with
    ``placement_patches > 1`` also :func:`patch_placements` of the laminated segments,
    then the design's own ``placement_candidates``."""
    n = settings.placement_patches
    check_patch_count(n, elements_per_segment)
    out = builtin_placements(n_beams, settings.segments, settings.beams, n)
    check_own_names(out, settings.placement_candidates)
    return out + tuple(settings.placement_candidates)


def check_own_names(built: Sequence[Placement], own: Sequence[Placement]) -> None:
    """Refuse a design's candidate (``control.placement_candidates[i]``) named as one of
    the ``built`` candidates (:func:`builtin_placements`)."""
    taken = {p.name for p in built}
    for i, p in enumerate(own):
        if p.name in taken:
            raise InputError(f"control.placement_candidates[{i}].name = {p.name!r} is taken "
                             "by a built-in candidate; choose another")
