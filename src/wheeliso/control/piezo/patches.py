"""Piezo patches: layers that cover only part of a platform segment (issue 13, section 3).

A :class:`Patch` is a (beam, segment) pair and the span ``[start, end]`` of the segment it
covers, as fractions ``0 <= start < end <= 1`` of the segment's length measured from the
segment's **plate-side end**: the end met first on the path from the upper plate's edge
to the clamp on the base (the mesh's node order). So for segment 2 (lv1, down from the
fold at the end of lh1) ``start = 0`` is its top end; for segment 4 (lv2, up to lh3) its
bottom end; for segment 5 (lh3) the end away from the clamp.

**Mesh.** A patch covers whole beam elements: both ends must fall on nodes of the
segment (with ``elements_per_segment = n`` equal elements, multiples of ``1/n``). An end
that does not gives an :class:`~wheeliso.errors.InputError` naming the design-file key,
the value and the two nearest allowed ends (refine ``platform.elements_per_segment``).

**Electrodes.** Each electrode (one sensor/actuator pair of the feedback) is a group of
one or more patches wired together: its coupling vector is the sum of the element
columns over every element of its patches (:func:`electrode_terms`). A uniform patch's
actuation is therefore a pair of equal and opposite moments at its two ends (interior
element columns cancel: Crawley & de Luis, AIAA J. 25(10), 1987; Preumont, "Vibration
Control of Active Structures", ch. 4). :func:`~wheeliso.control.piezo.layers.piezo_platform`
with ``patches=`` builds the laminated platform from them.

**Placements.** A :class:`Placement` is a named set of whole segments or of patches, one
electrode each: a candidate that :mod:`~wheeliso.control.limits.placement` ranks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wheeliso.control.piezo.beam import PiezoBeamElement, frame_dofs
from wheeliso.control.piezo.section import LaminatedSection
from wheeliso.errors import InputError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

__all__ = ["Patch", "ElectrodeTerms", "segment_elements", "patch_elements",
           "split_segment", "electrode_terms", "check_equal_mesh", "check_patch_count",
           "electrode_name", "Placement", "NODE_ATOL", "MAX_PATCHES_PER_SEGMENT",
           "MAX_PLACEMENT_PATCHES"]

#: Most patches per segment of the candidates made of patches
#: (``[control] placement_patches_per_segment``): each patch is one more electrode,
#: a sensor/actuator pair of the feedback, of every candidate.
MAX_PATCHES_PER_SEGMENT = 16
#: Most patches (electrodes) in one candidate of the design file: one per segment and
#: patch position of the most beams allowed (32 beams x 5 segments).
MAX_PLACEMENT_PATCHES = 160
#: A patch end within this distance (fraction of the segment) of a node lies on it.
NODE_ATOL = 1e-9


@dataclass(frozen=True)
class Patch:
    """Layers on ``[start, end]`` of segment ``segment`` (1..5) of folded beam ``beam``
    (fractions from the segment's plate-side end, module docstring)."""

    beam: int
    segment: int
    start: float = 0.0
    end: float = 1.0
    #: The design-file key it came from, named in errors ("" : none).
    key: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        s, e = float(self.start), float(self.end)
        if not (math.isfinite(s) and math.isfinite(e) and 0.0 <= s < e <= 1.0):
            raise InputError(f"patch (beam {self.beam}, segment {self.segment}) span "
                             f"[{self.start!r}, {self.end!r}]: need 0 <= start < end <= 1 "
                             "(fractions of the segment from its plate-side end)")
        object.__setattr__(self, "start", s)
        object.__setattr__(self, "end", e)

    @property
    def whole(self) -> bool:
        """Does it cover the whole segment?"""
        return self.start == 0.0 and self.end == 1.0

    @property
    def label(self) -> str:
        """``b<beam>_s<segment>``, with ``[start-end]`` when it is not the whole segment."""
        base = f"b{self.beam}_s{self.segment}"
        return base if self.whole else f"{base}[{self.start:g}-{self.end:g}]"


def electrode_name(patches: Sequence[Patch]) -> str:
    """Loop name of an electrode: its patches' labels joined by ``+``."""
    return "+".join(p.label for p in patches)


def segment_elements(mesh: Any, beam: int, segment: int) -> IntArray:
    """Elements of ``segment`` of ``beam`` in path order from the plate-side end."""
    tags = mesh.tags
    elems = np.flatnonzero((np.asarray(tags["beam"]) == beam)
                           & (np.asarray(tags["segment"]) == segment))
    if elems.size == 0:
        raise InputError(f"segment {segment} of beam {beam} has no elements")
    el = mesh.elements[elems]
    if elems.size > 1 and not np.array_equal(el[1:, 0], el[:-1, 1]):
        raise RuntimeError(f"segment {segment} of beam {beam} is not meshed as a chain")
    return elems


def _node_fractions(mesh: Any, elems: IntArray) -> FloatArray:
    """Positions of the segment's nodes as fractions of its length, ``0 .. 1``."""
    el = mesh.elements[elems]
    L = np.linalg.norm(mesh.nodes[el[:, 1]] - mesh.nodes[el[:, 0]], axis=1)
    x = np.concatenate([[0.0], np.cumsum(L)])
    return np.asarray(x / x[-1])


def _on_node(value: float, nodes: FloatArray, key: str, patch: Patch) -> None:
    if np.min(np.abs(nodes - value)) <= NODE_ATOL:
        return
    lo = nodes[nodes < value].max()
    hi = nodes[nodes > value].min()
    raise InputError(
        f"{key}: patch end {value:g} of segment {patch.segment} (beam {patch.beam}) "
        f"falls between nodes of its {nodes.size - 1} elements; nearest allowed ends "
        f"{lo:g} and {hi:g} (allowed: {', '.join(f'{v:g}' for v in nodes)}; refine "
        "platform.elements_per_segment to place it elsewhere)")


def patch_elements(mesh: Any, patch: Patch) -> IntArray:
    """The elements ``patch`` covers; its ends must fall on nodes (module docstring).
    An error names ``patch.key`` (its design-file key) or else its label."""
    key = patch.key or f"patch {patch.label}"
    elems = segment_elements(mesh, patch.beam, patch.segment)
    if patch.whole:
        return elems
    x = _node_fractions(mesh, elems)
    _on_node(patch.start, x, key, patch)
    _on_node(patch.end, x, key, patch)
    mid = 0.5 * (x[:-1] + x[1:])
    return elems[(mid > patch.start) & (mid < patch.end)]


def check_equal_mesh(patch: Patch, n_elements: int) -> None:
    """The check of :func:`patch_elements` on a segment of ``n_elements`` equal elements
    (the template platform's mesh), before any mesh is built."""
    if not patch.whole:
        x = np.linspace(0.0, 1.0, n_elements + 1)
        _on_node(patch.start, x, patch.key or f"patch {patch.label}", patch)
        _on_node(patch.end, x, patch.key or f"patch {patch.label}", patch)


def check_patch_count(n: int, elements_per_segment: int) -> None:
    """``n`` equal patches per segment must cover whole elements."""
    if elements_per_segment % n:
        ok = [k for k in range(1, elements_per_segment + 1) if elements_per_segment % k == 0]
        raise InputError(
            f"control.placement_patches_per_segment = {n}: equal patches must cover whole "
            f"elements, so it must divide platform.elements_per_segment = "
            f"{elements_per_segment}; allowed: {', '.join(map(str, ok))}")


def split_segment(beam: int, segment: int, n: int) -> tuple[Patch, ...]:
    """Segment ``segment`` of ``beam`` as ``n`` equal patches, plate side first."""
    if n == 1:
        return (Patch(beam, segment),)
    return tuple(Patch(beam, segment, k / n, (k + 1) / n) for k in range(n))


@dataclass(eq=False)
class ElectrodeTerms:
    """One electrode's layer increments and coupling (in the platform's coordinates q).

    ``rows``, ``dk``, ``dm``: each element's 12 nodal dofs and its stiffness and mass
    increments (12 x 12, global axes); ``k_a``, ``k_s``: actuator and sensor coupling
    vectors on ``q``; ``kff_a``, ``kff_s``: the electrode's dielectric terms.
    """

    rows: list[IntArray] = field(default_factory=list)
    dk: list[FloatArray] = field(default_factory=list)
    dm: list[FloatArray] = field(default_factory=list)
    k_a: FloatArray = field(default_factory=lambda: np.zeros(0))
    k_s: FloatArray = field(default_factory=lambda: np.zeros(0))
    kff_a: float = 0.0
    kff_s: float = 0.0


def electrode_terms(mesh: Any, X: Any, elems: IntArray, sec: LaminatedSection,
                    inc: dict[str, float]) -> ElectrodeTerms:
    """Layer increments ``inc`` (section properties added by the layers) and the summed
    coupling of elements ``elems`` of ``mesh``, with nodal dofs ``u = X q`` (sparse)."""
    from wheeliso.fe.beam import (
        ElementProperties,
        global_matrices,
        local_mass,
        local_stiffness,
        rotation_matrices,
    )

    n = X.shape[1]
    idx, sgn = frame_dofs("xz")
    a, e = mesh.nodes[mesh.elements[elems, 0]], mesh.nodes[mesh.elements[elems, 1]]
    L, R = rotation_matrices(a, e, mesh.reference[elems])
    one = np.ones(elems.size)
    props = ElementProperties(**{k: v * one for k, v in inc.items()})
    dk = global_matrices(local_stiffness(props, L), R)
    dm = global_matrices(local_mass(props, L), R)
    out = ElectrodeTerms(k_a=np.zeros(n), k_s=np.zeros(n))
    for j, el in enumerate(elems):
        edofs = (6 * mesh.elements[el][:, None] + np.arange(6)).ravel()
        Xe = X[edofs].toarray()  # (12, n)
        out.rows.append(edofs)
        out.dk.append(dk[j])
        out.dm.append(dm[j])
        T12 = np.kron(np.eye(4), R[j])
        dmap = sgn[:, None] * (T12 @ Xe)[idx]  # (4, n): [w1, th1, w2, th2] of q
        pe = PiezoBeamElement(sec, float(L[j]))
        out.k_a += dmap.T @ pe.actuator_column("actuator")
        out.k_s += dmap.T @ pe.coupling()[:, sec.layer_index("sensor")]
        kff = np.diag(pe.dielectric())
        out.kff_a += kff[sec.layer_index("actuator")]
        out.kff_s += kff[sec.layer_index("sensor")]
    return out


@dataclass(frozen=True)
class Placement:
    """A named set of (beam, segment) pairs, or of patches (spans of segments,
    :class:`~wheeliso.control.piezo.patches.Patch`, each its own electrode); with ``patches``
    the ``pairs`` are their (beam, segment) pairs, in order (derived when not given)."""

    name: str
    pairs: tuple[tuple[int, int], ...] = ()
    patches: tuple[Patch, ...] = ()

    def __post_init__(self) -> None:
        if self.patches and not self.pairs:
            object.__setattr__(self, "pairs",
                               tuple((p.beam, p.segment) for p in self.patches))

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per electrode: ``b0_s2`` or ``b0_s2[0-0.5]``."""
        patches = self.patches or tuple(Patch(b, s) for b, s in self.pairs)
        return tuple(p.label for p in patches)
