"""Typed finite element data carried by a FE :class:`~wheeliso.models.system.SecondOrderSystem`.

A FE model (:func:`wheeliso.fe.model.wheel_on_platform`) attaches a :class:`FEData` to
the system it builds; every model derived from it (modal reduction, piezo layers, closed
loop) carries it on, the modal reduction with the expansion projected onto its basis.
Drawing, nodal mode shapes and the piezo layers read the mesh and its node sets from here.

``models`` sits below ``fe`` in the layering, so this module imports nothing from
:mod:`wheeliso.fe`: the mesh is plain arrays and the isolator is typed by the small
:class:`PlatformGeometry` protocol, the part of :class:`wheeliso.fe.isolator.Isolator`
the spine reads (every isolator satisfies it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.models.sparse_linalg import Matrix, as_sparse, is_sparse

if TYPE_CHECKING:  # for annotations only: models sits below fe
    from wheeliso.fe.isolator import Isolator

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

__all__ = ["PlatformGeometry", "MeshData", "FEData"]


class PlatformGeometry(Protocol):
    """What the spine needs to know of the isolator a FE model was built from (the full
    protocol: :class:`wheeliso.fe.isolator.Isolator`)."""

    @property
    def label(self) -> str: ...  # short name (a fold layout's, "bdf")

    @property
    def interface_radius(self) -> float: ...  # radius of the rigid interface (plate) [m]

    def describe(self) -> str: ...  # one line ("folded-beam platform")


def _node_set(name: str, values: Sequence[int], nn: int) -> tuple[int, ...]:
    out = tuple(int(v) for v in values)
    if any(not 0 <= v < nn for v in out) or len(set(out)) != len(out):
        raise InputError(f"{name} must be distinct node indices in [0, {nn - 1}], got {out}")
    return out


@dataclass(frozen=True, eq=False)
class MeshData:
    """Nodes, beam elements and the node sets of a wheel-on-platform mesh.

    Attributes
    ----------
    nodes : ndarray, shape (nn, 3)
        Node coordinates [m]; A (the plate centre) is the origin, z up.
    elements : ndarray of int, shape (ne, 2)
        Beam element connectivity (0-based node indices).
    node_ids : tuple of int
        Node labels (1-based, Zhou & Li 2012 Fig. 3 numbering).
    element_tags : mapping str -> ndarray of int
        Per-element labels, e.g. ``"beam"`` (0..n_beams-1) and ``"segment"`` (1..5).
    wheel_node : int
        Index of the wheel CoM node (the rigid master, in no beam element).
    plate_nodes : tuple of int
        Indices of the rigid plate's nodes (rigid slaves of ``wheel_node``).
    clamp_nodes : tuple of int
        Indices of the clamped base nodes (all six dofs removed).
    """

    nodes: FloatArray
    elements: IntArray
    node_ids: tuple[int, ...]
    wheel_node: int
    plate_nodes: tuple[int, ...]
    clamp_nodes: tuple[int, ...]
    element_tags: Mapping[str, IntArray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        nodes = np.array(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3:
            raise InputError(f"nodes must have shape (nn, 3), got {nodes.shape}")
        nn = nodes.shape[0]
        elements = np.array(self.elements, dtype=np.int64).reshape(-1, 2)
        if elements.size and (elements.min() < 0 or elements.max() >= nn):
            raise InputError(f"elements must refer to nodes 0..{nn - 1}")
        ids = tuple(int(i) for i in self.node_ids)
        if len(ids) != nn:
            raise InputError(f"node_ids must hold {nn} labels, got {len(ids)}")
        wheel = _node_set("wheel_node", [self.wheel_node], nn)[0]
        plate = _node_set("plate_nodes", self.plate_nodes, nn)
        clamp = _node_set("clamp_nodes", self.clamp_nodes, nn)
        if set(plate) & set(clamp) or wheel in set(plate) | set(clamp):
            raise InputError("wheel_node, plate_nodes and clamp_nodes must not overlap")
        tags = {str(k): np.array(v, dtype=np.int64) for k, v in self.element_tags.items()}
        for k, v in tags.items():
            if v.shape != (elements.shape[0],):
                raise InputError(f"element_tags[{k!r}] must hold one label per element")
        for name, value in (("nodes", nodes), ("elements", elements), ("node_ids", ids),
                            ("wheel_node", wheel), ("plate_nodes", plate),
                            ("clamp_nodes", clamp), ("element_tags", tags)):
            object.__setattr__(self, name, value)
        nodes.flags.writeable = False
        elements.flags.writeable = False

    @property
    def n_nodes(self) -> int:
        """Number of nodes ``nn``."""
        return int(self.nodes.shape[0])


@dataclass(frozen=True, eq=False)
class FEData:
    """What a FE system carries beside its matrices.

    Attributes
    ----------
    mesh : MeshData
        Nodes, elements, tags and node sets.
    expansion : ndarray or scipy.sparse array, shape (6 nn, n)
        All nodal dofs ``u = expansion @ q`` from the system's coordinates ``q``
        (``ux, uy, uz, rx, ry, rz`` per node; zero rows at the clamps). Sparse (CSR) on a
        full FE system (the constraint transformation), dense once projected on a basis.
    h_AF : float
        Height of the wheel CoM above A [m].
    h_AO : float
        Height of A above O, the centre of the mounting plane [m].
    platform : Isolator
        The isolator the mesh was built from (:class:`wheeliso.fe.isolator.Isolator`;
        typed here by the part of it the spine reads, :class:`PlatformGeometry`).
    include_beam_mass : bool
        ``False``: massless beams, internal dofs condensed onto the wheel node.
    viscous_pattern : ndarray, shape (n, k), optional
        The force patterns of the elements' own viscous damping (the non-zero columns of
        their ``C``, in the system's coordinates): damping not proportional to ``M`` and
        ``K`` couples the modes through these dofs, so a corrected modal basis carries
        them statically (:func:`wheeliso.models.modal_basis.load_shapes`). ``None``: no
        element has its own damping.
    """

    mesh: MeshData
    expansion: Matrix
    h_AF: float
    h_AO: float
    platform: Isolator
    include_beam_mass: bool = True
    viscous_pattern: FloatArray | None = None

    def __post_init__(self) -> None:
        X = as_sparse(self.expansion) if is_sparse(self.expansion) else np.asarray(
            self.expansion, dtype=float)
        if X.ndim != 2 or X.shape[0] != 6 * self.mesh.n_nodes:
            raise InputError(
                f"expansion must have shape ({6 * self.mesh.n_nodes}, n), got {X.shape}"
            )
        object.__setattr__(self, "expansion", X)
        object.__setattr__(self, "h_AF", float(self.h_AF))
        object.__setattr__(self, "h_AO", float(self.h_AO))

    @property
    def n_dofs(self) -> int:
        """Number of system coordinates ``n`` the expansion acts on."""
        return int(self.expansion.shape[1])

    def projected(self, basis: ArrayLike) -> FEData:
        """The same data for coordinates ``p`` with ``q = basis p``: expansion ``X basis``."""
        phi = np.asarray(basis, dtype=float)
        if phi.ndim != 2 or phi.shape[0] != self.n_dofs:
            raise InputError(f"basis must have shape ({self.n_dofs}, N), got {phi.shape}")
        pattern = None if self.viscous_pattern is None else phi.T @ self.viscous_pattern
        return replace(self, expansion=np.asarray(self.expansion @ phi),
                       viscous_pattern=pattern)

    def nodal_basis(self) -> FloatArray:
        """The expansion as nodal displacement shapes, shape ``(n, nn, 6)`` (dense)."""
        X = self.expansion.toarray() if is_sparse(self.expansion) else self.expansion
        return np.asarray(X.T.reshape(self.n_dofs, self.mesh.n_nodes, 6))
