"""A platform given by its mesh (e.g. read from a Nastran deck) instead of the fold template.

:class:`MeshPlatform` holds a :class:`~wheeliso.fe.mesh.FrameMesh` whose node 0 is the
rigid master (the wheel node) and whose one rigid body is the plate. It offers what
:func:`wheeliso.fe.model.wheel_on_platform` and
:func:`wheeliso.fe.stiffness.effective_stiffness` use of an isolator
(:class:`wheeliso.fe.isolator.Isolator`): ``mesh(master_height=)``, ``lowest_z()``,
``label``, ``interface_radius``; it has no strips for piezo layers. A is the origin of the
mesh's frame, z up; the master sits on the z axis.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError
from wheeliso.fe.mesh import FrameMesh

FloatArray = NDArray[np.float64]

__all__ = ["MeshPlatform"]


@dataclass(frozen=True, eq=False)
class MeshPlatform:
    """A beam-element platform from its mesh.

    Two are equal when their meshes are (nodes, elements, reference vectors, properties,
    rigid body, clamps, labels and the other element kinds), wherever they were read from.

    Parameters
    ----------
    frame : FrameMesh
        The mesh: node 0 the rigid master on the z axis (its height is replaced by
        ``mesh(master_height=)``), one rigid body ``{0: plate nodes}``, clamped nodes.
    source : str
        Where the mesh came from (a deck's path as the design file gives it), for reports.
    path : str
        The deck's absolute path (what a resolved design file records).
    layout : str
        Name shown where a fold layout's would be (default ``"bdf"``).
    """

    frame: FrameMesh
    source: str = ""
    path: str = ""
    layout: str = "bdf"

    #: Its row of :data:`wheeliso.io.designfile.isolators.ISOLATORS`.
    kind: ClassVar[str] = "mesh"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MeshPlatform):
            return NotImplemented
        a, b = self.frame, other.frame
        arrays = [(a.nodes, b.nodes), (a.elements, b.elements), (a.reference, b.reference)]
        for k in ("EA", "EIy", "EIz", "GJ", "rhoA", "rhoIp", "GAy", "GAz"):
            arrays.append((getattr(a.props, k), getattr(b.props, k)))
        return (self.layout == other.layout and a.rigid == b.rigid
                and a.clamped == b.clamped and a.node_ids == b.node_ids
                and len(a.discrete) == len(b.discrete)
                and all(x == y for x, y in zip(a.discrete, b.discrete, strict=True))
                and all((x is None and y is None) or (x is not None and y is not None
                        and x.shape == y.shape and bool(np.array_equal(x, y)))
                        for x, y in arrays))

    __hash__ = None  # type: ignore[assignment]  # mutable arrays inside

    def __post_init__(self) -> None:
        m = self.frame
        if list(m.rigid) != [0] or not m.rigid[0]:
            raise InputError(
                f"platform mesh {self.source!r}: needs exactly one rigid body whose master is "
                f"node 0 (the wheel node), got masters {sorted(m.rigid)}")
        if not m.clamped:
            raise InputError(f"platform mesh {self.source!r}: no clamped node (SPC/SPC1)")
        x, y = m.nodes[0, :2]
        if abs(x) > 1e-12 or abs(y) > 1e-12:
            raise InputError(
                f"platform mesh {self.source!r}: the wheel node {m.node_ids[0]} must lie on "
                f"the z axis through A (the origin), got x = {x:g} m, y = {y:g} m")
        if m.n_elements == 0 and not m.discrete:
            raise InputError(f"platform mesh {self.source!r}: no element")

    @property
    def n_beams(self) -> int:
        """Number of plate nodes (each carries one beam root on the template's platforms)."""
        return len(self.frame.rigid[0])

    @property
    def plate_radius(self) -> float:
        """Largest distance of a plate node from the z axis [m]."""
        plate = self.frame.nodes[list(self.frame.rigid[0])]
        return float(np.max(np.hypot(plate[:, 0], plate[:, 1])))

    @property
    def master_height(self) -> float:
        """Height of the wheel node above A in the mesh as given [m]."""
        return float(self.frame.nodes[0, 2])

    # ------------------------------------------------------------------ the isolator seam
    @property
    def label(self) -> str:
        """``layout`` (``"bdf"``)."""
        return self.layout

    @property
    def interface_radius(self) -> float:
        """:attr:`plate_radius` [m]."""
        return self.plate_radius

    @property
    def mesh_density(self) -> None:
        """``None``: the mesh is given."""
        return None

    def describe(self) -> str:
        """``"folded-beam platform"`` (what a deck of the template holds)."""
        return "folded-beam platform"

    def lowest_z(self) -> float:
        """Height of the lowest node but the master above A [m]."""
        return float(self.frame.nodes[1:, 2].min())

    def strips(self) -> None:
        """``None``: a deck's elements have no segments to laminate."""
        return None

    def unsupported(self, feature: str) -> str | None:
        """Every feature that needs the template's segments and layouts."""
        if feature == "bdf_export":
            return (f"export: --bdf of a platform read from a deck ([platform] bdf = "
                    f"{self.source!r}): that deck is the platform already")
        if feature == "reference":
            return ("[platform] bdf (a platform read from a deck) cannot have [control] or "
                    "reference: both need the folded-beam template's segments and layouts")
        if feature in ("control", "placement"):
            return ("[control] needs the folded-beam template platform; a [platform] bdf "
                    "deck has no segments to laminate")
        return None

    def corner_points(self) -> FloatArray:
        """Every node but the master, shape ``(1, nn - 1, 3)`` [m] (the template's corner
        points play this part: the platform's extent)."""
        return np.asarray(self.frame.nodes[1:][None, :, :])

    def mesh(self, *, master_height: float = 0.0) -> FrameMesh:
        """The mesh with the master (node 0) at ``z = master_height`` on the axis."""
        nodes = self.frame.nodes.copy()
        nodes[0] = (0.0, 0.0, float(master_height))
        return replace(self.frame, nodes=nodes)
