"""The geometry of a :class:`~wheeliso.fe.fold.GeneralPlatform`'s mesh, kept per geometry.

A platform's mesh (:meth:`~wheeliso.fe.fold.GeneralPlatform.mesh`) is its nodes, beam
elements, reference vectors, rigid links, clamps and tags, all fixed by the beams, the
hub, the width rule and the mesh density, and the elements' properties, fixed by the
sections and materials. A study's variants of the platform-wide section and material
share the first (a segment's own section is part of its beam, so of the key):
:func:`mesh_geometry` makes it once per (platform class, geometry, master height) and
keeps the :data:`KEEP_GEOMETRIES` made last, read only (the arrays are not writeable).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from wheeliso.fe.fold import GeneralPlatform

__all__ = ["MeshGeometry", "mesh_geometry", "KEEP_GEOMETRIES"]


@dataclass(frozen=True, eq=False)
class MeshGeometry:
    """What a :class:`~wheeliso.fe.fold.GeneralPlatform`'s mesh takes from its geometry:
    ``nodes`` (nn, 3) [m], beam ``elements`` (ne, 2), their ``reference`` vectors
    (ne, 3), the ``plate`` nodes (the roots, rigid slaves of node 0), the ``base`` nodes
    (clamped) and each element's beam (0-based) and segment (1-based)."""

    nodes: NDArray[np.float64]
    elements: NDArray[np.int64]
    reference: NDArray[np.float64]
    plate: tuple[int, ...]
    base: tuple[int, ...]
    beam_tag: NDArray[np.int64]
    segment_tag: NDArray[np.int64]


#: Mesh geometries :func:`mesh_geometry` keeps, the most recent.
KEEP_GEOMETRIES = 4
_GEOMETRIES: dict[tuple[object, ...], MeshGeometry] = {}
_LOCK = threading.Lock()


def mesh_geometry(platform: GeneralPlatform, master_height: float) -> MeshGeometry:
    """The mesh geometry of ``platform`` with the master node at ``master_height`` [m],
    kept for the platforms of the same beams, hub radius, width rule and mesh density; a
    platform whose beams cannot be hashed gets its own every time."""
    key = (type(platform), platform.beams, platform.hub_radius, platform.width_orientation,
           platform.elements_per_segment, float(master_height))
    try:
        with _LOCK:
            geo = _GEOMETRIES.get(key)
    except (TypeError, ValueError):  # a segment holding what cannot be hashed
        return _geometry(platform, master_height)
    if geo is None:
        geo = _geometry(platform, master_height)
        with _LOCK:  # threads of one process share the store
            while len(_GEOMETRIES) >= KEEP_GEOMETRIES:
                del _GEOMETRIES[next(iter(_GEOMETRIES))]  # the oldest
            _GEOMETRIES[key] = geo
    return geo


def _geometry(platform: GeneralPlatform, master_height: float) -> MeshGeometry:
    """Node 0 the master; the beam stations station by station over the beams
    (:meth:`~wheeliso.fe.fold.GeneralPlatform.mesh`)."""
    ne = platform.elements_per_segment
    stations = [len(b.fold.segments) * ne + 1 for b in platform.beams]
    # node numbers: station by station, over the beams that reach that station
    beam_of = np.concatenate([np.full(n, k) for k, n in enumerate(stations)])
    station = np.concatenate([np.arange(n) for n in stations])
    number = np.empty(beam_of.size, dtype=np.int64)
    number[np.lexsort((beam_of, station))] = 1 + np.arange(beam_of.size)
    starts = np.r_[0, np.cumsum(stations)]
    index = [number[starts[k]:starts[k + 1]] for k in range(platform.n_beams)]
    nodes = np.zeros((1 + beam_of.size, 3))
    nodes[0, 2] = float(master_height)
    j = np.arange(ne)
    elems, refs, beam_tag, seg_tag = [], [], [], []
    for k, beam in enumerate(platform.beams):
        er, et = beam.frame()
        pts = platform.beam_points(k)
        for s in range(len(beam.fold.segments)):
            a, b = pts[s], pts[s + 1]
            ref = platform.reference_vector((b - a) / np.linalg.norm(b - a), er, et)
            at = index[k][s * ne + j]
            nodes[at] = a + (b - a) * j[:, None] / ne
            elems.append(np.column_stack([at, index[k][s * ne + j + 1]]))
            refs.append(np.broadcast_to(ref, (ne, 3)))
            beam_tag.append(np.full(ne, k))
            seg_tag.append(np.full(ne, s + 1))
        nodes[index[k][-1]] = pts[-1]
    geo = MeshGeometry(
        nodes=nodes, elements=np.concatenate(elems).astype(np.int64),
        reference=np.asarray(np.concatenate(refs), dtype=np.float64),
        plate=tuple(int(index[k][0]) for k in range(platform.n_beams)),
        base=tuple(int(index[k][-1]) for k in range(platform.n_beams)),
        beam_tag=np.concatenate(beam_tag), segment_tag=np.concatenate(seg_tag))
    for a in (geo.nodes, geo.elements, geo.reference, geo.beam_tag, geo.segment_tag):
        a.flags.writeable = False
    return geo
