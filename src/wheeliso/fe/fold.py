"""General folded-beam platforms: any fold, beams at any angles, a hub of given radius.

A :class:`Fold` is a path of :class:`Segment` s from the beam's root on the rigid hub to
its clamp: each segment has a direction (``"out"``, ``"in"``, ``"up"``, ``"down"``,
``"tangential"`` or a vector ``(radial, vertical)`` in the fold plane), a length and
optionally its own section and material. A :class:`Beam` places a fold at an azimuth
(and its root at a height); a :class:`GeneralPlatform` is a hub of radius ``hub_radius``
carrying beams. The paper's layouts (:data:`wheeliso.fe.folded_beam.LAYOUTS`) are named
presets of this description (:func:`wheeliso.fe.fold_presets.general_from_template`).

Frame: A is the origin (the hub centre, at the height of the beam roots of height 0), z up;
the fold plane of a beam at azimuth ``theta`` is spanned by ``e_r = (cos, sin, 0)`` and
``e_z``; ``"tangential"`` is ``e_t = e_z x e_r`` (counter-clockwise seen from +z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_finite, check_positive
from wheeliso.fe.beam import ElementProperties
from wheeliso.fe.fold_mesh import mesh_geometry
from wheeliso.fe.material import STEEL, Material
from wheeliso.fe.mesh import FrameMesh
from wheeliso.fe.section import RectangularSection

FloatArray = NDArray[np.float64]

__all__ = ["Segment", "Fold", "Beam", "GeneralPlatform", "DIRECTIONS"]

#: Named segment directions (a 2-vector ``(radial, vertical)`` is also allowed).
DIRECTIONS = ("out", "in", "up", "down", "tangential")


@dataclass(frozen=True)
class Segment:
    """One straight strip of a fold.

    Parameters
    ----------
    direction : str or (float, float)
        One of :data:`DIRECTIONS`, or ``(radial, vertical)`` components of a direction in
        the fold plane (normalised; e.g. ``(1, -1)``: out and down at 45 degrees).
    length : float
        Length [m], > 0.
    section : RectangularSection or None
        Its own strip section; ``None``: the platform's.
    material : Material or None
        Its own material; ``None``: the platform's.
    """

    direction: str | tuple[float, float]
    length: float
    section: RectangularSection | None = None
    material: Material | None = None

    def __post_init__(self) -> None:
        d = self.direction
        if isinstance(d, str):
            if d not in DIRECTIONS:
                raise InputError(f"segment direction must be one of {list(DIRECTIONS)} or a "
                                 f"(radial, vertical) vector, got {d!r}")
        else:
            try:
                vec = tuple(float(v) for v in d)
            except (TypeError, ValueError):
                raise InputError(f"segment direction vector must be two numbers (radial, "
                                 f"vertical), got {d!r}") from None
            if len(vec) != 2 or not all(math.isfinite(v) for v in vec) or math.hypot(*vec) == 0:
                raise InputError(f"segment direction vector must be two finite numbers "
                                 f"(radial, vertical), not both 0, got {d!r}")
            object.__setattr__(self, "direction", vec)
        try:
            length = float(self.length)
        except (TypeError, ValueError):
            raise InputError(f"segment length must be a number, got {self.length!r}") from None
        object.__setattr__(self, "length", length)

    def unit(self, er: FloatArray, et: FloatArray) -> FloatArray:
        """The segment's unit direction for a beam with radial ``er``, tangential ``et``."""
        ez = np.array([0.0, 0.0, 1.0])
        d = self.direction
        if isinstance(d, str):
            return {"out": er, "in": -er, "up": ez, "down": -ez, "tangential": et}[d]
        v = d[0] * er + d[1] * ez
        return np.asarray(v / np.linalg.norm(v))

    @property
    def vertical(self) -> bool:
        """``True`` for ``"up"``/``"down"`` or a vector steeper than 45 degrees."""
        d = self.direction
        if isinstance(d, str):
            return d in ("up", "down")
        return abs(d[1]) > abs(d[0])


@dataclass(frozen=True)
class Fold:
    """A path of segments from a beam root to its clamp; ``name`` labels it in reports."""

    segments: tuple[Segment, ...]
    name: str = "custom"

    def __post_init__(self) -> None:
        segs = tuple(self.segments)
        if not segs or not all(isinstance(s, Segment) for s in segs):
            raise InputError(f"fold {self.name!r} needs at least one Segment, got {segs!r}")
        object.__setattr__(self, "segments", segs)

    def vertical_segments(self) -> tuple[int, ...]:
        """Segment numbers (1-based) of the vertical segments."""
        return tuple(i + 1 for i, s in enumerate(self.segments) if s.vertical)


@dataclass(frozen=True)
class Beam:
    """A fold placed at azimuth ``angle`` [rad] with its root ``root_height`` [m] above A."""

    angle: float
    fold: Fold
    root_height: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "angle", check_finite("beam angle [rad]", self.angle))
        object.__setattr__(self, "root_height",
                           check_finite("beam root height [m]", self.root_height))
        if not isinstance(self.fold, Fold):
            raise InputError(f"beam fold must be a Fold, got {type(self.fold).__name__}")

    def frame(self) -> tuple[FloatArray, FloatArray]:
        """Radial and tangential unit vectors ``e_r, e_t`` of the beam."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        return np.array([c, s, 0.0]), np.array([-s, c, 0.0])


@dataclass(frozen=True)
class GeneralPlatform:
    """Rigid hub of radius ``hub_radius`` with folded beams at any angles (SI units).

    Parameters
    ----------
    beams : tuple of Beam
        The beams (at least one), each with its azimuth, fold and root height.
    hub_radius : float
        Radius of the rigid hub [m]; beam roots are at this radius.
    width, thickness : float
        Default strip section ``b x t`` [m] of segments without their own.
    material : Material
        Default material of segments without their own.
    width_orientation : {"flat", "fold_plane"}
        Strip orientation (see :class:`wheeliso.fe.folded_beam.Layout`).
    elements_per_segment : int
        Beam elements per segment.
    shear_deformation : bool
        Timoshenko correction (kappa = 5/6).
    layout : str
        Name of the fold for reports (a preset's name, or ``"custom"``).
    """

    beams: tuple[Beam, ...]
    hub_radius: float
    width: float = 0.010
    thickness: float = 0.0015
    material: Material = STEEL
    width_orientation: str = "flat"
    elements_per_segment: int = 4
    shear_deformation: bool = False
    layout: str = "custom"

    #: Its row of :data:`wheeliso.io.designfile.isolators.ISOLATORS`.
    kind: ClassVar[str] = "general"

    def __post_init__(self) -> None:
        object.__setattr__(self, "beams", tuple(self.beams))
        if not self.beams or not all(isinstance(b, Beam) for b in self.beams):
            raise InputError("platform needs at least one Beam")
        for name in ("hub_radius", "width", "thickness"):
            object.__setattr__(self, name, check_positive(f"platform {name} [m]",
                                                          getattr(self, name)))
        v = self.elements_per_segment
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < 1:
            raise InputError(f"elements_per_segment must be an integer >= 1, got {v!r}")
        object.__setattr__(self, "elements_per_segment", int(v))
        if self.width_orientation not in ("flat", "fold_plane"):
            raise InputError("width_orientation must be 'flat' or 'fold_plane', got "
                             f"{self.width_orientation!r}")
        if not isinstance(self.material, Material):
            raise InputError(f"material must be a Material, got {type(self.material).__name__}")
        from wheeliso.fe.fold_checks import check_geometry

        check_geometry(self)

    # ------------------------------------------------------------------ geometry
    @property
    def n_beams(self) -> int:
        """Number of beams."""
        return len(self.beams)

    @property
    def plate_radius(self) -> float:
        """Radius of the rigid hub [m]."""
        return self.hub_radius

    def beam_angles(self) -> FloatArray:
        """Azimuth of each beam [rad]."""
        return np.array([b.angle for b in self.beams])

    def section_of(self, seg: Segment) -> RectangularSection:
        """The section of a segment: its own, else the platform's."""
        return seg.section or RectangularSection(self.width, self.thickness)

    def material_of(self, seg: Segment) -> Material:
        """The material of a segment: its own, else the platform's."""
        return seg.material or self.material

    def materials(self) -> tuple[Material, ...]:
        """The distinct materials of all segments (the platform's first)."""
        out = [self.material]
        for b in self.beams:
            for s in b.fold.segments:
                if self.material_of(s) not in out:
                    out.append(self.material_of(s))
        return tuple(out)

    def beam_points(self, k: int) -> FloatArray:
        """Segment end points of beam ``k``, shape ``(n_segments + 1, 3)`` [m]: root,
        ..., clamp."""
        beam = self.beams[k]
        er, et = beam.frame()
        p = self.hub_radius * er + np.array([0.0, 0.0, beam.root_height])
        pts = [p]
        for seg in beam.fold.segments:
            p = p + seg.length * seg.unit(er, et)
            pts.append(p)
        return np.array(pts)

    def corner_points(self) -> FloatArray:
        """Every segment end point of every beam, shape ``(1, n, 3)`` [m] (beams may
        have different numbers of segments)."""
        return np.concatenate([self.beam_points(k) for k in range(self.n_beams)])[None]

    def clamp_points(self) -> FloatArray:
        """Clamp position of each beam, shape ``(n_beams, 3)`` [m]."""
        return np.array([self.beam_points(k)[-1] for k in range(self.n_beams)])

    def vertical_segments(self) -> tuple[int, ...]:
        """Segment numbers (1-based) vertical in every beam's fold."""
        sets = [set(b.fold.vertical_segments()) for b in self.beams]
        return tuple(sorted(set.intersection(*sets)))

    def segment_counts(self) -> tuple[int, ...]:
        """Number of segments of each beam's fold."""
        return tuple(len(b.fold.segments) for b in self.beams)

    def reference_vector(self, axis: FloatArray, er: FloatArray, et: FloatArray) -> FloatArray:
        """Width direction of a segment with unit ``axis`` (the folded_beam rule)."""
        ez = np.array([0.0, 0.0, 1.0])
        vertical = abs(axis[2]) > 0.5
        if self.width_orientation == "flat":
            return et if vertical else np.cross(ez, axis)
        return er if vertical else ez

    # ------------------------------------------------------------------ the isolator seam
    @property
    def label(self) -> str:
        """The fold's name (:class:`~wheeliso.fe.isolator.Isolator`)."""
        return self.layout

    @property
    def interface_radius(self) -> float:
        """The rigid hub's radius [m]."""
        return self.hub_radius

    @property
    def mesh_density(self) -> int:
        """Elements per segment."""
        return self.elements_per_segment

    def describe(self) -> str:
        """``"folded-beam platform"``."""
        return "folded-beam platform"

    def lowest_z(self) -> float:
        """Height of the lowest segment end above A [m]."""
        return float(self.corner_points()[..., 2].min())

    def strips(self) -> GeneralPlatform:
        """Itself: each beam's fold numbers its segments from 1."""
        return self

    def check_laminable(self, beam: int, segment: int) -> None:
        """Raise unless the segment exists and has the platform's own strip."""
        from wheeliso.fe.fold_checks import check_laminable

        check_laminable(self, beam, segment)

    def unsupported(self, feature: str) -> str | None:
        """The paper's studies and the placement ranking need the template."""
        if feature == "reference":
            return ("reference (the paper's studies) needs the paper's template platform "
                    "(platform.layout and the lh*_m lengths), not a general fold; omit "
                    "reference")
        if feature == "placement":
            return ("control.placement = true ranks layer placements on the segments of a "
                    "folded-beam platform (the paper's template and its layouts); this "
                    "design's platform is a GeneralPlatform: remove control.placement")
        return None

    # ------------------------------------------------------------------ mesh
    def mesh(self, *, master_height: float = 0.0) -> FrameMesh:
        """Frame mesh: node 0 the rigid master on the axis at ``z = master_height``; then
        the beam stations, station by station over the beams (``1 + s n_beams + k`` when
        every fold has the same number of segments, as
        :meth:`wheeliso.fe.folded_beam.FoldedBeamPlatform.mesh`). Roots are rigid slaves
        of the master; the last station of each beam is clamped. ``tags``: ``"beam"``
        (0-based) and ``"segment"`` (1-based) of each element."""
        geo = mesh_geometry(self, float(master_height))
        props: dict[object, ElementProperties] = {}
        rows = [self._props(seg, self.elements_per_segment, props)
                for beam in self.beams for seg in beam.fold.segments]
        return FrameMesh(
            nodes=geo.nodes, elements=geo.elements, reference=geo.reference,
            props=_stack(rows), rigid={0: geo.plate}, clamped=geo.base,
            tags={"beam": geo.beam_tag, "segment": geo.segment_tag},
        )

    def _props(self, seg: Segment, n: int, made: dict[object, ElementProperties]
               ) -> ElementProperties:
        """The segment's element properties; ``made``: those of the segments before, by
        section and material (a fold's segments mostly share the platform's)."""
        section, material = self.section_of(seg), self.material_of(seg)
        try:
            return made[section, material]
        except KeyError:
            pass
        except TypeError:  # not hashable
            return self._uniform(section, material, n)
        made[section, material] = out = self._uniform(section, material, n)
        return out

    def _uniform(self, section: RectangularSection, material: Material, n: int
                 ) -> ElementProperties:
        return ElementProperties.uniform(
            section, material, n,
            shear_coefficient=5.0 / 6.0 if self.shear_deformation else None)


def _stack(rows: list[ElementProperties]) -> ElementProperties:
    """One :class:`ElementProperties` of the segments' rows, in order."""
    def cat(name: str) -> FloatArray:
        return np.concatenate([getattr(r, name) for r in rows])

    shear = rows[0].GAy is not None
    return ElementProperties(
        EA=cat("EA"), EIy=cat("EIy"), EIz=cat("EIz"), GJ=cat("GJ"), rhoA=cat("rhoA"),
        rhoIp=cat("rhoIp"), GAy=cat("GAy") if shear else None,
        GAz=cat("GAz") if shear else None)
