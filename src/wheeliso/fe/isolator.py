"""The isolator seam: what every isolator under the wheel offers the FE model.

An isolator is anything that meshes itself between the wheel and the base: its node 0
the rigid master on the axis (the wheel CoM once meshed at ``h_AF``), one rigid body
``{0: interface nodes}`` (the plate or hub the wheel sits on) and clamped base nodes.
:func:`wheeliso.fe.model.wheel_on_platform` and
:func:`wheeliso.fe.stiffness.effective_stiffness` take any :class:`Isolator`; the
design-file hooks (parse a ``[platform]`` table, write it back, its summary rows) are
rows of :data:`wheeliso.io.designfile.isolators.ISOLATORS`, by the same ``kind``.

The first three: the paper's folded-beam template
(:class:`~wheeliso.fe.folded_beam.FoldedBeamPlatform`, ``"folded_beam"``), the general
beam-strip platform (:class:`~wheeliso.fe.fold.GeneralPlatform`, ``"general"``) and a
platform read from its mesh (:class:`~wheeliso.fe.mesh_platform.MeshPlatform`,
``"mesh"``). Capabilities only some isolators have are members returning ``None`` when
unsupported (:meth:`Isolator.strips`, :meth:`Isolator.unsupported`), never a type test.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Protocol

if TYPE_CHECKING:
    from wheeliso.fe.material import Material
    from wheeliso.fe.mesh import FrameMesh

__all__ = ["FEATURES", "Isolator", "Strips"]

#: What :meth:`Isolator.unsupported` is asked about: ``"control"`` (piezo layers on its
#: strips), ``"reference"`` (a paper's studies of its template), ``"placement"`` (the
#: ranking of layer placements), ``"bdf_export"`` (``wheeliso export --bdf``).
FEATURES = ("control", "reference", "placement", "bdf_export")


class Strips(Protocol):
    """Beam strips with numbered segments per beam: where piezo layers can be laid
    (:mod:`wheeliso.control.piezo.layers`) and layer placements ranked."""

    @property
    def n_beams(self) -> int: ...  # beams 0 .. n_beams - 1

    @property
    def elements_per_segment(self) -> int: ...  # beam elements per segment

    @property
    def width(self) -> float: ...  # the strip's width [m] (the layers' width)

    @property
    def thickness(self) -> float: ...  # the host strip's thickness [m]

    @property
    def material(self) -> Material: ...  # the host strip's material

    @property
    def shear_deformation(self) -> bool: ...  # Timoshenko correction of the elements

    def segment_counts(self) -> tuple[int, ...]:
        """Number of segments of each beam (segments are numbered from 1)."""
        ...

    def check_laminable(self, beam: int, segment: int) -> None:
        """Raise :class:`~wheeliso.errors.InputError` unless segment ``segment``
        (1-based) of beam ``beam`` exists and can carry layers."""
        ...

    def materials(self) -> tuple[Material, ...]:
        """The distinct materials of all segments (the strip's own first)."""
        ...


class Isolator(Protocol):
    """An isolator between the wheel and the base, meshed for the FE model.

    ``kind`` names its row of :data:`wheeliso.io.designfile.isolators.ISOLATORS`.
    """

    kind: ClassVar[str]

    @property
    def label(self) -> str:
        """Short name in model names and reports (a fold layout's, ``"bdf"``...)."""
        ...

    @property
    def interface_radius(self) -> float:
        """Radius of the rigid interface the wheel sits on (plate, hub) [m]."""
        ...

    @property
    def mesh_density(self) -> int | None:
        """Elements per segment of a generated mesh; ``None`` when the mesh is given."""
        ...

    def describe(self) -> str:
        """One line for model names and reports (``"folded-beam platform"``)."""
        ...

    def lowest_z(self) -> float:
        """Height of the isolator's lowest point above A [m] (negative below A): the
        mounting plane O may not lie above it."""
        ...

    def mesh(self, *, master_height: float = 0.0) -> FrameMesh:
        """The mesh: node 0 the rigid master on the axis at ``z = master_height``, one
        rigid body ``{0: interface nodes}``, the base nodes clamped."""
        ...

    def strips(self) -> Strips | None:
        """Its beam strips with numbered segments (piezo layers); ``None``: none."""
        ...

    def unsupported(self, feature: str) -> str | None:
        """Why this isolator cannot serve ``feature`` (one of :data:`FEATURES`), as the
        one-line error; ``None`` when it can."""
        ...
